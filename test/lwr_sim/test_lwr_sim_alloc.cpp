// "The per-cycle path allocates nothing": heap allocations counted over lockstep cycles of the
// emulator and the FRI component in command mode, in the door scene (weld and contacts active).
#include "lwr_sim_rig.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace safedoor::sim {
namespace {

TEST(LwrSimAllocation, CyclesAllocateNothing) {
  testing::Rig rig({{"scene", "door"}, {"ft_noise_std_n", "0.1"}});
  rig.command(JointVector::Constant(100.0), JointVector::Constant(0.7), JointVector::Zero());
  ASSERT_TRUE(rig.enter_command_mode());
  rig.sim().call("apply_external_wrench", {-5.0, 0.0, 0.0, 0.0, 0.0, 0.0});
  rig.step(0.1);
  const long before = g_allocations.load();
  rig.step(0.5);
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_EQ(rig.sim().status().state, fri::FriState::Command);
}

}  // namespace
}  // namespace safedoor::sim
