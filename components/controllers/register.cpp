#include "controllers/register.hpp"

#include "controllers/cartesian_impedance.hpp"
#include "controllers/trajectory_generator.hpp"
#include "runtime/factory.hpp"

namespace safedoor::control {

void register_components() {
  auto& f = ComponentFactory::instance();
  f.add<TrajectoryGenerator>("TrajectoryGenerator", "desired pose D from the task's velocity, eqs (6)-(9)");
  f.add<CartesianImpedance>("CartesianImpedance", "Cartesian impedance law to joint torques, eqs (10)-(14)");
}

}  // namespace safedoor::control
