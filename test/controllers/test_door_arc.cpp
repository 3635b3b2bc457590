// The compliant-direction decision of the trajectory generator over a 90° door arc.
//
// A kinematic door: the tool is rigidly on the handle, 0.4 m from the hinge; the handle's z axis
// (the tool's, E) is the tangent of the arc, the pulling direction. The door turns under the
// force the impedance law (10)-(12) exerts along E's z, through the door's and the arm's inertia
// and a hinge damper; the task layer pulls as in (15)-(18) every 10 ms and stops at 90° (17).
// Run with D following the measured pose in the compliant directions, and as (8) is written.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "controllers/impedance_law.hpp"
#include "controllers/trajectory_generator.hpp"
#include "harness.hpp"

using namespace safedoor::control::test;  // with safedoor, safedoor::control and Eigen's Isometry3d, Vector3d
using Eigen::Matrix3d;

namespace {

struct Door {
  double radius_m = 0.4;
  double angle_rad = 0.0, rate_rad_per_s = 0.0;
  double inertia = 0.1 + 3.0 * 0.4 * 0.4;  // door leaf, and 3 kg of arm at the handle (kg m²)
  double hinge_damping = 0.5;              // Nms/rad

  // The handle frame = E: x radial (away from the hinge), z the tangent in the opening direction.
  Isometry3d handle() const {
    const Matrix3d turn = Eigen::AngleAxisd(angle_rad, Vector3d::UnitZ()).toRotationMatrix();
    Matrix3d closed;
    closed.col(0) = Vector3d::UnitX();
    closed.col(1) = -Vector3d::UnitZ();
    closed.col(2) = Vector3d::UnitY();
    Isometry3d e = Isometry3d::Identity();
    e.linear() = turn * closed;
    e.translation() = turn * Vector3d(radius_m, 0.0, 0.0);
    return e;
  }
  void step(double pull_n, double dt) {
    rate_rad_per_s += dt * (radius_m * pull_n - hinge_damping * rate_rad_per_s) / inertia;
    angle_rad += dt * rate_rad_per_s;
  }
};

// (18) with the paper's thresholds.
double pull_velocity(double force_z) {
  const double v_max = 0.04, f0 = 10.0, fl = 20.0;
  if (force_z <= f0) return v_max;
  if (force_z <= fl) return v_max * (1.0 - (force_z - f0) / (fl - f0));
  return 0.0;
}

struct ArcResult {
  bool stopped = false;
  double final_angle_deg = 0.0;
  double peak_force_z = 0.0;
  double max_other_force = 0.0;        // |F| on x, y, ax, ay, az
  double max_orientation_error = 0.0;  // |rotation part of the spring (10)|, rad
  double max_lateral_offset = 0.0;     // |x, y part of the spring|, m
  double final_z_axes_angle = 0.0;     // between D's and E's z axes, rad
  Vector6 stiffened_wrench;            // what (12) would give at the end with K = 4000 N/m, 50 Nm/rad
};

ArcResult open_door(bool follow_measured) {
  Probe probe;
  TrajectoryGenerator tg("TG");
  Feed<Isometry3d> flange(probe, tg, "msrCartPos");
  Tap<ImpedanceSetpoint> setpoint(probe, tg, "setpoint");
  Clock clock(tg);
  EXPECT_TRUE(tg.set_property("compliant_follow_measured", Value(follow_measured)).ok);
  configure_and_start(tg);

  const Isometry3d tool = urdf_tool();
  Door door;
  ArcResult out;
  const Vector3d n0 = door.handle().linear().col(2);  // (16)
  Isometry3d previous = door.handle();
  double force_z = 0.0;
  Isometry3d last_e = previous;  // the E of the last setpoint
  for (int cycle = 0; cycle < 30000 && !(out.stopped && cycle % 1000 == 0); ++cycle) {
    const Isometry3d e = door.handle();
    if (cycle % 10 == 0) {  // the task layer, (15)-(18)
      CartesianCommand c;
      c.tool = tool;
      c.stiffness[2] = 4000.0;
      c.damping[2] = 80.0;
      out.stopped = out.stopped || n0.dot(e.linear().col(2)) <= 0.0;  // (17)
      c.velocity[2] = out.stopped ? 0.0 : pull_velocity(force_z);
      EXPECT_EQ(tg.port("command")->host_write(HostCodec<CartesianCommand>::to_host(c)).message, "");
    }
    flange.write(e * tool.inverse());
    clock.step();
    const ImpedanceSetpoint& sp = setpoint.get();
    const Vector6 spring = spring_in_tool(e, sp.desired);
    const Vector6 f = impedance_wrench(spring, twist_in_tool(previous, e, 0.001), sp.stiffness, sp.damping, sp.force);
    force_z = f[2];
    out.peak_force_z = std::max(out.peak_force_z, f[2]);
    Vector6 other = f;
    other[2] = 0.0;
    out.max_other_force = std::max(out.max_other_force, other.norm());
    out.max_orientation_error = std::max(out.max_orientation_error, spring.tail<3>().norm());
    out.max_lateral_offset = std::max(out.max_lateral_offset, spring.head<2>().norm());
    previous = last_e = e;
    door.step(f[2], 0.001);
  }
  const Isometry3d& e = last_e;
  const Isometry3d d = setpoint.last.desired;
  out.final_angle_deg = door.angle_rad * 180.0 / M_PI;
  out.final_z_axes_angle = std::acos(std::clamp(d.linear().col(2).dot(e.linear().col(2)), -1.0, 1.0));
  Vector6 k;
  k << 4000, 4000, 4000, 50, 50, 50;
  out.stiffened_wrench = impedance_wrench(spring_in_tool(e, d), Vector6::Zero(), k, Vector6::Zero(), Vector6::Zero());
  return out;
}

}  // namespace

TEST(CompliantDirections, FollowingTheMeasuredPoseOpensTheDoorWithDAlignedToTheTool) {
  const ArcResult r = open_door(true);
  EXPECT_TRUE(r.stopped);
  EXPECT_GE(r.final_angle_deg, 90.0);
  EXPECT_LT(r.final_angle_deg, 92.0);
  EXPECT_LT(r.peak_force_z, 10.0);  // below the braking threshold F_0 of the paper
  EXPECT_EQ(r.max_other_force, 0.0);  // compliant in x, y, ax, ay, az (15)
  EXPECT_LT(r.max_orientation_error, 1e-9);
  EXPECT_LT(r.max_lateral_offset, 1e-9);
  EXPECT_LT(r.final_z_axes_angle, 1e-9);
  // Stiffening every direction at the end would pull only along z, where the spring already was.
  Vector6 off_z = r.stiffened_wrench;
  off_z[2] = 0.0;
  EXPECT_LT(off_z.norm(), 1e-5);
}

TEST(CompliantDirections, IntegratingDAsWrittenAlsoOpensTheDoorButDDriftsFromTheTool) {
  const ArcResult paper = open_door(false);
  const ArcResult follow = open_door(true);
  // The door opens as well: with zero stiffness the drift exerts no force...
  EXPECT_TRUE(paper.stopped);
  EXPECT_GE(paper.final_angle_deg, 90.0);
  EXPECT_LT(paper.final_angle_deg, 92.0);
  EXPECT_EQ(paper.max_other_force, 0.0);
  EXPECT_NEAR(paper.peak_force_z, follow.peak_force_z, 0.1 * follow.peak_force_z);
  // ...but D keeps its start orientation: 90° away from the tool, z axes crossed, and a sideways
  // offset; a stiffer task from there would jump by tens of Nm and N.
  EXPECT_GT(paper.max_orientation_error, 85.0 * M_PI / 180.0);
  EXPECT_GT(paper.final_z_axes_angle, 85.0 * M_PI / 180.0);
  EXPECT_GT(paper.max_lateral_offset, 5e-4);
  EXPECT_GT(paper.stiffened_wrench.tail<3>().norm(), 70.0);
  Vector6 off_z = paper.stiffened_wrench;
  off_z[2] = 0.0;
  EXPECT_GT(off_z.head<3>().norm(), 2.0);
}
