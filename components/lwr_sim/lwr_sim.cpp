// LWRSim: interface and lifecycle. The cycle is in lwr_sim_cycle.cpp.
#include "lwr_sim/lwr_sim.hpp"
#include "lwr_sim/register.hpp"

#include "runtime/source_tree.hpp"
#include "runtime/activity.hpp"
#include "runtime/factory.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <limits>
#include <stdexcept>

namespace safedoor::sim {
namespace {


JointVector joints(double a1, double a2, double a3, double a4, double a5, double a6, double a7) {
  JointVector v;
  v << a1, a2, a3, a4, a5, a6, a7;
  return v;
}

Result key_refusal(const std::string& why) { return why.empty() ? Result::success() : Result::failure(why); }

Result one_of(const std::string& v, const char* a, const char* b) {
  return v == a || v == b ? Result::success() : Result::failure("'" + v + "' is neither '" + a + "' nor '" + b + "'");
}

}  // namespace

LWRSim::LWRSim(const std::string& name)
    : Component(name),
      models_dir_(source_path("models")),
      // Elbow bent, wrist bent: far from the shoulder, elbow and wrist singularities.
      q0_(joints(0.2, 0.5, -0.2, -1.3, 0.2, 0.8, 0.0)),
      hold_stiffness_(JointVector::Constant(1000.0)),
      hold_damping_(JointVector::Constant(0.7)),
      position_stiffness_(JointVector::Constant(2000.0)),
      position_damping_(JointVector::Constant(0.7)),
      torque_limits_(lwr_torque_limits()),
      joint_friction_nm_(SceneConfig{}.coulomb_nm),
      joint_viscous_nms_(SceneConfig{}.viscous_nms) {
  add_scene_properties();
  add_link_properties();
  add_krc_properties();
  add_ports();
  add_operations();
}

void LWRSim::add_scene_properties() {
  add_property("scene", scene_, "'arm': models_dir/lwr4plus.xml alone; 'door': the cabinet door gripped "
               "(door_scene.hpp), started from its own start configuration")
      .validate([](const std::string& s) { return one_of(s, "arm", "door"); });
  add_property("models_dir", models_dir_, "folder of lwr4plus.xml and lwr4plus.urdf "
               "(default: $SAFEDOOR_SOURCE_DIR/models)");
  add_property("q0", q0_, "start configuration of the arm scene, A1..A7", "rad").range(-3.0, 3.0);
  // Every door key (door_keys.hpp), with its range; the rules between keys are checked at configure.
  for (const DoorKey& key : door_keys()) {
    const std::string doc = std::string("door scene: ") + key.doc;
    if (key.is_choice()) {
      add_property(key.name, door_.*key.choice, doc + " (" + key.choices + ")")
          .validate([&key](const std::string& v) { return key_refusal(key.problem(v)); });
    } else {
      add_property(key.name, door_.*key.number, doc + (key.zero ? std::string("; 0: ") + key.zero : ""), key.unit)
          .range(key.zero ? std::min(0.0, key.lo) : key.lo, key.hi)
          .validate([&key](const double& v) { return key_refusal(key.problem(v)); });
    }
  }
}

void LWRSim::add_link_properties() {
  add_property("link", link_kind_, std::string("how FRI datagrams travel (net/datagram_link.hpp): ") +
               net::kLinkPropertyHelp).validate(net::link_kind_problem);
  add_property("local_host", local_host_, "address the KRC side binds (127.0.0.1 for a remote on this host)");
  add_property("local_port", local_port_, "UDP port the KRC side binds; 0 = ephemeral (operation bound_port)")
      .range(0, 65535);
  add_property("remote_host", remote_host_, "where measurements go: the remote's address (dotted IPv4)");
  add_property("remote_port", remote_port_, "where measurements go: the remote's port (FRI default 49938)")
      .range(1, 65535);
  add_property("fri_period_s", fri_period_s_, "FRI cycle; the activity's Period must equal it", "s")
      .range(0.001, 0.1);
  add_property("command_timeout_cycles", command_timeout_cycles_, "cycles without a fresh command in command "
               "mode before the KRC falls back to monitor mode").range(1, 1000);
}

void LWRSim::add_krc_properties() {
  add_property("timestep_s", timestep_s_, "physics step, law (5) applied at each (Δκ; KRC: ~0.3 ms)", "s")
      .range(1e-5, 0.0005);
  add_property("control_mode", control_mode_, "KRC control scheme: 'joint_impedance' (JNT_IMP), "
               "'position' (POSITION: jntPos tracked with position_stiffness) or 'cartesian_impedance' "
               "(CART_IMP: reported and mirrored in monitor mode; FRISTART refused, not emulated)")
      .validate([](const std::string& s) {
        return s == "cartesian_impedance" ? Result::success() : one_of(s, "joint_impedance", "position");
      });
  add_property("hold_stiffness", hold_stiffness_, "the KRC's own stiffness in monitor mode and after a "
               "fall-back from command mode", "Nm/rad").range(0.0, 5000.0);
  add_property("hold_damping", hold_damping_, "normalized damping with hold_stiffness (0.7 ~ critical)")
      .range(0.0, 1.0);
  add_property("position_stiffness", position_stiffness_, "joint stiffness of the POSITION scheme", "Nm/rad")
      .range(0.0, 5000.0);
  add_property("position_damping", position_damping_, "normalized damping of the POSITION scheme").range(0.0, 1.0);
  add_property("torque_limits", torque_limits_, "|τ| of the drives, A1..A7 (LWR4+: 176 176 100 100 100 38 38)",
               "Nm").range(0.0, 1000.0);
  add_property("joint_friction_nm", joint_friction_nm_, "dry friction left at each joint by the torque "
               "control (MuJoCo frictionloss)", "Nm").range(0.0, 20.0);
  add_property("joint_viscous_nms", joint_viscous_nms_, "viscous friction of each joint (MuJoCo damping)",
               "Nms/rad").range(0.0, 20.0);
  add_property("max_omega_h", max_omega_h_, "stiffness cap for the explicit spring: sqrt(K_i/M_ii) * timestep "
               "at most this (krc_joint_law.hpp)").range(0.1, 1.9);
  add_property("ft_noise_std_n", ft_noise_std_n_, "Gaussian noise on estExtTcpFT forces", "N").range(0.0, 100.0);
  add_property("ft_noise_std_nm", ft_noise_std_nm_, "Gaussian noise on estExtTcpFT torques", "Nm")
      .range(0.0, 100.0);
  add_property("seed", seed_, "seed of the estExtTcpFT noise (reseeded at configure)");
}

void LWRSim::add_ports() {
  add_port(truth_jnt_pos_);
  add_port(truth_jnt_vel_);
  add_port(truth_flange_pose_);
  add_port(truth_tcp_pose_);
  add_port(truth_tool_wrench_);
  add_port(truth_door_angle_);
  add_port(truth_drawer_travel_);
  add_port(truth_fri_state_);
  add_port(sim_status_);
  add_port(scene_state_port_);
}

void LWRSim::add_operations() {
  add_operation("apply_external_wrench", &LWRSim::apply_external_wrench, this,
                "a wrench on the flange body at the flange origin, world (= base) frame, held until changed",
                {{"fx", "N"}, {"fy", "N"}, {"fz", "N"}, {"tx", "Nm"}, {"ty", "Nm"}, {"tz", "Nm"}});
  add_operation("clear_external_wrench", &LWRSim::clear_external_wrench, this,
                "remove the wrench of apply_external_wrench");
  add_operation("place_obstacle", &LWRSim::place_obstacle, this,
                "door scene: the box back at its start place, at rest, with this mass; 0 takes it away (between "
                "task phases, in lockstep: not while the physics is being stepped on another thread)",
                {{"mass_kg", "kg"}});
  add_operation("reset_person_peak", &LWRSim::reset_person_peak, this,
                "door scene with a person: simStatus.person_peak_force_n from 0 again (at a task phase's start)");
  add_operation("bound_port", &LWRSim::bound_port, this, "the port the KRC side actually bound (0 before configure)");
  add_krc_interface();
  add_operation("last_event", &LWRSim::last_event, this,
                "the last refusal that ended command mode, in words (empty if none since configure)");
}

std::string LWRSim::last_event() const { return event_; }

Result LWRSim::apply_external_wrench(double fx, double fy, double fz, double tx, double ty, double tz) {
  if (!physics_) return Result::failure("configure LWRSim first");
  Vector6 w;
  w << fx, fy, fz, tx, ty, tz;
  if (!w.allFinite()) return Result::failure("values must be finite");
  physics_->set_external_wrench(w);
  return Result::success();
}

Result LWRSim::place_obstacle(double mass_kg) {
  if (!physics_) return Result::failure("configure LWRSim first");
  try {
    physics_->place_obstacle(mass_kg);
  } catch (const std::exception& e) {  // between task phases, never on the cycle path
    return Result::failure(e.what());
  }
  return Result::success();
}

void LWRSim::clear_external_wrench() {
  if (physics_) physics_->set_external_wrench(Vector6::Zero());
}

LWRSim::~LWRSim() = default;

bool LWRSim::real_time() const noexcept { return activity() && activity()->threaded(); }

Result LWRSim::configureHook() {
  if (const Activity* a = activity()) {
    if (a->kind() != ActivityKind::Periodic)
      return Result::failure("LWRSim is the FRI clock: it needs a PeriodicActivity, not a " +
                             std::string(to_string(a->kind())));
    if (std::abs(a->spec().period_s - fri_period_s_) > 1e-9)
      return Result::failure("the activity's Period " + std::to_string(a->spec().period_s) +
                             " s differs from fri_period_s " + std::to_string(fri_period_s_) + " s");
  }
  const double n = fri_period_s_ / timestep_s_;
  substeps_ = static_cast<int>(std::lround(n));
  if (substeps_ < 1 || std::abs(substeps_ * timestep_s_ - fri_period_s_) > 1e-9)
    return Result::failure("fri_period_s " + std::to_string(fri_period_s_) + " s is not a whole number of timestep_s " +
                           std::to_string(timestep_s_) + " s");
  scheme_ = control_mode_ == "position"              ? fri::ControlScheme::Position
            : control_mode_ == "cartesian_impedance" ? fri::ControlScheme::CartImp
                                                      : fri::ControlScheme::JntImp;
  if (Result r = configure_physics(); !r) return r;
  return configure_link();
}

Result LWRSim::configure_physics() {
  physics_.reset();
  SceneConfig c;
  c.scene = scene_;
  c.models_dir = models_dir_;
  c.door = door_;
  c.q0 = q0_;
  c.timestep_s = timestep_s_;
  c.coulomb_nm = joint_friction_nm_;
  c.viscous_nms = joint_viscous_nms_;
  try {
    kinematics_ = std::make_unique<kinematics::LwrKinematics>(models_dir_ + "/lwr4plus.urdf", "flange");
    const kinematics::JointLimits& l = kinematics_->limits();
    for (int i = 0; i < fri::kNumJoints && scene_ == "arm"; ++i)
      if (q0_[i] < l.lower_rad[i] || q0_[i] > l.upper_rad[i])
        throw std::invalid_argument("q0: " + l.names[i] + " = " + std::to_string(q0_[i]) + " rad is outside [" +
                                    std::to_string(l.lower_rad[i]) + ", " + std::to_string(l.upper_rad[i]) + "]");
    physics_ = std::make_unique<ArmPhysics>(c);
  } catch (const std::exception& e) {
    kinematics_.reset();
    physics_.reset();
    return Result::failure(e.what());
  }
  law_limits_.torque_nm = torque_limits_;
  law_limits_.max_omega_h = max_omega_h_;
  law_limits_.timestep_s = timestep_s_;
  law_ = JointLawOutput{};
  if (physics_->model()->nq > kSceneStateMaxQpos) {
    const int nq = physics_->model()->nq;
    physics_.reset();
    kinematics_.reset();
    return Result::failure("the scene has " + std::to_string(nq) + " qpos values; sceneState holds at most " +
                           std::to_string(kSceneStateMaxQpos));
  }
  scene_state_ = SceneState{};
  scene_state_.nq = physics_->model()->nq;
  physics_->read(readout_);
  warnings_at_start_ = physics_->warnings();
  rng_.seed(static_cast<std::mt19937::result_type>(seed_));
  noise_.reset();
  return Result::success();
}

Result LWRSim::configure_link() {
  link_ = net::make_datagram_link(net::parse_link_kind(link_kind_));
  try {
    link_->bind(local_host_, local_port_);
    remote_ = net::UdpAddress::resolve(remote_host_, remote_port_);
  } catch (const std::exception& e) {
    link_.reset();
    physics_.reset();
    return Result::failure(e.what());
  }

  fri::LinkQualityMonitor::Config q;
  q.sample_time_s = fri_period_s_;
  quality_ = fri::LinkQualityMonitor(q);
  fri::KrcFriStateMachine::Config s;
  s.command_timeout_cycles = command_timeout_cycles_;
  krl_timing(s);
  fri_state_ = fri::KrcFriStateMachine(s);
  status_ = SimStatus{};
  status_.control = scheme_;
  event_[0] = '\0';
  send_seq_ = static_cast<std::uint16_t>(first_send_seq_ - 1);  // incremented before every send
  last_refl_ = 0;
  return Result::success();
}

Result LWRSim::startHook() {
  // What queued while stopped answers measurements long gone; a new FRI session starts clean.
  link_->discard_waiting();
  quality_.reset();
  fri_state_.reset();
  // The remote served: remote_host (0.0.0.0: any host) at remote_port; its first valid command locks it.
  peer_.reset(remote_);
  have_command_ = false;
  start_veto_ = fri::KrcTransition::None;
  drives_on_ = drives_initially_on_;
  drives_request_.store(drives_on_);
  hold_here();
  return Result::success();
}

void LWRSim::cleanupHook() {
  link_.reset();
  physics_.reset();
  kinematics_.reset();
}

void register_components() {
  ComponentFactory::instance().add<LWRSim>(
      "LWRSim", "KUKA KRC + LWR4+ emulator: MuJoCo physics, joint impedance law (5), FRI 1.0 over UDP "
                "(components/lwr_sim)");
}

}  // namespace safedoor::sim
