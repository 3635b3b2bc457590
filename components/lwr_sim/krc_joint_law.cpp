#include "lwr_sim/krc_joint_law.hpp"

#include <algorithm>
#include <cmath>

namespace safedoor::sim {

JointVector lwr_torque_limits() noexcept {
  JointVector l;
  l << 176.0, 176.0, 100.0, 100.0, 100.0, 38.0, 38.0;
  return l;
}

JointVector absolute_damping(const JointVector& stiffness, const JointVector& normalized,
                             const JointVector& m_diag) noexcept {
  JointVector d;
  for (int i = 0; i < fri::kNumJoints; ++i)
    d[i] = 2.0 * normalized[i] * std::sqrt(std::max(0.0, stiffness[i]) * std::max(0.0, m_diag[i]));
  return d;
}

JointLawOutput krc_joint_law(const ArmSample& arm, const JointTarget& target,
                             const JointLawLimits& limits) noexcept {
  JointLawOutput out;
  const double k_per_m = std::pow(limits.max_omega_h / limits.timestep_s, 2);
  JointVector k = target.stiffness;
  for (int i = 0; i < fri::kNumJoints; ++i) {
    const double cap = k_per_m * arm.m_diag[i];
    if (k[i] > cap) {
      k[i] = cap;
      out.stiffness_capped |= static_cast<std::uint8_t>(1u << i);
    }
  }
  const JointVector d = absolute_damping(k, target.damping, arm.m_diag);
  // (5): spring, damping (sign: see the header), added torque, model compensation.
  const JointVector spring_and_feedforward =
      k.cwiseProduct(target.q - arm.q) + target.torque + arm.bias;
  const JointVector tau = spring_and_feedforward - d.cwiseProduct(arm.qd);
  for (int i = 0; i < fri::kNumJoints; ++i) {
    const double lim = limits.torque_nm[i];
    if (std::abs(tau[i]) > lim) {
      out.torque[i] = std::clamp(tau[i], -lim, lim);
      out.explicit_torque[i] = out.torque[i];
      out.damping_nms[i] = 0.0;
      out.saturated |= static_cast<std::uint8_t>(1u << i);
    } else {
      out.torque[i] = tau[i];
      out.explicit_torque[i] = spring_and_feedforward[i];
      out.damping_nms[i] = d[i];
    }
  }
  return out;
}

}  // namespace safedoor::sim
