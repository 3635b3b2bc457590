// The door hinge's mechanics beyond what the MJCF's joint carries (door_scene.cpp: MuJoCo damping for
// hinge_damping, frictionloss for hinge_friction, stiffness about 0 deg for spring): the return spring's
// preload, the catch, the breakaway friction and a compliant stop, computed every physics step.
// docs/doors.md has the model; the torques are about the hinge axis, positive opening.
//
// Breakaway (hinge_static_friction above hinge_friction): a door at rest sticks, held by a stiff,
// critically damped spring anchored where it came to rest, up to the static friction; beyond it the door
// slips, and MuJoCo's frictionloss (dynamic) brakes it until it is at rest again. (MuJoCo's dry friction
// alone is a soft constraint: under a load below it the joint creeps, so it cannot hold a breakaway.)
//
// Per step (ArmPhysics::step): apply() before mj_step2 writes the hinge's qfrc_applied from the present
// angle and rate and decides stick or slip; after mj_step2, update_friction() sets the hinge's
// frictionloss for the next step (0 while stuck, the dynamic value while slipping). Neither allocates,
// locks or throws.
#pragma once

#include "lwr_sim/door_keys.hpp"

#include <mujoco/mujoco.h>

namespace safedoor::sim {

// A compliant stop's restitution e at the approach rate q'_0 (a rubber buffer met at v_max on a 0.4 m
// door) gives Hunt-Crossley's damping (Lankarani-Nikravesh): lambda / k = 3 (1 - e^2) / (4 q'_0).
constexpr double kStopRestitution = 0.5;
constexpr double kStopReferenceRateRadPerS = 0.1;
constexpr double kStopDampingSPerRad =
    3.0 * (1.0 - kStopRestitution * kStopRestitution) / (4.0 * kStopReferenceRateRadPerS);

struct HingeModel {
  double spring_nm_per_rad = 0.0;   // MuJoCo's joint stiffness (in the MJCF), here for the formulas
  double preload_nm = 0.0;          // closing torque at 0 deg
  double dynamic_friction_nm = 0.0;
  double static_friction_nm = 0.0;  // breakaway, >= dynamic
  double catch_torque_nm = 0.0;     // closing torque on the closed door
  double catch_width_rad = 0.0;
  double stop_rad = 0.0;            // compliant stop at this angle (stop_stiffness > 0 only)
  double stop_stiffness_nm_per_rad = 0.0;  // 0: no compliant stop (none, or the joint's limit)
  double stop_damping_s_per_rad = 0.0;  // Hunt-Crossley's lambda / k: push = k d (1 + this * d')
  double rest_rad_per_s = 0.005;    // below this rate the door is at rest: the breakaway holds it
  double stick_stiffness_nm_per_rad = 0.0;  // the anchor's spring while stuck (from inertia and step)
  double stick_damping_nms = 0.0;

  bool sticky() const noexcept { return static_friction_nm > dynamic_friction_nm; }

  static HingeModel from(const DoorKeys& keys, double door_inertia_kgm2, double timestep_s = 0.0005);
};

// The torques, positive opening (N m).
double spring_torque(const HingeModel& h, double angle_rad);            // -(preload + k angle)
double catch_torque(const HingeModel& h, double angle_rad);             // -T (1 - q/w)^2 within w, else 0
double stop_torque(const HingeModel& h, double angle_rad, double rate_rad_per_s);  // pushes back, never pulls

class HingeMechanics {
 public:
  // Finds the hinge in m (no door: every call does nothing). Configure time.
  void attach(const mjModel* m, const DoorKeys& keys);
  bool attached() const noexcept { return dof_ >= 0; }
  const HingeModel& model() const noexcept { return h_; }

  void apply(mjData* d) noexcept;
  void update_friction(mjModel* m) const noexcept;
  bool stuck() const noexcept { return stuck_; }

 private:
  double stick_torque(double q, double qd) noexcept;  // updates stick / slip

  HingeModel h_;
  int dof_ = -1, qpos_ = -1;
  bool stuck_ = false;
  double anchor_rad_ = 0.0;
};

}  // namespace safedoor::sim
