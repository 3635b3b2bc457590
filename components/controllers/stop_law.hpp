// The stop law "bounded" (docs/impedance-selection.md, "A law that bounds the force at a stop"): what the
// trajectory generator does every cycle Δι on the axes where the command carries a force limit F_l.
// The paper evaluates (18) and (17) once per task period in the task layer, so for up to one period after a
// rigid stop D keeps advancing, and the spring keeps what the damper held while the tool moved. Here, every
// cycle and on the measured force:
//   - (18) brakes D's velocity from F_0 to F_l (a zero velocity at and beyond F_l);
//   - while the resisting force exceeds F_l, D is pulled back towards E by gain (f - F_l) / K: the spring
//     gives up the excess, which at a stop is the arm's momentum being decelerated through the grip;
//   - while the tool is faster than commanded, the spring's lead is cut so that it accelerates no further.
// Plain functions, allocation-free and noexcept (the 1 ms path).
#pragma once
#include "controllers/cartesian_types.hpp"

namespace safedoor::control {

// (18) on one axis: 1 up to F_0, falling linearly to 0 at F_l, 0 beyond; f is the resisting force.
double braking_factor(double f, double f_brake, double f_limit) noexcept;

// The commanded velocity in E with (18) evaluated now, on the measured wrench the tool exerts in E
// (wrench_e), on every axis with a force limit, for a motion in the limit's sense; other axes unchanged.
Vector6 braked_velocity(const Vector6& velocity, const Vector6& wrench_e, const Vector6& force_limit,
                        const Vector6& force_brake) noexcept;

// The force to bound: on each axis with a force limit the measured wrench or, where the resisting force
// rises, its value lead_over_dt cycles ahead at this cycle's rate (previous: the last cycle's wrench). Only a
// force that already resisted the motion is extrapolated: one that pulled the tool along and lets go is no stop.
Vector6 anticipated_wrench(const Vector6& wrench_e, const Vector6& previous, double lead_over_dt,
                           const Vector6& force_limit) noexcept;

// D moved back along E's axes with a force limit, by gain * (f - F_l) / K where the resisting force f
// exceeds F_l (axes without stiffness are left alone: there the spring holds nothing).
Eigen::Isometry3d relieved_desired(const Eigen::Isometry3d& desired, const Eigen::Isometry3d& measured,
                                   const Vector6& wrench_e, const Vector6& force_limit, const Vector6& stiffness,
                                   double gain) noexcept;

// D moved back along E's axes with a force limit where the tool, moving in the limit's sense, is faster
// than factor * the commanded speed: the spring's lead is cut to what the damper and the resisting force
// take, K (D - x) <= B x' + f, so that the tool accelerates no further (a catch's release, a door that gives).
Eigen::Isometry3d speed_bounded_desired(const Eigen::Isometry3d& desired, const Eigen::Isometry3d& measured,
                                        const Vector6& velocity_e, const Vector6& commanded, const Vector6& wrench_e,
                                        const Vector6& force_limit, const Vector6& stiffness, const Vector6& damping,
                                        double factor) noexcept;

// Whether a command asks for the law: any non-zero force limit.
inline bool bounds_force(const CartesianCommand& c) noexcept { return (c.force_limit.array() != 0.0).any(); }

}  // namespace safedoor::control
