#include "controllers/trajectory_generator.hpp"

#include <algorithm>
#include <cstdio>

#include "controllers/impedance_law.hpp"
#include "controllers/stop_law.hpp"

namespace safedoor::control {

TrajectoryGenerator::TrajectoryGenerator(const std::string& name) : Component(name) {
  add_property("watchdog_s", watchdog_s_, "velocity is zeroed when no command came for this long", "s")
      .range(1e-3, 60.0);
  add_property("initial_stiffness", initial_stiffness_,
               "K_c before the first command; zeros: the arm floats, gravity-compensated", "N/m, Nm/rad")
      .range(0.0, 1e5);
  add_property("initial_damping", initial_damping_, "B_c before the first command", "Ns/m, Nms/rad")
      .range(0.0, 1e4);
  add_property("compliant_follow_measured", compliant_follow_measured_,
               "in zero-stiffness directions D follows the measured pose (true) or integrates freely as "
               "(8) is written (false)");
  add_property("force_relief_gain", force_relief_gain_,
               "stop law: the fraction of the force above F_l the spring gives up each cycle", "")
      .range(0.0, 1.0);
  add_property("force_relief_lead_s", force_relief_lead_s_,
               "stop law: the force is relieved where it will exceed F_l this long ahead at its present rate", "s")
      .range(0.0, 0.1);
  add_property("speed_bound_factor", speed_bound_factor_,
               "stop law: where the tool is faster than this times the commanded speed, the spring's lead is cut "
               "to what the damper and the resisting force take (0: off)", "")
      .range(0.0, 10.0);
  add_port(command_in_);
  add_port(flange_in_);
  add_port(wrench_in_);
  add_port(setpoint_out_);
  add_port(watchdog_out_);
}

Result TrajectoryGenerator::startHook() {
  have_command_ = false;
  have_wrench_previous_ = false;
  have_position_previous_ = false;
  have_desired_ = false;
  since_sample_s_ = 0.0;
  command_ = CartesianCommand{};
  setpoint_ = ImpedanceSetpoint{};
  return Result::success();
}

void TrajectoryGenerator::updateHook(const Cycle& cycle) { run(cycle, false); }

void TrajectoryGenerator::errorHook(const Cycle& cycle) { run(cycle, true); }

void TrajectoryGenerator::accept(const CartesianCommand& c, double now_s) noexcept {
  // A new tool moves E, not the arm: re-base D so that the flange pose it implies stays put.
  const Eigen::Isometry3d& old_tool = have_command_ ? command_.tool : Eigen::Isometry3d::Identity();
  if (have_desired_ && !old_tool.isApprox(c.tool, 1e-12))
    setpoint_.desired = orthonormalised(setpoint_.desired * old_tool.inverse(Eigen::Isometry) * c.tool);
  command_ = c;
  have_command_ = true;
  command_time_s_ = now_s;
}

Vector6 TrajectoryGenerator::law_velocity(const Vector6& velocity, const Vector6& wrench_e,
                                          bool have_wrench) const noexcept {
  if (!have_command_ || !bounds_force(command_)) return velocity;  // the paper's law: as commanded
  if (have_wrench) return braked_velocity(velocity, wrench_e, command_.force_limit, command_.force_brake);
  Vector6 v = velocity;  // no force measured yet: the bounded axes wait
  for (int i = 0; i < 3; ++i)
    if (command_.force_limit[i] != 0.0) v[i] = 0.0;
  return v;
}

void TrajectoryGenerator::relieve(const Eigen::Isometry3d& measured, const Vector6& wrench_e, double dt_s) noexcept {
  const double lead_over_dt = have_wrench_previous_ && dt_s > 0.0 ? force_relief_lead_s_ / dt_s : 0.0;
  const Vector6 previous = have_wrench_previous_ ? wrench_previous_ : wrench_e;
  wrench_previous_ = wrench_e;
  have_wrench_previous_ = true;
  if (!have_command_ || !bounds_force(command_)) return;
  const Vector6 ahead = anticipated_wrench(wrench_e, previous, lead_over_dt, command_.force_limit);
  setpoint_.desired = relieved_desired(setpoint_.desired, measured, ahead, command_.force_limit,
                                       setpoint_.stiffness, force_relief_gain_);
}

void TrajectoryGenerator::bound_speed(const Eigen::Isometry3d& measured, const Vector6& wrench_e,
                                      double dt_s) noexcept {
  const Eigen::Vector3d position = measured.translation();
  const bool have_speed = have_position_previous_ && dt_s > 0.0;
  Vector6 velocity_e = Vector6::Zero();
  if (have_speed) velocity_e.head<3>() = measured.linear().transpose() * (position - position_previous_) / dt_s;
  position_previous_ = position;
  have_position_previous_ = true;
  if (!have_speed || !have_command_ || !bounds_force(command_)) return;
  setpoint_.desired = speed_bounded_desired(setpoint_.desired, measured, velocity_e, command_.velocity, wrench_e,
                                            command_.force_limit, setpoint_.stiffness, setpoint_.damping,
                                            speed_bound_factor_);
}

void TrajectoryGenerator::run(const Cycle& cycle, bool hold) noexcept {
  Eigen::Isometry3d flange;
  const FlowStatus measured_status = flange_in_.read(flange);
  if (measured_status == FlowStatus::NoData) return;  // (6) and (9) need a measured pose

  CartesianCommand incoming;
  if (!hold && command_in_.read(incoming) == FlowStatus::NewData) {
    if (const char* why = command_problem(incoming)) {
      std::snprintf(why_, sizeof why_, "command refused: %s", why);
      error(why_);
      hold = true;
    } else {
      accept(incoming, cycle.time_s);
    }
  }

  const Eigen::Isometry3d tool = have_command_ ? command_.tool : Eigen::Isometry3d::Identity();
  const Eigen::Isometry3d measured = flange * tool;  // (9)
  if (!have_desired_) {
    setpoint_.desired = measured;  // (6)
    have_desired_ = true;
  }

  // (7); before the first command the initial gains and no force.
  setpoint_.stiffness = have_command_ ? command_.stiffness : initial_stiffness_;
  setpoint_.damping = have_command_ ? command_.damping : initial_damping_;
  setpoint_.force = have_command_ ? command_.force : Vector6::Zero();
  setpoint_.tool = tool;

  // 1e-9 s absorbs the rounding of nanosecond clocks at exactly watchdog_s.
  const bool tripped = have_command_ && cycle.time_s - command_time_s_ > watchdog_s_ + 1e-9;
  setpoint_.velocity_zeroed_by_watchdog = tripped;
  // (8) advances D once per measurement, over the cycles' Δι since the last one (lost datagrams
  // included, so D keeps the commanded speed), but by no more than watchdog_s of motion: after a long
  // silence D must not leap. A cycle without a new measurement (a refused or duplicate datagram woke
  // the FRI component) does not move D.
  const bool fresh = measured_status == FlowStatus::NewData;
  since_sample_s_ += cycle.period_s;
  const double dt = fresh ? std::min(since_sample_s_, watchdog_s_) : 0.0;
  if (fresh) since_sample_s_ = 0.0;
  const Vector6 velocity = (fresh && have_command_ && !tripped && !hold) ? command_.velocity : Vector6::Zero();
  Vector6 external;  // the tool's wrench in E, with the task layer's sign (CartesianImpedance's toolWrench)
  const bool have_wrench = wrench_in_.read(external) != FlowStatus::NoData;
  const Vector6 wrench_e = have_wrench ? Vector6(-wrench_flange_to_tool(tool, external)) : Vector6::Zero();

  if (compliant_follow_measured_ || !have_command_)
    setpoint_.desired = follow_compliant(setpoint_.desired, measured, setpoint_.stiffness);
  setpoint_.desired = integrate_desired(setpoint_.desired, measured, law_velocity(velocity, wrench_e, have_wrench),
                                        dt);  // (8), with (18) every cycle under the stop law
  if (fresh && have_wrench) {
    relieve(measured, wrench_e, dt);
    bound_speed(measured, wrench_e, dt);
  }

  setpoint_out_.write(setpoint_);
  watchdog_out_.write(tripped);
}

}  // namespace safedoor::control
