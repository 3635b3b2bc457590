// The interaction wrench: what the KRC reports as estExtJntTrq and estExtTcpFT
// (docs/fri-1.0-wire.md, robot data), and the ground truth at the tool.
#include "lwr_sim/arm_physics.hpp"

namespace safedoor::sim {
namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>;

// Rows that are the environment acting on the arm; the others (dof friction, joint and tendon
// limits) are the arm's own joints.
bool external_row(int type) {
  return type == mjCNSTR_EQUALITY || type == mjCNSTR_CONTACT_FRICTIONLESS ||
         type == mjCNSTR_CONTACT_PYRAMIDAL || type == mjCNSTR_CONTACT_ELLIPTIC;
}

}  // namespace

void ArmPhysics::apply_external_wrench() noexcept {
  // xfrc_applied acts at the body's centre of mass (xipos): move the wrench there from the flange.
  mjtNum* x = data_->xfrc_applied + 6 * flange_body_;
  const Vec3 f = applied_.head<3>();
  const Vec3 lever = Eigen::Map<const Vec3>(data_->site_xpos + 3 * flange_site_) -
                     Eigen::Map<const Vec3>(data_->xipos + 3 * flange_body_);
  Eigen::Map<Vec3> force(x), torque(x + 3);
  force = f;
  torque = applied_.tail<3>() + lever.cross(f);
}

void ArmPhysics::capture_external() noexcept {
  external_.joint_torque = external_joint_torque();
  external_.flange_wrench = krc_flange_wrench(external_.joint_torque);
  external_.tool_wrench = tool_wrench_truth();
}

// tau_ext = sum over external rows of J_row^T f_row, + the generalized force of xfrc_applied.
JointVector ArmPhysics::external_joint_torque() noexcept {
  const mjModel* m = model_;
  mjData* d = data_;
  for (int r = 0; r < d->nefc; ++r) efc_masked_[r] = external_row(d->efc_type[r]) ? d->efc_force[r] : 0.0;
  constraint_force_on_dofs();
  for (int b = 1; b < m->nbody; ++b) {
    const mjtNum* x = d->xfrc_applied + 6 * b;
    if (x[0] == 0 && x[1] == 0 && x[2] == 0 && x[3] == 0 && x[4] == 0 && x[5] == 0) continue;
    mj_applyFT(m, d, x, x + 3, d->xipos + 3 * b, b, qfrc_.data());
  }
  return arm_rows(qfrc_.data());
}

// qfrc_ = J^T efc_masked_: the generalized force of the constraint rows kept in efc_masked_.
void ArmPhysics::constraint_force_on_dofs() noexcept {
  for (int v = 0; v < model_->nv; ++v) qfrc_[v] = 0.0;
  if (data_->nefc > 0) mj_mulJacTVec(model_, data_, qfrc_.data(), efc_masked_.data());
}

// The wrench w at `site`, in the world frame, for which J^T w = tau in the least-squares sense. J J^T +
// damping is symmetric positive definite: Cholesky (LLT), no pivoting needed.
Vector6 ArmPhysics::wrench_for_torque(int site, const JointVector& tau) noexcept {
  const int nv = model_->nv;
  mj_jacSite(model_, data_, jacp_.data(), jacr_.data(), site);
  Jacobian j;
  for (int i = 0; i < fri::kNumJoints; ++i)
    for (int k = 0; k < 3; ++k) {
      j(k, i) = jacp_[k * nv + dof_[i]];
      j(3 + k, i) = jacr_[k * nv + dof_[i]];
    }
  constexpr double kDamping2 = 1e-12;  // (1e-6)^2: invisible unless J is singular
  const Eigen::Matrix<double, 6, 6> jjt = j * j.transpose() + kDamping2 * Eigen::Matrix<double, 6, 6>::Identity();
  return jjt.llt().solve(j * tau);
}

// A world-frame wrench in the frame of `site`.
Vector6 ArmPhysics::in_site_frame(int site, const Vector6& w_world) const noexcept {
  const Mat3 r = Eigen::Map<const Mat3>(data_->site_xmat + 9 * site);
  Vector6 w;
  w.head<3>() = r.transpose() * w_world.head<3>();
  w.tail<3>() = r.transpose() * w_world.tail<3>();
  return w;
}

// The KRC's estimate at its TCP (the flange): J^T w = tau_ext.
Vector6 ArmPhysics::krc_flange_wrench(const JointVector& tau_ext) noexcept {
  return in_site_frame(flange_site_, wrench_for_torque(flange_site_, tau_ext));
}

// Truth at the tool frame E. Not from cfrc_ext: MuJoCo 2.2.2's mj_rnePostConstraint gets the
// weld's torque wrong (its wrench does not reproduce the weld's generalized force J^T f; 3 Nm off
// in the door scene). Instead, each source on its own:
// - the equality constraints that hold a body fixed to the flange (the grasp weld): their
//   generalized force on the arm, which a wrench at E reproduces exactly (J_E^T w, J_E of full
//   rank away from singularities: a constraint on one body is a wrench on that body);
// - the applied wrench, moved from the flange to E.
// The arm's geoms do not collide (models/lwr4plus.xml), so no contact acts on the tool.
Vector6 ArmPhysics::tool_wrench_truth() noexcept {
  keep_flange_welds();
  constraint_force_on_dofs();
  Vector6 w_e = wrench_for_torque(tcp_site_, arm_rows(qfrc_.data()));
  const Vec3 p = Eigen::Map<const Vec3>(data_->site_xpos + 3 * tcp_site_);
  const Vec3 p_flange = Eigen::Map<const Vec3>(data_->site_xpos + 3 * flange_site_);
  w_e.head<3>() += applied_.head<3>();
  w_e.tail<3>() += applied_.tail<3>() + (p_flange - p).cross(Vec3(applied_.head<3>()));
  return in_site_frame(tcp_site_, w_e);
}

// efc_masked_: the force of the equality rows (connect, weld) that hold a body fixed to the flange, 0 elsewhere.
void ArmPhysics::keep_flange_welds() noexcept {
  const mjModel* m = model_;
  const mjData* d = data_;
  for (int r = 0; r < d->nefc; ++r) {
    efc_masked_[r] = 0.0;
    if (d->efc_type[r] != mjCNSTR_EQUALITY) continue;
    const int eq = d->efc_id[r];
    if (m->eq_type[eq] != mjEQ_CONNECT && m->eq_type[eq] != mjEQ_WELD) continue;
    for (int b : flange_bodies_)
      if (m->eq_obj1id[eq] == b || m->eq_obj2id[eq] == b) efc_masked_[r] = d->efc_force[r];
  }
}

}  // namespace safedoor::sim
