#pragma once

namespace safedoor {
// Every component type of the control stack into ComponentFactory::instance(), and the modules of test
// equipment offered for a deployment to Import (safedoor_fault_proxy, safedoor_samples); safe to call more
// than once.
void register_all_components();
}  // namespace safedoor
