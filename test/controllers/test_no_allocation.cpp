// A cycle of the trajectory generator and the impedance controller, wired as in the deployment,
// does not touch the heap: malloc is counted around the cycles.
#include <gtest/gtest.h>

#include "heap_counter.hpp"

#include <cstddef>
#include <cstdlib>

#include "controllers/cartesian_impedance.hpp"
#include "controllers/trajectory_generator.hpp"
#include "harness.hpp"
#include "kinematics/lwr_kinematics.hpp"


using namespace safedoor::control::test;  // with safedoor, safedoor::control and Eigen's Isometry3d, Vector3d

TEST(NoAllocation, ControllerCyclesDoNotAllocate) {
  SAFEDOOR_REQUIRE_HEAP_COUNTER();
  Probe probe;
  TrajectoryGenerator tg("TG");
  CartesianImpedance ci("Impedance");
  ASSERT_TRUE(ci.set_property("nullspace_damping", Value(1.0)).ok);
  Feed<Eigen::Isometry3d> flange(probe, tg, "msrCartPos");
  Feed<JointVector> q_in(probe, ci, "msrJntPos");
  Feed<Jacobian> jacobian(probe, ci, "jacobian");
  Feed<Vector6> wrench(probe, ci, "estExtTcpFT");
  Probe tg_probe;
  Feed<Vector6> tg_wrench(tg_probe, tg, "estExtTcpFT");
  ASSERT_EQ(tg.port("setpoint")->connect_to(*ci.port("setpoint"), ConnPolicy::data()).message, "");
  Tap<JointVector> torque(probe, ci, "cmdJntTrq");
  Clock tg_clock(tg), ci_clock(ci);
  configure_and_start(tg);
  configure_and_start(ci);
  kinematics::LwrKinematics kin(urdf_path(), "flange");

  CartesianCommand c;
  c.velocity[2] = 0.04;
  c.stiffness[2] = 4000.0;
  c.damping[2] = 80.0;
  c.tool = urdf_tool();
  c.force_limit[2] = 20.0;  // the stop law on: (18) and the relief every cycle
  c.force_brake[2] = 10.0;
  const HostMatrix flat = HostCodec<CartesianCommand>::to_host(c);
  JointVector q;
  q << 0.2, 0.6, -0.3, -1.4, 0.4, 0.8, -0.5;
  const Jacobian j = kin.jacobian(q);
  const Eigen::Isometry3d w = kin.forward(q);

  double sink = 0.0;
  long allocations = 0;
  for (int cycle = 0; cycle < 200; ++cycle) {
    if (cycle % 10 == 0) {  // the host side may allocate
      ASSERT_EQ(tg.port("command")->host_write(flat).message, "");
    }
    heap::begin();
    q[0] += 1e-5;
    flange.write(w);
    q_in.write(q);
    jacobian.write(j);
    wrench.write(Vector6::Zero());
    tg_wrench.write(Vector6::Constant(0.2 * cycle));  // rising past F_l: the law relieves D
    tg_clock.step();
    ci_clock.step();
    allocations += heap::end();
  }
  EXPECT_EQ(allocations, 0);
  sink += torque.get()[0];
  EXPECT_EQ(tg.state(), TaskState::Running);
  EXPECT_EQ(ci.state(), TaskState::Running);
  EXPECT_NE(sink, 0.0);
}
