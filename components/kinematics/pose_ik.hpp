// Inverse kinematics of a pose for the 7-DoF arm (configure-time and test use, it allocates).
#pragma once

#include "kinematics/lwr_kinematics.hpp"

namespace safedoor::kinematics {

struct IkOptions {
  int max_iterations = 500;
  double tolerance_m = 1e-10;
  double tolerance_rad = 1e-10;
  double damping = 1e-4;          // of the damped least squares step (singularity robustness)
  double max_step_rad = 0.2;      // largest joint change in one iteration
  double null_space_gain = 0.5;   // pull towards q_rest in the Jacobian's null space, per iteration
  // Converged also requires the self-motion to have settled: the null-space step below this.
  double null_space_tolerance_rad = 1e-8;
};

struct IkResult {
  bool converged = false;
  int iterations = 0;
  double position_error_m = 0.0;
  double orientation_error_rad = 0.0;
};

// Damped least squares on the 6-D pose error, seeded from q (and written back to q). The one
// redundant DoF is resolved by a secondary task in the null space of the Jacobian: q goes to the
// point of its self-motion closest to q_rest, distances weighted by each joint's range (so the
// answer does not depend on the path that led to the target). Joints are clamped to their limits.
IkResult solve_pose_ik(LwrKinematics& kinematics, const Eigen::Isometry3d& target,
                       const JointVector& q_rest, JointVector& q, const IkOptions& options = {});

// Smallest distance of q to a joint limit, as a fraction of that joint's range (0.5 = centred).
double limit_margin_fraction(const JointLimits& limits, const JointVector& q);

// Smallest singular value of a Jacobian (distance to a singularity, mixed m and rad units).
double smallest_singular_value(const Jacobian& jacobian);

}  // namespace safedoor::kinematics
