// The trajectory generator, (6)-(9): start, integration, copying, the watchdog.
#include "controllers/trajectory_generator.hpp"

#include <gtest/gtest.h>

#include "controllers/impedance_law.hpp"
#include "harness.hpp"

using namespace safedoor::control::test;  // with safedoor, safedoor::control and Eigen's Isometry3d, Vector3d

namespace {

// The paper's command of (15): motion, stiffness and damping along z only.
CartesianCommand pull(double v_z, const Isometry3d& tool = urdf_tool()) { return along_z(v_z, 4000.0, 80.0, tool); }

Isometry3d some_flange() {
  Isometry3d w = Isometry3d::Identity();
  w.translation() = Vector3d(0.45, 0.2, 0.8);
  w.linear() = Eigen::AngleAxisd(0.7, Vector3d(0.3, 1.0, -0.2).normalized()).toRotationMatrix();
  return w;
}

struct Rig : GeneratorRig {
  Tap<bool> tripped{probe, tg, "watchdogTripped"};
  // One 1 ms cycle with the flange at `w`.
  const ImpedanceSetpoint& step(const Isometry3d& w) {
    flange.write(w);
    clock.step();
    return setpoint.get();
  }
  // `cycles` cycles with the flange at `w`, `c` sent at the task period (every 10 cycles, the first included).
  void run_at_task_period(const CartesianCommand& c, const Isometry3d& w, int cycles) {
    for (int cycle = 0; cycle < cycles; ++cycle) {
      if (cycle % 10 == 0) send(c);
      step(w);
    }
  }
};

// Where most tests hold the flange, and the tool frame E there.
const Isometry3d kFlange = some_flange();
const Isometry3d kE0 = kFlange * urdf_tool();

double distance(const Isometry3d& a, const Isometry3d& b) { return (a.matrix() - b.matrix()).norm(); }

}  // namespace

TEST(TrajectoryGenerator, FirstCycleCopiesTheMeasuredToolPoseIntoD) {
  Rig r;
  configure_and_start(r.tg);
  r.send(pull(0.0));
  const ImpedanceSetpoint& sp = r.step(some_flange());
  EXPECT_LT(distance(sp.desired, some_flange() * urdf_tool()), 1e-12);  // (6), (9)
}

TEST(TrajectoryGenerator, WritesNothingBeforeTheFirstMeasuredPose) {
  Rig r;
  configure_and_start(r.tg);
  r.send(pull(0.04));
  r.clock.step();
  EXPECT_FALSE(r.setpoint.read());
}

TEST(TrajectoryGenerator, ConstantVelocityForOneSecondMovesDAlongEsZ) {
  Rig r;
  configure_and_start(r.tg);
  r.run_at_task_period(pull(0.04), kFlange, 1000);
  const Isometry3d d = r.setpoint.last.desired;
  const Vector3d moved = d.translation() - kE0.translation();
  EXPECT_NEAR((moved - 0.04 * kE0.linear().col(2)).norm(), 0.0, 1e-12);  // 0.04 m/s for 1 s, (8)
  EXPECT_LT((d.linear() - kE0.linear()).norm(), 1e-12);
  EXPECT_FALSE(r.setpoint.last.velocity_zeroed_by_watchdog);
}

TEST(TrajectoryGenerator, AngularVelocityTurnsDAboutEsAxis) {
  Rig r;
  configure_and_start(r.tg);
  CartesianCommand c = pull(0.0);
  c.velocity = axis6(5, 0.5);
  c.stiffness = Vector6::Constant(100.0);  // stiff everywhere, so nothing is followed
  r.run_at_task_period(c, kFlange, 1000);
  const Vector6 s = spring_in_tool(kE0, r.setpoint.last.desired);
  EXPECT_NEAR((s - axis6(5, 0.5)).norm(), 0.0, 1e-9);
}

TEST(TrajectoryGenerator, CopiesStiffnessDampingForceAndTool) {
  Rig r;
  configure_and_start(r.tg);
  CartesianCommand c = pull(0.0);
  c.stiffness << 1, 2, 3, 4, 5, 6;
  c.damping << 7, 8, 9, 10, 11, 12;
  c.force << 0.1, 0.2, 0.3, 0.4, 0.5, 0.6;
  r.send(c);
  const ImpedanceSetpoint& sp = r.step(some_flange());  // (7)
  EXPECT_EQ(sp.stiffness, c.stiffness);
  EXPECT_EQ(sp.damping, c.damping);
  EXPECT_EQ(sp.force, c.force);
  EXPECT_TRUE(sp.tool.isApprox(urdf_tool()));
}

TEST(TrajectoryGenerator, KeepsTheLastCommandBetweenTaskPeriods) {
  Rig r;
  configure_and_start(r.tg);
  r.send(pull(0.04));
  for (int cycle = 0; cycle < 40; ++cycle) r.step(kFlange);  // 40 ms < watchdog_s: the velocity stands
  EXPECT_NEAR(spring_in_tool(kE0, r.setpoint.last.desired)[2], 40 * 0.04e-3, 1e-12);
  EXPECT_EQ(r.setpoint.last.stiffness[2], 4000.0);
  EXPECT_FALSE(r.tripped.get());
}

TEST(TrajectoryGenerator, WatchdogZeroesTheVelocityWithoutAJump) {
  Rig r;
  configure_and_start(r.tg);
  r.send(pull(0.04));
  double previous_z = 0.0;
  int first_trip = -1;
  for (int cycle = 0; cycle < 200; ++cycle) {
    const ImpedanceSetpoint& sp = r.step(kFlange);
    const double z = spring_in_tool(kE0, sp.desired)[2];
    EXPECT_LE(z - previous_z, 0.04e-3 + 1e-12) << cycle;  // never more than one step: no jump
    EXPECT_GE(z - previous_z, -1e-12) << cycle;
    previous_z = z;
    if (sp.velocity_zeroed_by_watchdog && first_trip < 0) first_trip = cycle;
  }
  // The command arrived in cycle 0 (t = 0); the cycle at t > 0.05 s is the 51st.
  EXPECT_EQ(first_trip, 51);
  EXPECT_TRUE(r.tripped.get());
  EXPECT_NEAR(previous_z, 51 * 0.04e-3, 1e-12);  // D stopped where it was
  EXPECT_EQ(r.setpoint.last.stiffness[2], 4000.0);  // and the impedance stays
  // A new command clears the trip and the motion resumes from there.
  r.send(pull(0.04));
  const ImpedanceSetpoint& sp = r.step(kFlange);
  EXPECT_FALSE(sp.velocity_zeroed_by_watchdog);
  EXPECT_NEAR(spring_in_tool(kE0, sp.desired)[2], 52 * 0.04e-3, 1e-12);
}

TEST(TrajectoryGenerator, BeforeAnyCommandTheArmFloatsAndDFollowsE) {
  Rig r;
  configure_and_start(r.tg);
  Isometry3d w = some_flange();
  for (int cycle = 0; cycle < 30; ++cycle) {
    w.translation().x() += 1e-3;  // someone pushes the floating arm
    const ImpedanceSetpoint& sp = r.step(w);
    EXPECT_LT(distance(sp.desired, w), 1e-12);  // no tool yet: E = W
    EXPECT_EQ(sp.stiffness, Vector6::Zero());
  }
}

TEST(TrajectoryGenerator, InitialStiffnessHoldsTheStartPose) {
  Rig r;
  ASSERT_TRUE(r.tg.set_property("initial_stiffness", Value(Eigen::MatrixXd(Vector6::Constant(500.0)))).ok);
  configure_and_start(r.tg);
  const Isometry3d w0 = some_flange();
  r.step(w0);
  Isometry3d w = w0;
  for (int cycle = 0; cycle < 30; ++cycle) {
    w.translation().x() += 1e-3;  // pushed away, D stays at the start pose (6)
    EXPECT_LT(distance(r.step(w).desired, w0), 1e-12);
  }
}

TEST(TrajectoryGenerator, ANewToolReBasesDSoTheFlangeTargetStays) {
  Rig r;
  configure_and_start(r.tg);
  CartesianCommand stiff = pull(0.04);
  stiff.stiffness = Vector6::Constant(1000.0);
  r.run_at_task_period(stiff, kFlange, 20);
  const Isometry3d flange_target = r.setpoint.last.desired * urdf_tool().inverse();
  stiff.velocity.setZero();
  stiff.tool = Isometry3d::Identity();
  r.send(stiff);
  const ImpedanceSetpoint& sp = r.step(kFlange);
  EXPECT_LT(distance(sp.desired * sp.tool.inverse(), flange_target), 1e-12);
}

TEST(TrajectoryGenerator, RefusesABadCommandFromTheHostWithTheReason) {
  Rig r;
  configure_and_start(r.tg);
  CartesianCommand c = pull(0.04);
  c.stiffness[0] = -1.0;
  Result negative = r.tg.port("command")->host_write(HostCodec<CartesianCommand>::to_host(c));
  EXPECT_FALSE(negative);
  EXPECT_NE(negative.message.find("stiffness must not be negative"), std::string::npos) << negative.message;
  Result short_one = r.tg.port("command")->host_write(Eigen::MatrixXd::Zero(40, 1));
  EXPECT_FALSE(short_one);
  EXPECT_NE(short_one.message.find("expected 53 values"), std::string::npos) << short_one.message;
}

TEST(TrajectoryGenerator, ABadCommandFromAComponentStopsDAndSaysWhy) {
  Probe probe;
  TrajectoryGenerator tg("TG");
  Feed<Isometry3d> flange(probe, tg, "msrCartPos");
  Feed<CartesianCommand> command(probe, tg, "command");
  Tap<ImpedanceSetpoint> setpoint(probe, tg, "setpoint");
  Clock clock(tg);
  configure_and_start(tg);
  command.write(pull(0.04));
  flange.write(some_flange());
  clock.step();
  const Isometry3d before = setpoint.get().desired;
  CartesianCommand bad = pull(0.04);
  bad.velocity[2] = std::nan("");
  command.write(bad);
  for (int i = 0; i < 5; ++i) clock.step();
  EXPECT_EQ(tg.state(), TaskState::RunTimeError);
  EXPECT_NE(tg.message().find("not finite"), std::string::npos) << tg.message();
  EXPECT_LT(distance(setpoint.get().desired, before), 1e-12);  // held, still published
}

TEST(TrajectoryGenerator, CommandCodecRoundTripsIn53Values) {
  CartesianCommand c = pull(0.03);
  c.force << 1, 2, 3, 4, 5, 6;
  c.segment_time_s = 0.01;
  c.force_limit[2] = -20.0;
  c.force_brake[2] = 10.0;
  const Eigen::MatrixXd flat = HostCodec<CartesianCommand>::to_host(c);
  ASSERT_EQ(flat.size(), 53);
  EXPECT_EQ(flat(41 + 2), -20.0);      // force_limit z
  EXPECT_EQ(flat(47 + 2), 10.0);       // force_brake z
  EXPECT_EQ(flat(2), 0.03);            // velocity z
  EXPECT_EQ(flat(24 + 3), 0.0);        // tool (0,3): x translation
  EXPECT_EQ(flat(24 + 11), 0.10);      // tool (2,3): z translation, row-major
  EXPECT_EQ(flat(40), 0.01);
  CartesianCommand back;
  ASSERT_EQ(HostCodec<CartesianCommand>::from_host(flat.transpose(), back).message, "");
  EXPECT_EQ(back.force, c.force);
  EXPECT_EQ(back.force_limit, c.force_limit);
  EXPECT_EQ(back.force_brake, c.force_brake);
  EXPECT_TRUE(back.tool.isApprox(c.tool));
  ImpedanceSetpoint sp;
  sp.desired = some_flange();
  sp.velocity_zeroed_by_watchdog = true;
  ImpedanceSetpoint sp_back;
  ASSERT_EQ(HostCodec<ImpedanceSetpoint>::from_host(HostCodec<ImpedanceSetpoint>::to_host(sp), sp_back).message, "");
  EXPECT_TRUE(sp_back.desired.isApprox(sp.desired));
  EXPECT_TRUE(sp_back.velocity_zeroed_by_watchdog);
}
