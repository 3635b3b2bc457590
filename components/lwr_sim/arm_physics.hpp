// The emulator's physics: MuJoCo 2.2 stepping the LWR4+ (alone, or in the door scene of
// door_scene.hpp), with the KRC's joint law (krc_joint_law.hpp) applied at every substep, and the
// quantities a KRC reports about the arm read back in the arm's base frame.
//
// Stepping: mj_step1 / law / mj_step2, as MuJoCo's documentation prescribes for controls that
// depend on the current state. The object keeps the invariant that the position and velocity
// stages (kinematics, M, qfrc_bias) describe the present qpos/qvel between calls, so a readout
// and the next substep's law see the same, current state.
//
// Joint friction: none in the MJCF (so that M and qfrc_bias equal the URDF's); the few tenths of a Nm
// a torque-controlled LWR4+ joint keeps are set here as dof_frictionloss and dof_damping, per joint.
//
// Not thread-safe; the per-substep and readout calls allocate nothing (buffers are sized at
// construction; MuJoCo works on its own mjData stack).
#pragma once

#include "fri/fri_types.hpp"
#include "lwr_sim/door_scene.hpp"
#include "lwr_sim/hinge_mechanics.hpp"
#include "lwr_sim/krc_joint_law.hpp"
#include "lwr_sim/person_contact.hpp"

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace safedoor::sim {

struct SceneConfig {
  std::string scene = "arm";  // "arm": models_dir/lwr4plus.xml alone; "door": door_scene.hpp
  std::string models_dir;
  DoorSceneParams door;       // door scene only; its timestep_s is overridden by timestep_s
  JointVector q0 = JointVector::Zero();  // arm scene only: the door scene has its own start
  double timestep_s = 0.0005;
  // The friction the torque control leaves at each joint (see above); LWRSim's defaults.
  JointVector coulomb_nm = (JointVector() << 0.3, 0.3, 0.2, 0.2, 0.2, 0.1, 0.1).finished();  // dof_frictionloss
  JointVector viscous_nms = JointVector::Constant(0.05);  // dof_damping, added to the law's damping
};

// What a KRC reports about the arm (docs/fri-1.0-wire.md, robot data), at the present state.
// Cartesian quantities are in the arm's base frame 0 (base_link), the KRC's world.
struct ArmReadout {
  JointVector q = JointVector::Zero();
  JointVector qd = JointVector::Zero();
  Eigen::Isometry3d flange = Eigen::Isometry3d::Identity();  // 0_W T, the KRC's TCP
  Eigen::Isometry3d tcp = Eigen::Isometry3d::Identity();     // 0_E T (site "tcp"), for truth only
  Jacobian jacobian = Jacobian::Zero();  // geometric, of the flange, base frame
  MassMatrix mass = MassMatrix::Zero();  // arm block of mj_fullM, tool load included
  JointVector gravity = JointVector::Zero();       // g(q), Nm
};

// The interaction with the environment, captured at the last substep (so up to one time step
// older than the readout: constraint forces belong to the state they were solved for).
struct ExternalForces {
  // On the arm dofs: J^T f over the equality (weld) and contact rows of the constraint solver,
  // plus xfrc_applied; the joints' own friction and limit rows are internal and left out.
  JointVector joint_torque = JointVector::Zero();
  // The KRC's estimate: least-squares solution w of J_flange^T w = joint_torque (damped by 1e-6
  // near singularities), the wrench the environment exerts on the robot at the flange origin,
  // in the flange frame, x y z ax ay az.
  Vector6 flange_wrench = Vector6::Zero();
  // Ground truth: the wrench on the robot's tool from the grasp weld (and any connect/weld on the
  // flange or a body fixed to it) and from set_external_wrench, at the tcp site's origin, in the
  // tcp frame E (external_wrench.cpp says how, and why not from cfrc_ext).
  Vector6 tool_wrench = Vector6::Zero();
};

class ArmPhysics {
 public:
  // Builds the scene and puts the arm at its start configuration at rest. Throws
  // std::runtime_error or std::invalid_argument with MuJoCo's or the scene's message.
  explicit ArmPhysics(const SceneConfig& config);
  ~ArmPhysics();
  ArmPhysics(const ArmPhysics&) = delete;
  ArmPhysics& operator=(const ArmPhysics&) = delete;

  // The law's view of the present state.
  const ArmSample& sample() const noexcept { return sample_; }
  // One substep with this law output; `capture` records ExternalForces on the way.
  void step(const JointLawOutput& law, bool capture) noexcept;
  void read(ArmReadout& out) noexcept;
  const ExternalForces& external() const noexcept { return external_; }

  // A wrench on the flange body, acting at the flange origin, world (= base) frame components,
  // x y z ax ay az; held until changed. For tests.
  void set_external_wrench(const Vector6& w) noexcept { applied_ = w; }
  const Vector6& external_wrench() const noexcept { return applied_; }

  // The door scene's box back at its start pose, at rest, with this mass (inertia scaled with it);
  // 0 takes it out of the door's way (onto the floor, far aside). Between the task's phases, not
  // every cycle. Throws std::invalid_argument for a negative mass, std::logic_error without a box.
  void place_obstacle(double mass_kg);
  bool has_obstacle() const noexcept { return obstacle_body_ >= 0; }

  double door_angle_rad() const noexcept;  // NaN without a door
  double drawer_travel_m() const noexcept;  // a drawer's slide out of the cabinet; NaN without a drawer
  PersonContact& person() noexcept { return person_; }  // the limb's contact with the door (inactive: none)
  bool has_door() const noexcept { return hinge_qpos_ >= 0; }
  const HingeMechanics& hinge() const noexcept { return hinge_; }
  double time_s() const noexcept { return data_->time; }
  int warnings() const noexcept;  // MuJoCo's warning counters, summed (instability, full buffers)
  const JointVector& start_q() const noexcept { return start_q_; }
  const mjModel* model() const noexcept { return model_; }
  const mjData* data() const noexcept { return data_; }

 private:
  // Construction, step by step.
  void find_arm();
  void set_integrator_and_friction(const SceneConfig& c);
  void reset_to_start(const SceneConfig& c);
  void find_obstacle();
  void attach_hinge(const DoorKeys& keys);
  void size_buffers();

  void refresh_sample() noexcept;
  void apply_external_wrench() noexcept;
  // The interaction wrench, step by step (external_wrench.cpp).
  void capture_external() noexcept;
  JointVector external_joint_torque() noexcept;
  void constraint_force_on_dofs() noexcept;
  void keep_flange_welds() noexcept;
  Vector6 wrench_for_torque(int site, const JointVector& tau) noexcept;
  Vector6 in_site_frame(int site, const Vector6& w_world) const noexcept;
  Vector6 krc_flange_wrench(const JointVector& tau_ext) noexcept;
  Vector6 tool_wrench_truth() noexcept;
  JointVector arm_rows(const mjtNum* v) const noexcept;  // the arm dofs of an nv-vector

  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  int dof_[fri::kNumJoints] = {};
  int base_body_ = -1, flange_body_ = -1, flange_site_ = -1, tcp_site_ = -1;
  int hinge_qpos_ = -1, drawer_qpos_ = -1;
  PersonContact person_;
  int obstacle_body_ = -1, obstacle_qpos_ = -1, obstacle_dof_ = -1;
  double obstacle_mass_ = 0.0;                  // as built
  mjtNum obstacle_start_[7] = {}, obstacle_inertia_[3] = {};
  std::vector<int> flange_bodies_;  // the flange and bodies fixed to it: the tool's truth wrench
  JointVector viscous_ = JointVector::Zero();
  JointVector start_q_ = JointVector::Zero();
  Vector6 applied_ = Vector6::Zero();
  ArmSample sample_;
  ExternalForces external_;
  HingeMechanics hinge_;  // the door's preload, catch, breakaway and compliant stop
  std::vector<mjtNum> jacp_, jacr_, full_m_, qfrc_, efc_masked_;
};

}  // namespace safedoor::sim
