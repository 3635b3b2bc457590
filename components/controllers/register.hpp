#pragma once

namespace safedoor::control {
// Registers TrajectoryGenerator, CartesianImpedance and Diagnostics in ComponentFactory::instance().
void register_components();
}  // namespace safedoor::control
