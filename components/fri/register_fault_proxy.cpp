// The fault-injection proxy's registration, apart from register.cpp so that the FRI link proper
// does not depend on test equipment.
#include "fri/udp_fault_proxy.hpp"
#include "runtime/factory.hpp"

namespace safedoor::fri {

void register_fault_proxy() {
  ComponentFactory::instance().add<UdpFaultProxy>(
      "UdpFaultProxy", "a bad network between KRC and remote: drops, delays, duplicates, reorders and "
                       "corrupts FRI datagrams at given rates (fault-injection runs; components/fri)");
}

}  // namespace safedoor::fri
