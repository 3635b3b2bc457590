#pragma once

namespace safedoor::fri {
// Registers FRIComponent in ComponentFactory::instance().
void register_components();
}  // namespace safedoor::fri
