#include "fri/register.hpp"

#include "fri/fri_component.hpp"
#include "runtime/factory.hpp"

namespace safedoor::fri {

void register_components() {
  ComponentFactory::instance().add<FRIComponent>(
      "FRIComponent", "remote side of the KUKA FRI 1.0 link over UDP (components/fri)");
}

}  // namespace safedoor::fri
