#include "lwr_sim/hinge_mechanics.hpp"

#include "lwr_sim/door_scene.hpp"

#include <algorithm>
#include <cmath>

namespace safedoor::sim {
namespace {

double rad(double deg) { return deg * M_PI / 180.0; }

}  // namespace

HingeModel HingeModel::from(const DoorKeys& k, double door_inertia_kgm2, double timestep_s) {
  HingeModel h;
  h.spring_nm_per_rad = k.spring;
  h.preload_nm = k.spring_preload;
  h.dynamic_friction_nm = k.hinge_friction;
  h.static_friction_nm = std::max(k.hinge_static_friction, k.hinge_friction);  // 0: as the dynamic
  h.catch_torque_nm = k.catch_torque;
  h.catch_width_rad = rad(k.catch_width);
  if (k.blocked() && k.stop_stiffness > 0.0) {
    h.stop_rad = rad(k.blocked_at);
    h.stop_stiffness_nm_per_rad = k.stop_stiffness;
    // Hunt-Crossley: the damping grows with the penetration, so the contact force starts from zero.
    h.stop_damping_s_per_rad = kStopDampingSPerRad;
  }
  if (h.sticky()) {
    // Explicit and stable: sqrt(k / I) * step = 0.5 for the door alone, critically damped.
    h.stick_stiffness_nm_per_rad = 0.25 * door_inertia_kgm2 / (timestep_s * timestep_s);
    h.stick_damping_nms = 2.0 * std::sqrt(h.stick_stiffness_nm_per_rad * door_inertia_kgm2);
  }
  return h;
}

double spring_torque(const HingeModel& h, double q) { return -(h.preload_nm + h.spring_nm_per_rad * q); }

double catch_torque(const HingeModel& h, double q) {
  if (h.catch_torque_nm <= 0.0 || q >= h.catch_width_rad) return 0.0;
  const double open = std::max(q, 0.0) / h.catch_width_rad;  // 0 closed .. 1 at the catch's edge
  return -h.catch_torque_nm * (1.0 - open) * (1.0 - open);
}

double stop_torque(const HingeModel& h, double q, double qd) {
  if (h.stop_stiffness_nm_per_rad <= 0.0 || q <= h.stop_rad) return 0.0;
  const double push = h.stop_stiffness_nm_per_rad * (q - h.stop_rad) * (1.0 + h.stop_damping_s_per_rad * qd);
  return -std::max(push, 0.0);
}

void HingeMechanics::attach(const mjModel* m, const DoorKeys& keys) {
  const int joint = mj_name2id(m, mjOBJ_JOINT, kHingeJoint);
  dof_ = joint >= 0 ? m->jnt_dofadr[joint] : -1;
  qpos_ = joint >= 0 ? m->jnt_qposadr[joint] : -1;
  h_ = joint >= 0 ? HingeModel::from(keys, m->dof_M0[dof_], m->opt.timestep) : HingeModel{};
  stuck_ = false;
}

double HingeMechanics::stick_torque(double q, double qd) noexcept {
  if (!stuck_ && std::abs(qd) < h_.rest_rad_per_s) {
    stuck_ = true;
    anchor_rad_ = q;
  }
  if (!stuck_) return 0.0;
  const double hold = -h_.stick_stiffness_nm_per_rad * (q - anchor_rad_) - h_.stick_damping_nms * qd;
  if (std::abs(hold) <= h_.static_friction_nm) return hold;
  stuck_ = false;  // broken away: the dynamic friction from the next step on
  return 0.0;
}

void HingeMechanics::apply(mjData* d) noexcept {
  if (dof_ < 0) return;
  const double q = d->qpos[qpos_], qd = d->qvel[dof_];
  // The spring's rate is MuJoCo's joint stiffness; its preload is added here.
  double torque = -h_.preload_nm + catch_torque(h_, q) + stop_torque(h_, q, qd);
  if (h_.sticky()) torque += stick_torque(q, qd);
  d->qfrc_applied[dof_] = torque;
}

void HingeMechanics::update_friction(mjModel* m) const noexcept {
  if (dof_ >= 0 && h_.sticky()) m->dof_frictionloss[dof_] = stuck_ ? 0.0 : h_.dynamic_friction_nm;
}

}  // namespace safedoor::sim
