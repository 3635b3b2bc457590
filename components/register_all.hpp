#pragma once

namespace safedoor {
// Every component type of the project into ComponentFactory::instance(); safe to call more than once.
void register_all_components();
}  // namespace safedoor
