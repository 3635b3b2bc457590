// The per-cycle calls of LwrKinematics do not allocate: malloc is counted around them.
#include "kinematics/lwr_kinematics.hpp"

#include <gtest/gtest.h>

#include <cstddef>
#include <vector>

#if !defined(__SANITIZE_ADDRESS__)
// glibc's own allocator; operator new and Eigen both end up in malloc, so counting it is enough.
extern "C" void* __libc_malloc(std::size_t size);
namespace {
bool g_counting = false;
long g_allocations = 0;
}  // namespace
extern "C" void* malloc(std::size_t size) {
  if (g_counting) ++g_allocations;
  return __libc_malloc(size);
}
#endif

TEST(LwrKinematics, PerCycleCallsDoNotAllocate) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer owns malloc";
#else
  namespace sk = safedoor::kinematics;
  sk::LwrKinematics kinematics(std::string(SAFEDOOR_SOURCE_DIR) + "/models/lwr4plus.urdf", "tcp");
  sk::JointVector q;
  q << 0.1, 0.5, -0.2, -1.2, 0.3, 0.4, -0.1;
  double sink = 0.0;
  g_allocations = 0;
  g_counting = true;
  sink += std::vector<double>(100, 1.0)[0];  // proves that the counter sees allocations at all
  g_counting = false;
  ASSERT_GT(g_allocations, 0);
  g_allocations = 0;
  g_counting = true;
  for (int cycle = 0; cycle < 10; ++cycle) {
    sink += kinematics.forward(q).translation().x();
    sink += kinematics.jacobian(q)(0, 0);
    sink += kinematics.mass_matrix(q)(0, 0);
    sink += kinematics.gravity_torque(q)[1];
  }
  g_counting = false;
  EXPECT_EQ(g_allocations, 0);
  EXPECT_NE(sink, 0.0);
#endif
}
