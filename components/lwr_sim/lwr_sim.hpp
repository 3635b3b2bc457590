// LWRSim: the KUKA KRC + LWR4+ emulator (instance `LWRSim` in deployments), the real effector E of the
// paper (section 3.1) in a KRC's place: MuJoCo physics of the arm (alone or gripping the cabinet door), the
// KRC's joint impedance law (5), and the KRC's side of FRI 1.0 over UDP (or, property link, the in-process
// link of net/datagram_link.hpp), byte for byte (docs/fri-1.0-wire.md).
//
// Its PeriodicActivity is the FRI clock (Period = fri_period_s). Each update is one FRI cycle:
//   1. drain the link (lwr_sim_cycle.cpp): refuse malformed and foreign datagrams, judge the rest by the
//      KRC's rules (lwr_sim_krc.cpp; docs/krc-rules.md), keep the newest on-time command;
//   2. update the FRI state and the emulated KRL program; leaving command mode holds the arm;
//   3. fri_period_s / timestep_s physics substeps, each with law (5) (krc_joint_law.hpp);
//   4. send one measurement to remote_host:remote_port.
// What each measurement field holds, the link timing and the per-substep / per-cycle split:
// docs/krc-rules.md, "The emulator's cycle". The per-cycle path allocates nothing and throws nothing;
// MuJoCo reporting an unstable simulation puts the component in RunTimeError (it then sends nothing).
#pragma once

#include "fri/fri_codec.hpp"
#include "fri/krc_state_machine.hpp"
#include "fri/link_quality.hpp"
#include "fri/peer_lock.hpp"
#include "kinematics/lwr_kinematics.hpp"
#include "lwr_sim/arm_physics.hpp"
#include "lwr_sim/scene_state.hpp"
#include "lwr_sim/sim_status.hpp"
#include "net/datagram_link.hpp"
#include "runtime/component.hpp"

#include <Eigen/Geometry>

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <random>
#include <string>

namespace safedoor::sim {

class LWRSim : public Component {
 public:
  explicit LWRSim(const std::string& name);
  ~LWRSim() override;

  // Read from the component's thread or while it does not run; the host reads the ports.
  const SimStatus& status() const noexcept { return status_; }
  std::uint16_t bound_port() const noexcept { return link_ ? link_->local_port() : 0; }
  const ArmPhysics* physics() const noexcept { return physics_.get(); }
  const JointTarget& target() const noexcept { return target_; }

  // Operations. A wrench on the flange body at the flange origin, world (= base) frame (N, Nm), held
  // until changed; refused before configure or when not finite.
  Result apply_external_wrench(double fx, double fy, double fz, double tx, double ty, double tz);
  void clear_external_wrench();
  Result place_obstacle(double mass_kg);  // door scene: the box back at its start, with this mass (0: none)
  std::string last_event() const;  // the last refusal that ended command mode, in words
  Result reset_person_peak();  // simStatus.person_peak_force_n from 0 again (a task phase's start)

 protected:
  Result configureHook() override;
  Result startHook() override;
  void updateHook(const Cycle& cycle) override;
  void cleanupHook() override;

 private:
  static constexpr int kMaxDatagramsPerCycle = net::kMaxDatagramsPerCycle;
  using RxBuffer = std::array<std::uint8_t, net::kMaxDatagramBytes>;

  // Construction: the properties, ports and operations by subject.
  void add_scene_properties();
  void add_link_properties();
  void add_krc_properties();
  void add_ports();
  void add_operations();

  Result configure_physics();
  Result configure_link();
  bool drain() noexcept;  // true: the measurement in flight was answered in time
  bool take_command() noexcept;  // rx_cmd_, decoded and from the remote served
  bool plausible_torque(const JointVector& tau) const noexcept;  // within the limits, no jump
  void on_transition(fri::KrcTransition t) noexcept;
  void report_flags_change() noexcept;

  // The KRC's rules beyond the bytes, and the robot's state (lwr_sim_krc.cpp).
  void add_krc_interface();
  Result set_drives(bool on);
  Result set_robot_bits(int error, int warning);
  void krl_timing(fri::KrcFriStateMachine::Config& c) const noexcept;
  void apply_drive_request() noexcept;
  double mirror_error(const fri::FriCommand& c, int& joint) const noexcept;
  bool mirrors(const fri::FriCommand& c) const noexcept;
  fri::KrcTransition start_veto(const fri::FriCommand& c) const noexcept;
  bool refused_drives_off(const fri::FriCommand& c) noexcept;
  void report_start_refusal(fri::KrcTransition t) noexcept;
  void report(const char* fmt, ...) noexcept __attribute__((format(printf, 2, 3)));
  void hold_here() noexcept;
  void apply_command() noexcept;
  void run_physics() noexcept;
  void send_measurement(double deadline_s) noexcept;  // the cycle's scheduled time
  void publish() noexcept;
  bool real_time() const noexcept;
  void publish_variants() noexcept;  // lwr_sim_variants.cpp: a drawer's travel, a person's contact force

  // Properties.
  std::string scene_ = "arm";
  std::string models_dir_;
  JointVector q0_;
  DoorSceneParams door_;  // its keys are properties (door_keys.hpp)
  std::string link_kind_ = "udp";
  std::string local_host_ = "127.0.0.1";
  int local_port_ = 0;
  std::string remote_host_ = "127.0.0.1";
  int remote_port_ = fri::kDefaultPort;
  double fri_period_s_ = fri::kSampleTimeS;
  double timestep_s_ = 0.0005;
  std::string control_mode_ = "joint_impedance";
  JointVector hold_stiffness_;
  JointVector hold_damping_;
  JointVector position_stiffness_;
  JointVector position_damping_;
  JointVector torque_limits_;
  JointVector joint_friction_nm_;
  JointVector joint_viscous_nms_;
  double max_omega_h_ = 1.5;
  int command_timeout_cycles_ = 5;
  double krl_cycle_s_ = 0.012;    // safedoor_fri.src: WAIT SEC 0.012
  double mode_switch_s_ = 0.012;  // friStart / friStop and the WAIT FOR that follows: one interpreter cycle
  bool drives_initially_on_ = true;
  int first_send_seq_ = 1;
  double ft_noise_std_n_ = 0.0;
  double ft_noise_std_nm_ = 0.0;
  int seed_ = 1;

  // Arm.
  std::unique_ptr<ArmPhysics> physics_;
  std::unique_ptr<kinematics::LwrKinematics> kinematics_;  // the KRC's model: cmdCartPos
  int substeps_ = 2;
  JointLawLimits law_limits_;
  JointLawOutput law_;
  JointTarget target_;
  JointVector krl_position_ = JointVector::Zero();  // cmdJntPos
  Eigen::Isometry3d krl_pose_ = Eigen::Isometry3d::Identity();  // cmdCartPos: its forward kinematics
  ArmReadout readout_;
  int warnings_at_start_ = 0;
  std::mt19937 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};

  // Link.
  std::unique_ptr<net::DatagramLink> link_;
  net::UdpAddress remote_, rx_from_;
  fri::PeerLock peer_;
  RxBuffer rx_bytes_{};
  fri::MeasurementBytes tx_bytes_{};
  fri::FriCommand rx_cmd_, cmd_;
  bool have_command_ = false;
  fri::FriMeasurement msr_;
  fri::LinkQualityMonitor quality_;
  fri::KrcFriStateMachine fri_state_;
  fri::ControlScheme scheme_ = fri::ControlScheme::JntImp;
  std::uint16_t send_seq_ = 0;
  std::uint16_t last_refl_ = 0;
  fri::KrcTransition start_veto_ = fri::KrcTransition::None;  // of the last command accepted
  fri::FriCommand veto_cmd_;                                   // that command
  bool drives_on_ = true;
  std::atomic<bool> drives_request_{true};         // operation set_drives, taken at the next cycle
  std::atomic<std::uint32_t> robot_bits_{0};       // error << 16 | warning (operation set_robot_bits)
  double last_sent_s_ = 0.0;
  SimStatus status_;
  char why_[200] = {};
  char event_[256] = {};  // the last refusal that ended command mode (operation last_event)

  OutputPort<JointVector> truth_jnt_pos_{"truthJntPos", "simulated joint angles, exact (rad)"};
  OutputPort<JointVector> truth_jnt_vel_{"truthJntVel", "simulated joint velocities (rad/s)"};
  OutputPort<Eigen::Isometry3d> truth_flange_pose_{"truthFlangePose", "flange W in the base frame 0"};
  OutputPort<Eigen::Isometry3d> truth_tcp_pose_{"truthTcpPose", "tool frame E (site tcp) in the base frame 0"};
  OutputPort<Vector6> truth_tool_wrench_{
      "truthToolWrench",
      "true wrench of the environment on the robot's tool at E, in E, x y z ax ay az (N, Nm)"};
  OutputPort<double> truth_door_angle_{"truthDoorAngle", "hinge angle, positive opening (rad); NaN without a door"};
  OutputPort<double> truth_drawer_travel_{"truthDrawerTravel",
                                          "a drawer's slide out of the cabinet (m); NaN without a drawer"};
  OutputPort<int> truth_fri_state_{"truthFriState", "the KRC's FRI state: 0 OFF, 1 MON, 2 CMD"};
  OutputPort<SimStatus> sim_status_{"simStatus", "link state and counters (lwr_sim/sim_status.hpp)"};
  SceneState scene_state_;
  OutputPort<SceneState> scene_state_port_{
      "sceneState", "the scene's qpos: arm, hinge, box (lwr_sim/scene_state.hpp), for recording and rendering"};
};

}  // namespace safedoor::sim
