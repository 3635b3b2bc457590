// The KRC's joint impedance law, equation (5) of the paper, as the emulator applies it at every
// physics substep (the KRC's outer loop, Δκ ≈ 0.3 ms; here the MuJoCo time step, <= 0.5 ms):
//
//   τ_c = K_j (q_d - q_m) - d_j q̇_m + τ_d + f(q_m, q̇_m)
//
// B_j enters with a minus sign (a damping opposes the velocity); f is gravity and Coriolis compensation
// (MuJoCo's qfrc_bias of the arm dofs), M q̈ is not compensated. KUKA's normalized damping D_i maps to
// d_i = 2 D_i sqrt(K_i M_ii). The damping is MuJoCo's implicit dof_damping and K_i is capped at
// (max_omega_h / h)² M_ii, for the simulation's sake; τ_c is saturated at the LWR4+ limits. The reasons:
// docs/krc-rules.md, "Law (5) in the emulator".
#pragma once

#include "fri/fri_types.hpp"

#include <cstdint>

namespace safedoor::sim {


// What the joint law reads of the arm at the start of a substep.
struct ArmSample {
  JointVector q = JointVector::Zero();       // rad
  JointVector qd = JointVector::Zero();      // rad/s
  JointVector m_diag = JointVector::Zero();  // M_ii, kg m²
  JointVector bias = JointVector::Zero();    // gravity + Coriolis (MuJoCo qfrc_bias), Nm
};

// The law's inputs as the KRC holds them ([K_j]_x, [B_j]_x, [q_d]_x, [τ_d]_x of (5)).
struct JointTarget {
  JointVector q = JointVector::Zero();          // rad
  JointVector stiffness = JointVector::Zero();  // Nm/rad
  JointVector damping = JointVector::Zero();    // normalized, 0.7 ~ critical
  JointVector torque = JointVector::Zero();     // added torque, Nm
};

struct JointLawOutput {
  JointVector explicit_torque = JointVector::Zero();  // to qfrc_applied, Nm
  JointVector damping_nms = JointVector::Zero();      // to dof_damping (implicit), N·m·s/rad
  JointVector torque = JointVector::Zero();           // τ_c, the drive torque (msrJntTrq), Nm
  std::uint8_t saturated = 0;                         // bit i: joint i+1 hit its limit
  std::uint8_t stiffness_capped = 0;                  // bit i: K_i capped for stability
};

struct JointLawLimits {
  JointVector torque_nm;       // |τ_c| limits
  double max_omega_h = 1.5;    // cap on sqrt(K_i / M_ii) * h
  double timestep_s = 0.0005;  // h
};

// The LWR4+'s joint torque limits, A1..A7 (KUKA specification).
JointVector lwr_torque_limits() noexcept;

// d_i = 2 D_i sqrt(K_i M_ii): KUKA's normalized damping in N·m·s/rad.
JointVector absolute_damping(const JointVector& stiffness, const JointVector& normalized,
                             const JointVector& m_diag) noexcept;

JointLawOutput krc_joint_law(const ArmSample& arm, const JointTarget& target,
                             const JointLawLimits& limits) noexcept;

}  // namespace safedoor::sim
