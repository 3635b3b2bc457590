// Kinematics and rigid-body dynamics of the LWR4+ from its URDF: built once (configure time),
// then called every cycle without allocating.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <memory>
#include <string>

#include "types.hpp"

namespace safedoor::kinematics {

// Limits as written in the URDF <limit> elements, in chain order (A1 first).
struct JointLimits {
  std::array<std::string, kLwrDof> names;
  JointVector lower_rad;
  JointVector upper_rad;
  JointVector velocity_rad_per_s;
  JointVector effort_nm;
};

// Not thread-safe (the KDL solvers keep scratch state): one instance per thread of control.
class LwrKinematics {
 public:
  // Throws std::runtime_error naming the file and the element: missing file, missing link, a chain
  // from base_link to tip_link that does not have exactly 7 moving joints, a joint without limits.
  LwrKinematics(const std::string& urdf_path, const std::string& tip_link,
                const std::string& base_link = "base_link",
                const Eigen::Vector3d& gravity_in_base = Eigen::Vector3d(0.0, 0.0, -9.81));
  ~LwrKinematics();
  LwrKinematics(LwrKinematics&&) noexcept;
  LwrKinematics& operator=(LwrKinematics&&) noexcept;

  // Pose of the tip frame in the base frame.
  Eigen::Isometry3d forward(const JointVector& q) noexcept;
  Jacobian jacobian(const JointVector& q) noexcept;
  // Both in one pass over the chain, the same numbers as forward(q) and jacobian(q) bit for bit
  // (the Jacobian's pass computes the tip's pose on its way).
  void forward_and_jacobian(const JointVector& q, Eigen::Isometry3d& pose, Jacobian& jacobian) noexcept;
  // Joint-space inertia M(q) of the chain, tool included.
  JointMatrix mass_matrix(const JointVector& q) noexcept;
  // Torque g(q) that holds the arm against gravity (the g of M qdd + c + g = tau).
  JointVector gravity_torque(const JointVector& q) noexcept;

  const JointLimits& limits() const noexcept;
  const std::string& tip_link() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace safedoor::kinematics
