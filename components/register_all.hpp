#pragma once

namespace safedoor {
// Every component type of the control stack into ComponentFactory::instance() (not the samples: see
// samples/register.hpp); safe to call more than once.
void register_all_components();
}  // namespace safedoor
