#pragma once

namespace safedoor::faults {
// Registers UdpFaultProxy, the fault-injection proxy, in ComponentFactory::instance().
void register_components();
}  // namespace safedoor::faults
