#include "lwr_sim/register.hpp"

#include "lwr_sim/lwr_sim.hpp"
#include "runtime/factory.hpp"

namespace safedoor::sim {

void register_components() {
  ComponentFactory::instance().add<LWRSim>(
      "LWRSim", "KUKA KRC + LWR4+ emulator: MuJoCo physics, joint impedance law (5), FRI 1.0 over UDP "
                "(components/lwr_sim)");
}

}  // namespace safedoor::sim
