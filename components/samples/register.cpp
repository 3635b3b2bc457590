#include "samples/register.hpp"

#include <mutex>

#include "runtime/factory.hpp"
#include "samples/adder.hpp"
#include "samples/counter.hpp"

namespace safedoor::samples {

namespace {

void add_types() {
  static std::once_flag once;
  std::call_once(once, [] {
    auto& f = ComponentFactory::instance();
    f.add<Counter>("Counter", "sample component: counts its cycles (components/samples)");
    f.add<Adder>("Adder", "sample component: adds two inputs (components/samples)");
  });
}

}  // namespace

void offer_module() { ComponentFactory::instance().offer_module(kModule, {"Counter", "Adder"}, add_types); }

void register_components() {
  offer_module();
  ComponentFactory::instance().import_module(kModule);
}

}  // namespace safedoor::samples
