// The stop law "bounded" (controllers/stop_law.hpp): (18) every cycle on the measured force, and D pulled
// back while the force exceeds F_l; a command without force limits keeps the paper's (8).
#include "controllers/stop_law.hpp"

#include <gtest/gtest.h>

#include "controllers/impedance_law.hpp"
#include "controllers/trajectory_generator.hpp"
#include "harness.hpp"

using namespace safedoor::control::test;  // with safedoor, safedoor::control and Eigen's Isometry3d, Vector3d

namespace {

CartesianCommand bounded_pull(double v_z, double f_limit_z) {
  CartesianCommand c = along_z(v_z, 1000.0, 160.0);
  c.force_limit = axis6(2, f_limit_z);
  c.force_brake = axis6(2, 10.0);
  return c;
}

struct Rig : GeneratorRig {
  Feed<Vector6> wrench{probe, tg, "estExtTcpFT"};
  // One cycle with the flange at identity and the tool exerting f_z along E's z (the KRC's estimate at the
  // flange is the wrench on the robot: minus that, moved to W).
  const ImpedanceSetpoint& step(double f_z) {
    flange.write(Isometry3d::Identity());
    wrench.write(-wrench_tool_to_flange(urdf_tool(), axis6(2, f_z)));
    clock.step();
    return setpoint.get();
  }
};

// How far D is ahead of E along E's z.
double lead_z(const ImpedanceSetpoint& sp) { return spring_in_tool(urdf_tool(), sp.desired)[2]; }

}  // namespace

TEST(StopLaw, BrakingFactorIsEighteen) {
  EXPECT_EQ(braking_factor(5.0, 10.0, 20.0), 1.0);
  EXPECT_EQ(braking_factor(10.0, 10.0, 20.0), 1.0);
  EXPECT_DOUBLE_EQ(braking_factor(15.0, 10.0, 20.0), 0.5);
  EXPECT_EQ(braking_factor(20.0, 10.0, 20.0), 0.0);
  EXPECT_EQ(braking_factor(25.0, 10.0, 20.0), 0.0);
}

TEST(StopLaw, BrakesOnlyAMotionInTheLimitsSense) {
  const Vector6 limit = axis6(2, -20.0), brake = axis6(2, 10.0);  // a push along -z, resisted by -F_z
  EXPECT_DOUBLE_EQ(braked_velocity(axis6(2, -0.04), axis6(2, -15.0), limit, brake)[2], -0.02);
  EXPECT_EQ(braked_velocity(axis6(2, 0.04), axis6(2, -15.0), limit, brake)[2], 0.04);  // away from the push
  EXPECT_EQ(braked_velocity(axis6(2, -0.04), axis6(2, 15.0), limit, brake)[2], -0.04);  // a pull resists nothing
  EXPECT_EQ(braked_velocity(axis6(2, -0.04), axis6(2, -15.0), Vector6::Zero(), brake)[2], -0.04);  // no law
}

TEST(StopLaw, RelievesTheExcessAlongEsAxis) {
  Isometry3d e = Isometry3d::Identity();
  e.linear() = Eigen::AngleAxisd(0.5, Vector3d::UnitX()).toRotationMatrix();
  const Isometry3d d = e * Eigen::Translation3d(0.0, 0.0, 0.02);  // 20 mm ahead: 20 N at 1000 N/m
  const Isometry3d relieved = relieved_desired(d, e, axis6(2, 26.0), axis6(2, 20.0), axis6(2, 1000.0), 0.5);
  EXPECT_NEAR(spring_in_tool(e, relieved)[2], 0.02 - 0.5 * 6.0 / 1000.0, 1e-15);
  EXPECT_NEAR(spring_in_tool(e, relieved).head<2>().norm(), 0.0, 1e-15);
  // Below F_l, or without stiffness, D stays.
  EXPECT_LT((relieved_desired(d, e, axis6(2, 19.0), axis6(2, 20.0), axis6(2, 1000.0), 0.5).matrix() - d.matrix()).norm(), 1e-15);
  EXPECT_LT((relieved_desired(d, e, axis6(2, 26.0), axis6(2, 20.0), Vector6::Zero(), 0.5).matrix() - d.matrix()).norm(), 1e-15);
}

TEST(StopLaw, GeneratorBrakesEveryCycleAndHoldsNoMoreThanFl) {
  Rig r;
  ASSERT_TRUE(r.tg.set_property("force_relief_lead_s", Value(0.0)).ok);  // on the force itself
  configure_and_start(r.tg);
  r.send(bounded_pull(0.04, 20.0));
  r.step(0.0);
  const double before = lead_z(r.setpoint.last);
  r.step(15.0);  // (18) at half speed this cycle, not a task period later
  EXPECT_NEAR(lead_z(r.setpoint.last) - before, 0.02 * 0.001, 1e-12);
  const double at_limit = lead_z(r.step(20.0));
  EXPECT_NEAR(at_limit, lead_z(r.step(20.0)), 1e-15);  // F_l: D stands
  const double relieved = lead_z(r.step(30.0));        // 10 N above F_l: D comes back by gain * 10 N / K
  EXPECT_NEAR(at_limit - relieved, 1.0 * 10.0 / 1000.0, 1e-12);  // the default gain: all of the excess
}

TEST(StopLaw, GeneratorRelievesARisingForceBeforeItReachesFl) {
  Rig r;  // the default: 2 ms ahead at the present rate
  configure_and_start(r.tg);
  r.send(bounded_pull(0.0, 20.0));
  r.step(10.0);
  const double before = lead_z(r.setpoint.last);
  const double after = lead_z(r.step(16.0));  // 6 N a cycle: 28 N in 2 ms, 8 N above F_l
  EXPECT_NEAR(before - after, 1.0 * 8.0 / 1000.0, 1e-12);
  EXPECT_NEAR(after, lead_z(r.step(16.0)), 1e-15);  // steady below F_l: D stands
}

TEST(StopLaw, CutsTheLeadOfAToolFasterThanCommanded) {
  Isometry3d e = Isometry3d::Identity();
  e.linear() = Eigen::AngleAxisd(0.5, Vector3d::UnitX()).toRotationMatrix();
  const Isometry3d d = e * Eigen::Translation3d(0.0, 0.0, 0.02);  // 20 N ahead at 1000 N/m
  const Vector6 limit = axis6(2, 20.0), k = axis6(2, 1000.0), b = axis6(2, 160.0), v_cmd = axis6(2, 0.04);
  // 0.05 m/s against 0.04 commanded, resisted by 4 N: the spring may hold B v + f = 8 + 4 N, 12 mm.
  const Isometry3d cut = speed_bounded_desired(d, e, axis6(2, 0.05), v_cmd, axis6(2, 4.0), limit, k, b, 1.0);
  EXPECT_NEAR(spring_in_tool(e, cut)[2], 0.012, 1e-15);
  EXPECT_NEAR(spring_in_tool(e, cut).head<2>().norm(), 0.0, 1e-15);
  const auto unchanged = [&](const Isometry3d& out) { return (out.matrix() - d.matrix()).norm() < 1e-15; };
  EXPECT_TRUE(unchanged(speed_bounded_desired(d, e, axis6(2, 0.039), v_cmd, axis6(2, 4.0), limit, k, b, 1.0)));
  EXPECT_TRUE(unchanged(speed_bounded_desired(d, e, axis6(2, 0.05), v_cmd, axis6(2, 4.0), limit, k, b, 0.0)));
  EXPECT_TRUE(unchanged(speed_bounded_desired(d, e, axis6(2, 0.05), v_cmd, axis6(2, 4.0), Vector6::Zero(), k, b, 1.0)));
  EXPECT_TRUE(unchanged(speed_bounded_desired(d, e, axis6(2, 0.05), Vector6::Zero(), axis6(2, 4.0), limit, k, b, 1.0)));
  // A lead already within what the damper and the door take is kept.
  EXPECT_TRUE(unchanged(speed_bounded_desired(d, e, axis6(2, 0.05), v_cmd, axis6(2, 15.0), limit, k, b, 1.0)));
}

TEST(StopLaw, AnticipatesOnlyARisingResistingForce) {
  const Vector6 limit = axis6(2, -20.0);  // a push: the resisting force is -F_z
  EXPECT_DOUBLE_EQ(anticipated_wrench(axis6(2, -16.0), axis6(2, -10.0), 2.0, limit)[2], -28.0);
  EXPECT_DOUBLE_EQ(anticipated_wrench(axis6(2, -10.0), axis6(2, -16.0), 2.0, limit)[2], -10.0);
  EXPECT_DOUBLE_EQ(anticipated_wrench(axis6(2, -16.0), axis6(2, -10.0), 2.0, Vector6::Zero())[2], -16.0);
  // A force that pulled the tool along (the door closing onto it) and lets go rises fast, but is no stop.
  EXPECT_DOUBLE_EQ(anticipated_wrench(axis6(2, 15.0), axis6(2, 1.0), 2.0, limit)[2], 15.0);
  EXPECT_DOUBLE_EQ(anticipated_wrench(axis6(2, 1.0), axis6(2, -14.0), 2.0, axis6(2, 20.0))[2], 1.0);
}

TEST(StopLaw, WithoutForceLimitsTheGeneratorIgnoresTheForce) {
  Rig r;
  configure_and_start(r.tg);
  CartesianCommand paper = bounded_pull(0.04, 0.0);
  paper.force_brake.setZero();
  r.send(paper);
  r.step(0.0);
  const double before = lead_z(r.setpoint.last);
  r.step(50.0);
  EXPECT_NEAR(lead_z(r.setpoint.last) - before, 0.04 * 0.001, 1e-12);  // (8) as commanded
}

TEST(StopLaw, RefusesALimitBelowItsBrake) {
  CartesianCommand c = bounded_pull(0.04, 20.0);
  c.force_brake[2] = 25.0;
  EXPECT_STREQ(command_problem(c), "force limit: translational axes only, above the force brake");
  c = bounded_pull(0.04, 20.0);
  c.force_limit[4] = 1.0;
  EXPECT_STREQ(command_problem(c), "force limit: translational axes only, above the force brake");
}
