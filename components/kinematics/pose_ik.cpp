#include "kinematics/pose_ik.hpp"

#include <Eigen/QR>
#include <Eigen/SVD>

#include <algorithm>

namespace safedoor::kinematics {
namespace {

// Pose error in the base frame, ordered as the Jacobian's rows: position, then rotation vector.
Eigen::Matrix<double, 6, 1> pose_error(const Eigen::Isometry3d& target, const Eigen::Isometry3d& now) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = target.translation() - now.translation();
  const Eigen::AngleAxisd rotation(target.linear() * now.linear().transpose());
  e.tail<3>() = rotation.angle() * rotation.axis();
  return e;
}

}  // namespace

IkResult solve_pose_ik(LwrKinematics& kinematics, const Eigen::Isometry3d& target,
                       const JointVector& q_rest, JointVector& q, const IkOptions& options) {
  const JointLimits& limits = kinematics.limits();
  // Range-normalised metric of the secondary task: a wide joint may travel further than a narrow one.
  const JointVector range = limits.upper_rad - limits.lower_rad;
  const JointVector weight = (range.minCoeff() * range.cwiseInverse()).cwiseAbs2();
  JointVector null_step = JointVector::Zero();
  IkResult result;
  for (result.iterations = 0; result.iterations <= options.max_iterations; ++result.iterations) {
    const Eigen::Matrix<double, 6, 1> e = pose_error(target, kinematics.forward(q));
    result.position_error_m = e.head<3>().norm();
    result.orientation_error_rad = e.tail<3>().norm();
    if (result.position_error_m < options.tolerance_m &&
        result.orientation_error_rad < options.tolerance_rad &&
        result.iterations > 0 && null_step.norm() < options.null_space_tolerance_rad) {
      result.converged = true;
      break;
    }
    if (result.iterations == options.max_iterations) break;
    const Jacobian J = kinematics.jacobian(q);
    const Eigen::Matrix<double, 6, 6> JJt =
        J * J.transpose() + options.damping * options.damping * Eigen::Matrix<double, 6, 6>::Identity();
    const Eigen::Matrix<double, kLwrDof, 6> J_pinv = J.transpose() * JJt.inverse();
    // The exact pseudo-inverse for the projector: a damped one leaks the secondary task into the
    // pose and leaves a residual error of the order of damping^2.
    const Eigen::MatrixXd J_exact_pinv = Eigen::MatrixXd(J).completeOrthogonalDecomposition().pseudoInverse();
    const JointMatrix null_projector = JointMatrix::Identity() - J_exact_pinv * J;
    null_step = null_projector * (options.null_space_gain * weight.cwiseProduct(q_rest - q));
    JointVector dq = J_pinv * e + null_step;
    const double largest = dq.cwiseAbs().maxCoeff();
    if (largest > options.max_step_rad) dq *= options.max_step_rad / largest;
    q = (q + dq).cwiseMax(limits.lower_rad).cwiseMin(limits.upper_rad);
  }
  return result;
}

double limit_margin_fraction(const JointLimits& limits, const JointVector& q) {
  const JointVector range = limits.upper_rad - limits.lower_rad;
  const JointVector to_lower = (q - limits.lower_rad).cwiseQuotient(range);
  const JointVector to_upper = (limits.upper_rad - q).cwiseQuotient(range);
  return std::min(to_lower.minCoeff(), to_upper.minCoeff());
}

double smallest_singular_value(const Jacobian& jacobian) {
  // Dynamic size: GCC 12 reports false "maybe-uninitialized" inside the fixed-size JacobiSVD.
  return Eigen::JacobiSVD<Eigen::MatrixXd>(Eigen::MatrixXd(jacobian)).singularValues().minCoeff();
}

}  // namespace safedoor::kinematics
