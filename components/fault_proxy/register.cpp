#include "fault_proxy/register.hpp"

#include "fault_proxy/udp_fault_proxy.hpp"
#include "runtime/factory.hpp"

namespace safedoor::faults {

void register_components() {
  ComponentFactory::instance().add<UdpFaultProxy>(
      "UdpFaultProxy", "a bad network between KRC and remote: drops, delays, duplicates, reorders and "
                       "corrupts FRI datagrams at given rates (fault-injection runs; components/fault_proxy)");
}

}  // namespace safedoor::faults
