#pragma once

namespace safedoor::samples {
// Registers the sample components Counter and Adder in ComponentFactory::instance(); safe to call more
// than once. Not part of register_all_components(): tests, benches and the sample deployment
// (sample_counter.xml, `safedoor-deploy --samples`) ask for them.
void register_components();
}  // namespace safedoor::samples
