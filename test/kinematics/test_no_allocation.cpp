// The per-cycle calls of LwrKinematics do not allocate: malloc is counted around them.
#include "kinematics/lwr_kinematics.hpp"

#include <gtest/gtest.h>

#include "heap_counter.hpp"

#include <cstddef>
#include <vector>


TEST(LwrKinematics, PerCycleCallsDoNotAllocate) {
  SAFEDOOR_REQUIRE_HEAP_COUNTER();
  namespace sk = safedoor::kinematics;
  sk::LwrKinematics kinematics(std::string(SAFEDOOR_SOURCE_DIR) + "/models/lwr4plus.urdf", "tcp");
  safedoor::JointVector q;
  q << 0.1, 0.5, -0.2, -1.2, 0.3, 0.4, -0.1;
  double sink = 0.0;
  safedoor::heap::begin();
  for (int cycle = 0; cycle < 10; ++cycle) {
    sink += kinematics.forward(q).translation().x();
    sink += kinematics.jacobian(q)(0, 0);
    sink += kinematics.mass_matrix(q)(0, 0);
    sink += kinematics.gravity_torque(q)[1];
    Eigen::Isometry3d pose;
    safedoor::Jacobian jacobian;
    kinematics.forward_and_jacobian(q, pose, jacobian);
    sink += pose.translation().y() + jacobian(1, 1);
  }
  EXPECT_EQ(safedoor::heap::end(), 0);
  EXPECT_NE(sink, 0.0);
}
