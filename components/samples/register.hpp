#pragma once

namespace safedoor::samples {
// The module of the sample components Counter and Adder: test equipment, whose types a deployment registers
// by Importing it (sample_counter.xml does).
inline constexpr const char* kModule = "safedoor_samples";
// Offers the module in ComponentFactory::instance() (register_all_components() does).
void offer_module();
// Offers the module and registers its types now, as an Import would (C++ tests, benches); safe to call more
// than once.
void register_components();
}  // namespace safedoor::samples
