// FRIComponent: the remote side of the FRI 1.0 link (instance `FRI` in deployments), after RCPRG's
// lwr_hardware FRIComponent. Clocked by the KRC: its EventDrivenActivity wakes when a measurement datagram
// is readable, and each cycle
//   1. drains the link: malformed, stale, duplicate and foreign datagrams are dropped and counted; the
//      newest valid measurement is kept;
//   2. publishes that measurement on the output ports (SI, x y z ax ay az);
//   3. runs its slaves in the KRC's cycle (their period: the sequence steps since the last measurement
//      times the KRC's sample time, so the wall clock's jitter never reaches (8) or (11));
//   4. answers the measurement with exactly one command datagram, to the KRC it came from.
// What the answer carries, the errors (RunTimeError, left only by recover()) and errorHook's mirror:
// docs/fri-1.0-wire.md, "This project's remote". The deployment must give the activity a Timeout no
// longer than timeout_s. The per-cycle path allocates nothing and throws nothing.
#pragma once

#include "fri/fri_codec.hpp"
#include "fri/fri_status.hpp"
#include "fri/fri_types.hpp"
#include "fri/krc_state_machine.hpp"
#include "fri/peer_lock.hpp"
#include "net/datagram_link.hpp"
#include "runtime/component.hpp"

#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <memory>
#include <string>

namespace safedoor::fri {

class FRIComponent : public Component {
 public:
  explicit FRIComponent(const std::string& name);

  // The port actually bound (local_port 0 asks for an ephemeral one); 0 before configure.
  std::uint16_t bound_port() const noexcept { return link_ ? link_->local_port() : 0; }
  // none, pending, accepted or refused: the last KRL handshake (request_command_mode and
  // request_monitor_mode are the operations that start one).
  std::string handshake_outcome() const;
  // The component's own copy: read it from its thread or while it is not running; the host
  // reads the friStatus port instead.
  const FriStatus& status() const noexcept { return status_; }

 protected:
  Result configureHook() override;
  Result startHook() override;
  void updateHook(const Cycle& cycle) override;
  void errorHook(const Cycle& cycle) override;
  void cleanupHook() override;

 private:
  // Datagrams read per wake-up at most, so a flood cannot hold the cycle; the rest wait for the
  // next wake-up (the socket stays readable).
  static constexpr int kMaxDatagramsPerCycle = net::kMaxDatagramsPerCycle;
  // Larger than any FRI datagram, so an oversized one is seen whole and refused (MSG_TRUNC).
  using RxBuffer = std::array<std::uint8_t, net::kMaxDatagramBytes>;

  bool drain() noexcept;
  void refuse_foreign() noexcept;
  void publish() noexcept;
  void answer(bool allow_command) noexcept;
  bool fill_from_inputs(const FriCommand& mirror) noexcept;  // false: a NaN input, mirror sent
  bool check_timeout(const Cycle& cycle) noexcept;
  void update_velocity() noexcept;

  // Properties.
  int local_port_ = kDefaultPort;
  std::string local_host_ = "127.0.0.1";
  double timeout_s_ = 0.1;
  std::string krc_host_;
  int krc_port_ = 0;
  double velocity_filter_ = 0.0;
  std::string link_kind_ = "udp";

  // Link.
  std::unique_ptr<net::DatagramLink> link_;
  char endpoint_[64] = {};  // "host:port" for messages, formatted at configure
  RxBuffer rx_bytes_{};
  CommandBytes tx_bytes_{};
  FriMeasurement rx_;   // decode scratch
  FriMeasurement msr_;  // newest valid measurement of this cycle
  net::UdpAddress rx_from_, krc_, krc_allowed_;
  PeerLock peer_;
  SequenceTracker seq_;
  RemoteModeRequester requester_;
  KrlData krl_out_;
  FriCommand cmd_;
  std::uint16_t send_seq_ = 0;
  FriStatus status_;

  // Timing: the cycle's time, simulated in lockstep, monotonic in real time.
  bool has_reference_ = false;
  double last_valid_s_ = 0.0;

  // Velocity by differentiation.
  bool has_previous_ = false;
  bool has_accepted_ = false;             // accepted_pos_ holds the last accepted measurement's joints
  JointVector accepted_pos_ = JointVector::Zero();
  std::uint16_t previous_seq_ = 0;
  double previous_timestamp_ = 0.0;
  JointVector previous_pos_ = JointVector::Zero();
  JointVector velocity_ = JointVector::Zero();
  double krc_period_s_ = 0.0;  // the KRC's time since the previous measurement: the slaves' period

  JointVector in_value_ = JointVector::Zero();
  Eigen::Isometry3d cart_pos_ = Eigen::Isometry3d::Identity();

  OutputPort<JointVector> msr_jnt_pos_{"msrJntPos", "measured joint angles (rad)"};
  OutputPort<JointVector> msr_jnt_vel_{
      "msrJntVel", "joint velocities differentiated from msrJntPos, low-pass filtered (rad/s)"};
  OutputPort<Eigen::Isometry3d> msr_cart_pos_{
      "msrCartPos", "the KRC's measured frame: flange pose in the base frame, 0_W T (m)"};
  OutputPort<Jacobian> jacobian_{
      "jacobian", "geometric jacobian from the KRC, rows x y z ax ay az (task frame)"};
  OutputPort<MassMatrix> mass_matrix_{"massMatrix", "joint-space mass matrix (kg m^2)"};
  OutputPort<JointVector> gravity_{"gravity", "gravity torque per joint (Nm)"};
  OutputPort<JointVector> msr_jnt_trq_{"msrJntTrq", "measured joint torques (Nm)"};
  OutputPort<JointVector> est_ext_jnt_trq_{"estExtJntTrq", "estimated external joint torques (Nm)"};
  OutputPort<Vector6> est_ext_tcp_ft_{
      "estExtTcpFT",
      "external wrench acting on the robot at the TCP, task frame, x y z ax ay az (N, Nm)"};
  OutputPort<FriStatus> fri_status_{"friStatus", "link state and counters (fri/fri_status.hpp)"};

  InputPort<JointVector> cmd_jnt_pos_{"cmdJntPos", "commanded joint angles (rad)"};
  InputPort<JointVector> cmd_jnt_trq_{"cmdJntTrq", "additional joint torques, sent as addJntTrq (Nm)"};
  InputPort<JointVector> cmd_jnt_stiff_{"cmdJntStiff", "joint stiffness (Nm/rad)"};
  InputPort<JointVector> cmd_jnt_damp_{"cmdJntDamp", "joint damping (normalized, 0.7 ~ critical)"};
};

}  // namespace safedoor::fri
