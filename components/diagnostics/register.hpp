#pragma once

namespace safedoor::diag {
// Registers Diagnostics in ComponentFactory::instance().
void register_components();
}  // namespace safedoor::diag
