// "The per-cycle path allocates nothing": heap allocations counted over lockstep cycles of the
// emulator and the FRI component in command mode, in the door scene (weld and contacts active).
#include "lwr_sim_rig.hpp"

#include <gtest/gtest.h>

#include "heap_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>


namespace safedoor::sim {
namespace {

// Command mode with the tool pushed along x (N), 0.1 s to settle, then 0.5 s of cycles: no heap allocation
// in them, and the link still in command mode.
void expect_cycles_allocate_nothing(testing::Rig& rig, double push_x_n) {
  rig.command(JointVector::Constant(100.0), JointVector::Constant(0.7), JointVector::Zero());
  ASSERT_TRUE(rig.enter_command_mode());
  ASSERT_TRUE(rig.sim().call("apply_external_wrench", {push_x_n, 0.0, 0.0, 0.0, 0.0, 0.0}));
  rig.step(0.1);
  heap::begin();
  rig.step(0.5);
  EXPECT_EQ(heap::end(), 0);
  EXPECT_EQ(rig.sim().status().state, fri::FriState::Command);
}

TEST(LwrSimAllocation, CyclesAllocateNothing) {
  SAFEDOOR_REQUIRE_HEAP_COUNTER();
  testing::Rig rig({{"scene", "door"}, {"ft_noise_std_n", "0.1"}});
  expect_cycles_allocate_nothing(rig, -5.0);
}

// The same with every mechanic of the hinge computed every step (hinge_mechanics.hpp): preload, catch,
// breakaway (stick and slip), a compliant stop.
TEST(LwrSimAllocation, CyclesWithTheHingesMechanicsAllocateNothing) {
  SAFEDOOR_REQUIRE_HEAP_COUNTER();
  testing::Rig rig({{"scene", "door"}, {"obstacle_mass", "0"}, {"spring", "1"}, {"spring_preload", "0.5"},
                    {"catch_torque", "1"}, {"hinge_static_friction", "1"}, {"blocked_at", "3"},
                    {"stop_stiffness", "300"}});
  expect_cycles_allocate_nothing(rig, -20.0);
}

// The variants' per-step work too: a bar grip, a hand the door is pushed onto (its two-body contact computed
// and published every cycle); the drawer travel port is written too (NaN: no drawer).
TEST(LwrSimAllocation, CyclesWithAPersonAndABarAllocateNothing) {
  SAFEDOOR_REQUIRE_HEAP_COUNTER();
  testing::Rig rig({{"scene", "door"}, {"grip", "bar"}, {"person", "hand"}, {"person_side", "closing"},
                    {"person_at", "10"}, {"start_angle", "10.3"}, {"obstacle_mass", "0"}});
  ASSERT_NO_FATAL_FAILURE(expect_cycles_allocate_nothing(rig, 10.0));  // towards the frame
  EXPECT_GT(rig.sim().status().person_peak_force_n, 0.0) << "the door met the hand";
}

}  // namespace
}  // namespace safedoor::sim
