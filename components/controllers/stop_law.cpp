#include "controllers/stop_law.hpp"

#include <algorithm>
#include <cmath>

namespace safedoor::control {
namespace {

// The sense of the motion a force limit bounds: +1 for a pull along +axis, -1 for one along -axis.
double limit_sense(double force_limit) { return force_limit > 0.0 ? 1.0 : -1.0; }

}  // namespace

double braking_factor(double f, double f_brake, double f_limit) noexcept {
  if (f <= f_brake) return 1.0;
  if (f >= f_limit) return 0.0;
  return 1.0 - (f - f_brake) / (f_limit - f_brake);
}

Vector6 braked_velocity(const Vector6& velocity, const Vector6& wrench_e, const Vector6& force_limit,
                        const Vector6& force_brake) noexcept {
  Vector6 v = velocity;
  for (int i = 0; i < 3; ++i) {
    if (force_limit[i] == 0.0) continue;
    const double sense = limit_sense(force_limit[i]);
    if (sense * v[i] <= 0.0) continue;  // a motion against the limit's sense lowers the force: no brake
    v[i] *= braking_factor(sense * wrench_e[i], force_brake[i], std::abs(force_limit[i]));
  }
  return v;
}

Vector6 anticipated_wrench(const Vector6& wrench_e, const Vector6& previous, double lead_over_dt,
                           const Vector6& force_limit) noexcept {
  Vector6 out = wrench_e;
  for (int i = 0; i < 3; ++i) {
    if (force_limit[i] == 0.0) continue;
    const double sense = limit_sense(force_limit[i]);
    if (sense * previous[i] < 0.0) continue;  // a force that pulled the tool along (a catch letting go): no stop
    const double ahead = wrench_e[i] + lead_over_dt * (wrench_e[i] - previous[i]);
    out[i] = sense > 0.0 ? std::max(wrench_e[i], ahead) : std::min(wrench_e[i], ahead);
  }
  return out;
}

Eigen::Isometry3d relieved_desired(const Eigen::Isometry3d& desired, const Eigen::Isometry3d& measured,
                                   const Vector6& wrench_e, const Vector6& force_limit, const Vector6& stiffness,
                                   double gain) noexcept {
  Eigen::Isometry3d d = desired;
  for (int i = 0; i < 3; ++i) {
    if (force_limit[i] == 0.0 || !(stiffness[i] > 0.0)) continue;
    const double sense = limit_sense(force_limit[i]);
    const double excess = sense * wrench_e[i] - std::abs(force_limit[i]);
    if (excess > 0.0) d.translation() -= measured.linear().col(i) * (sense * gain * excess / stiffness[i]);
  }
  return d;
}

Eigen::Isometry3d speed_bounded_desired(const Eigen::Isometry3d& desired, const Eigen::Isometry3d& measured,
                                        const Vector6& velocity_e, const Vector6& commanded, const Vector6& wrench_e,
                                        const Vector6& force_limit, const Vector6& stiffness, const Vector6& damping,
                                        double factor) noexcept {
  Eigen::Isometry3d d = desired;
  if (!(factor > 0.0)) return d;
  const Eigen::Vector3d lead = measured.linear().transpose() * (desired.translation() - measured.translation());
  for (int i = 0; i < 3; ++i) {
    if (force_limit[i] == 0.0 || !(stiffness[i] > 0.0)) continue;
    const double sense = limit_sense(force_limit[i]);
    const double speed = sense * velocity_e[i], allowed = factor * sense * commanded[i];
    if (!(allowed > 0.0) || speed <= allowed) continue;
    const double lead_max = (damping[i] * speed + sense * wrench_e[i]) / stiffness[i];
    const double cut = sense * lead[i] - lead_max;
    if (cut > 0.0) d.translation() -= measured.linear().col(i) * (sense * cut);
  }
  return d;
}

}  // namespace safedoor::control
