// The Cartesian impedance component, (10)-(14), on the URDF model of the arm.
#include "controllers/cartesian_impedance.hpp"

#include <gtest/gtest.h>

#include "controllers/impedance_law.hpp"
#include "controllers/register.hpp"
#include "harness.hpp"
#include "kinematics/lwr_kinematics.hpp"
#include "runtime/factory.hpp"

using namespace safedoor::control::test;  // with safedoor, safedoor::control and Eigen's Isometry3d, Vector3d

namespace {

JointVector some_q() {
  JointVector q;
  q << 0.2, 0.6, -0.3, -1.4, 0.4, 0.8, -0.5;
  return q;
}

struct Rig {
  Probe probe;
  CartesianImpedance ci{"Impedance"};
  Feed<JointVector> q{probe, ci, "msrJntPos"};
  Feed<ImpedanceSetpoint> setpoint{probe, ci, "setpoint"};
  Feed<Jacobian> jacobian{probe, ci, "jacobian"};
  Feed<Vector6> wrench{probe, ci, "estExtTcpFT"};
  Tap<JointVector> torque{probe, ci, "cmdJntTrq"};
  Tap<JointVector> q_cmd{probe, ci, "cmdJntPos"};
  Tap<JointVector> stiff{probe, ci, "cmdJntStiff"};
  Tap<JointVector> damp{probe, ci, "cmdJntDamp"};
  Tap<Isometry3d> tool_pose{probe, ci, "toolPose"};
  Tap<Vector6> tool_wrench{probe, ci, "toolWrench"};
  Tap<Vector6> tool_twist{probe, ci, "toolTwist"};
  Tap<bool> saturated{probe, ci, "saturated"};
  Tap<int64_t> saturated_cycles{probe, ci, "saturatedCycles"};
  Clock clock{ci};
  kinematics::LwrKinematics kin{urdf_path(), "flange"};

  Isometry3d tool_at(const JointVector& joints) { return kin.forward(joints) * urdf_tool(); }
  // A setpoint whose D is E displaced by `offset` (in E), along z stiff only.
  ImpedanceSetpoint pull(const JointVector& joints, const Vector3d& offset) {
    ImpedanceSetpoint sp;
    sp.tool = urdf_tool();
    sp.desired = tool_at(joints) * Eigen::Translation3d(offset);
    sp.stiffness[2] = 4000.0;
    sp.damping[2] = 80.0;
    return sp;
  }
  // Started with D at E's pose at `joints`, one cycle measured there: the tool at rest at D.
  void start_at_rest(const JointVector& joints) {
    configure_and_start(ci);
    setpoint.write(pull(joints, Vector3d::Zero()));
    q.write(joints);
    clock.step();
  }
  // The joint step that moves E by `distance` (m) along its own z axis from `joints`.
  JointVector step_along_tool_z(const JointVector& joints, double distance) {
    const Jacobian j_tcp = kinematics::LwrKinematics(urdf_path(), "tcp").jacobian(joints);
    Vector6 dx = Vector6::Zero();
    dx.head<3>() = tool_at(joints).linear().col(2) * distance;
    return j_tcp.completeOrthogonalDecomposition().solve(dx);
  }
};

}  // namespace

TEST(CartesianImpedance, WithoutASetpointCommandsZeroTorqueAndASlackJointSpring) {
  Rig r;
  configure_and_start(r.ci);
  r.q.write(some_q());
  r.clock.step();
  EXPECT_EQ(r.torque.get(), JointVector::Zero());
  EXPECT_EQ(r.q_cmd.get(), some_q());
  EXPECT_EQ(r.stiff.get(), JointVector::Zero());
  EXPECT_EQ(r.damp.get(), JointVector::Zero());
}

TEST(CartesianImpedance, WritesNothingBeforeTheFirstMeasurement) {
  Rig r;
  configure_and_start(r.ci);
  r.clock.step();
  EXPECT_FALSE(r.torque.read());
}

TEST(CartesianImpedance, AtTheDesiredPoseAndAtRestTheTorqueIsZero) {
  Rig r;
  configure_and_start(r.ci);
  r.setpoint.write(r.pull(some_q(), Vector3d::Zero()));
  for (int i = 0; i < 3; ++i) {
    r.q.write(some_q());
    r.clock.step();
  }
  EXPECT_LT(r.torque.get().norm(), 1e-9);
}

TEST(CartesianImpedance, AZSpringGivesTheTorquesOfAForceAlongTheToolZ) {
  Rig r;
  configure_and_start(r.ci);
  const JointVector q = some_q();
  r.setpoint.write(r.pull(q, Vector3d(0.003, -0.002, 0.01)));  // 1 cm along z, and off in x, y
  r.q.write(q);
  r.clock.step();
  // 4000 N/m * 1 cm = 40 N along E's z, nothing else (x, y compliant), at E's origin.
  Vector6 expected_e = Vector6::Zero();
  expected_e[2] = 40.0;
  const Isometry3d w = r.kin.forward(q);
  const JointVector expected = r.kin.jacobian(q).transpose() *
                           (Vector6() << w.linear() * wrench_tool_to_flange(urdf_tool(), expected_e).head<3>(),
                            w.linear() * wrench_tool_to_flange(urdf_tool(), expected_e).tail<3>())
                               .finished();
  EXPECT_NEAR((r.torque.get() - expected).norm(), 0.0, 1e-9);
  // Cross-check with the tcp Jacobian of the URDF, reference point E: τ = J_E^T [R_0E f_E; 0].
  kinematics::LwrKinematics tcp(urdf_path(), "tcp");
  Vector6 f0 = Vector6::Zero();
  f0.head<3>() = r.tool_at(q).linear() * expected_e.head<3>();
  EXPECT_NEAR((r.torque.get() - tcp.jacobian(q).transpose() * f0).norm(), 0.0, 1e-9);
  EXPECT_TRUE(r.tool_pose.get().isApprox(r.tool_at(q), 1e-12));
}

TEST(CartesianImpedance, DampingOpposesTheMeasuredVelocityOfTheTool) {
  Rig r;
  const JointVector q = some_q();
  r.start_at_rest(q);
  // Move the joints so that E moves 0.04 mm along its z in one cycle (0.04 m/s).
  const JointVector dq = r.step_along_tool_z(q, 0.04e-3);
  r.q.write(q + dq);
  r.clock.step();
  const Vector6 twist = r.tool_twist.get();
  EXPECT_NEAR(twist[2], 0.04, 1e-4);
  EXPECT_LT(twist.head<2>().norm(), 1e-4);
  // The spring (now 0.04 mm behind) and the damping both pull back: F_z = -4000*4e-5 - 80*0.04.
  const Isometry3d w = r.kin.forward(q + dq);
  Vector6 f_e = Vector6::Zero();
  f_e[2] = -4000.0 * 0.04e-3 - 80.0 * twist[2];
  const Vector6 f_w = wrench_tool_to_flange(urdf_tool(), f_e);
  Vector6 f0;
  f0 << w.linear() * f_w.head<3>(), w.linear() * f_w.tail<3>();
  EXPECT_NEAR((r.torque.get() - r.kin.jacobian(q + dq).transpose() * f0).norm(), 0.0, 1e-3);
}

// (11) over the time that really passed: a measurement that comes 2 ms after the last one (one lost)
// spans twice the motion, and the velocity must not read twice as fast.
TEST(CartesianImpedance, VelocityUsesTheTimeBetweenMeasurements) {
  Rig r;
  const JointVector q = some_q();
  r.start_at_rest(q);
  r.clock.step();  // a cycle without a new measurement
  r.q.write(q + r.step_along_tool_z(q, 0.08e-3));  // 0.08 mm in 2 ms: 0.04 m/s
  r.clock.step();
  EXPECT_NEAR(r.tool_twist.get()[2], 0.04, 2e-4);
}

TEST(CartesianImpedance, ToolWrenchIsTheForceTheToolExerts) {
  Rig r;
  configure_and_start(r.ci);
  Vector6 external;
  external << 1, -2, -15, 0.1, 0.2, -0.3;  // the door pulls the tool back along -z: resistance
  r.wrench.write(external);
  r.q.write(some_q());
  r.clock.step();
  EXPECT_EQ(r.tool_wrench.get(), -external);
  EXPECT_EQ(r.tool_wrench.get()[2], 15.0);  // resistance to the pull reads positive
}

TEST(CartesianImpedance, TorqueBeyondTheLimitsIsScaledAndCounted) {
  Rig r;
  configure_and_start(r.ci);
  ImpedanceSetpoint sp = r.pull(some_q(), Vector3d(0.0, 0.0, 0.5));
  sp.stiffness[2] = 1e5;  // 50 kN: far beyond what the joints can give
  r.setpoint.write(sp);
  for (int i = 0; i < 3; ++i) {
    r.q.write(some_q());
    r.clock.step();
  }
  const JointVector tau = r.torque.get();
  EXPECT_TRUE(r.saturated.get());
  EXPECT_EQ(r.saturated_cycles.get(), 3);
  EXPECT_LE((tau.cwiseAbs() - lwr_torque_limits()).maxCoeff(), 1e-9);
  EXPECT_NEAR((tau.cwiseAbs().cwiseQuotient(lwr_torque_limits())).maxCoeff(), 1.0, 1e-12);
}

TEST(CartesianImpedance, AJacobianThatDisagreesWithTheKrcStopsTheTorque) {
  Rig r;
  ASSERT_TRUE(r.ci.set_property("jacobian_tolerance", Value(1e-3)).ok);
  configure_and_start(r.ci);
  r.setpoint.write(r.pull(some_q(), Vector3d(0, 0, 0.01)));
  r.jacobian.write(r.kin.jacobian(some_q()));
  r.q.write(some_q());
  r.clock.step();
  EXPECT_EQ(r.ci.state(), TaskState::Running);
  EXPECT_GT(r.torque.get().norm(), 1.0);
  r.jacobian.write(Jacobian::Zero());
  r.q.write(some_q());
  r.clock.step();
  EXPECT_EQ(r.ci.state(), TaskState::RunTimeError);
  EXPECT_NE(r.ci.message().find("Jacobian differs"), std::string::npos) << r.ci.message();
  EXPECT_EQ(r.torque.get(), JointVector::Zero());
}

TEST(CartesianImpedance, AMissingModelIsRefusedWithItsPath) {
  CartesianImpedance ci("Impedance");
  ASSERT_TRUE(ci.set_property("urdf_path", Value(std::string("/nonexistent/lwr.urdf"))).ok);
  const Result r = ci.configure();
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("/nonexistent/lwr.urdf"), std::string::npos) << r.message;
}

TEST(Registration, BothComponentsAreCreatedByNameWithTheirPorts) {
  register_components();
  auto& f = ComponentFactory::instance();
  auto tg = f.create("TrajectoryGenerator", "TG");
  auto ci = f.create("CartesianImpedance", "Impedance");
  EXPECT_EQ(tg->port("command")->type_name(), "CartesianCommand");
  EXPECT_EQ(tg->port("setpoint")->type_name(), "ImpedanceSetpoint");
  EXPECT_EQ(ci->port("setpoint")->type_name(), "ImpedanceSetpoint");
  EXPECT_EQ(ci->port("cmdJntTrq")->type_name(), "Vector7");
  EXPECT_EQ(ci->port("jacobian")->type_name(), "Matrix6x7");
  EXPECT_TRUE(tg->port("command")->host_supported());
  EXPECT_NE(describe_component_types().find("compliant_follow_measured"), std::string::npos);
}
