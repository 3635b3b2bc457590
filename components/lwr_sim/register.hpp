#pragma once

namespace safedoor::sim {
// Registers LWRSim, the KUKA LWR4+ emulator in ComponentFactory::instance().
void register_components();
}  // namespace safedoor::sim
