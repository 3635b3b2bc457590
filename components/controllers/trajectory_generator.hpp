// Trajectory generator of the virtual effector (paper, section 3.2, eqs (6)-(9)): turns the task
// layer's command, received every task period [t]^i, into the impedance setpoint of every cycle Δι.
//
// Each cycle: 0_E T = 0_W T W_T_E (9); in the first cycle after start D = E (6); K, B, F_d and the
// tool are copied from the last command (7); D integrates the commanded velocity, expressed in E (8),
// over the cycle's period Δι: as a slave of FRIComponent, the KRC's time since the last measurement.
// In compliant directions (zero stiffness, (15)) D follows the measured pose (compliant_follow_measured),
// and before the first command D follows E where initial_stiffness is zero. No command for watchdog_s
// zeroes the velocity (K, B, F_d and tool kept). The stop law "bounded" (stop_law.hpp) brakes D by (18)
// on the axes where the command carries a force limit. Why, and what each choice changes: docs/opening.md,
// "The trajectory generator".
#pragma once
#include "controllers/cartesian_types.hpp"
#include "runtime/component.hpp"

namespace safedoor::control {

class TrajectoryGenerator : public Component {
 public:
  explicit TrajectoryGenerator(const std::string& name);

 protected:
  Result startHook() override;
  void updateHook(const Cycle& cycle) override;
  // In RunTimeError (a refused command) the generator holds: D stops, the impedance stays.
  void errorHook(const Cycle& cycle) override;

 private:
  void run(const Cycle& cycle, bool hold) noexcept;
  void accept(const CartesianCommand& c, double now_s) noexcept;
  // The stop law: the velocity (8) integrates, and D relieved, from this cycle's measured wrench.
  Vector6 law_velocity(const Vector6& velocity, const Vector6& wrench_e, bool have_wrench) const noexcept;
  void relieve(const Eigen::Isometry3d& measured, const Vector6& wrench_e, double dt_s) noexcept;
  void bound_speed(const Eigen::Isometry3d& measured, const Vector6& wrench_e, double dt_s) noexcept;

  // Properties.
  double watchdog_s_ = 0.05;
  Vector6 initial_stiffness_ = Vector6::Zero();
  Vector6 initial_damping_ = Vector6::Zero();
  bool compliant_follow_measured_ = true;
  double force_relief_gain_ = 1.0;
  double force_relief_lead_s_ = 0.002;
  double speed_bound_factor_ = 1.0;

  // State.
  CartesianCommand command_;  // the command in force
  bool have_command_ = false;
  double command_time_s_ = 0.0;
  bool have_desired_ = false;
  double since_sample_s_ = 0.0;  // Δι since the last new measurement
  Vector6 wrench_previous_ = Vector6::Zero();  // the stop law's force rate
  bool have_wrench_previous_ = false;
  Eigen::Vector3d position_previous_ = Eigen::Vector3d::Zero();  // E's, for the stop law's speed
  bool have_position_previous_ = false;
  ImpedanceSetpoint setpoint_;
  char why_[128] = {};

  InputPort<CartesianCommand> command_in_{"command", "task layer's command, every task period (host-written)"};
  InputPort<Eigen::Isometry3d> flange_in_{"msrCartPos", "0_W T: measured flange pose in the base (FRI)"};
  InputPort<Vector6> wrench_in_{"estExtTcpFT", "KRC's estimate of the wrench on the robot at the flange, in W (the stop law's force)"};
  OutputPort<ImpedanceSetpoint> setpoint_out_{"setpoint", "desired pose D, K, B, F_d and tool, every cycle"};
  OutputPort<bool> watchdog_out_{"watchdogTripped", "true while the velocity is zeroed for want of commands"};
};

}  // namespace safedoor::control
