#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "runtime/activity.hpp"
#include "runtime/lockstep_executor.hpp"
#include "samples/adder.hpp"
#include "samples/counter.hpp"

using namespace safedoor;

namespace {
// Records the order in which components run; configured and started from the start.
struct Tracer : Component {
  std::vector<std::string>* log;
  Tracer(const std::string& n, std::vector<std::string>* l) : Component(n), log(l) {
    EXPECT_TRUE(configure());
    EXPECT_TRUE(start());
  }
  void updateHook(const Cycle& c) override { log->push_back(name() + "@" + std::to_string(c.time_s)); }
};

// Records the cycles it is given.
struct CycleLog : Component {
  std::vector<Cycle> cycles;
  explicit CycleLog(const std::string& n) : Component(n) {}
  void updateHook(const Cycle& c) override { cycles.push_back(c); }
};

void run(Component& c) {
  ASSERT_TRUE(c.configure());
  ASSERT_TRUE(c.start());
}
}  // namespace

TEST(Lockstep, PeriodicActivitiesRunAtTheirPeriodsInOrder) {
  std::vector<std::string> log;
  Tracer fast("fast", &log), slow("slow", &log);
  Activity af(fast, ActivitySpec::periodic(0.001)), as(slow, ActivitySpec::periodic(0.002));
  LockstepExecutor ex;
  ex.add(&af);
  ex.add(&as);
  ASSERT_EQ(ex.step(0.004).message, "");
  std::vector<std::string> expect = {"fast@0.000000", "slow@0.000000", "fast@0.001000", "fast@0.002000",
                                     "slow@0.002000", "fast@0.003000", "fast@0.004000", "slow@0.004000"};
  EXPECT_EQ(log, expect);
  EXPECT_EQ(af.stats().cycles, 5u);
  EXPECT_NEAR(ex.now_s(), 0.004, 1e-12);
}

TEST(Lockstep, HigherPriorityRunsFirstAtEqualTimes) {
  std::vector<std::string> log;
  Tracer low("low", &log), high("high", &log);
  ActivitySpec sl = ActivitySpec::periodic(0.001);
  ActivitySpec sh = ActivitySpec::periodic(0.001);
  sh.priority = 90;
  Activity al(low, sl), ah(high, sh);
  LockstepExecutor ex;
  ex.add(&al);
  ex.add(&ah);
  ASSERT_EQ(ex.step(0.0).message, "");
  EXPECT_EQ(log, (std::vector<std::string>{"high@0.000000", "low@0.000000"}));
}

TEST(Lockstep, SlavesRunInDeclaredOrderWithTheMastersTime) {
  std::vector<std::string> log;
  Tracer master("fri", &log), s1("trajectory", &log), s2("impedance", &log);
  Activity am(master, ActivitySpec::periodic(0.001));
  ActivitySpec slave = ActivitySpec::slave();
  Activity a1(s1, slave), a2(s2, slave);
  am.add_slave(&a1);
  am.add_slave(&a2);
  a1.set_master(&am);
  a2.set_master(&am);
  LockstepExecutor ex;
  ex.add(&am);
  ex.add(&a1);  // ignored: run by the master
  ex.add(&a2);
  ASSERT_EQ(ex.step(0.001).message, "");
  EXPECT_EQ(log, (std::vector<std::string>{"fri@0.000000", "trajectory@0.000000", "impedance@0.000000",
                                           "fri@0.001000", "trajectory@0.001000", "impedance@0.001000"}));
}

TEST(Lockstep, TheCycleCarriesThePeriodSinceThePreviousOne) {
  CycleLog periodic("periodic"), slave("slave"), event("event");
  run(periodic);
  run(slave);
  run(event);
  Activity ap(periodic, ActivitySpec::periodic(0.002)), as(slave, ActivitySpec::slave());
  ap.add_slave(&as);
  as.set_master(&ap);
  Activity ae(event, ActivitySpec::event_driven(0.003));  // woken by its timeout only
  LockstepExecutor ex;
  ex.add(&ap);
  ex.add(&ae);
  ASSERT_EQ(ex.step(0.004).message, "");
  ASSERT_EQ(periodic.cycles.size(), 3u);
  for (const Cycle& c : periodic.cycles) EXPECT_NEAR(c.period_s, 0.002, 1e-12);  // the first one too
  ASSERT_EQ(slave.cycles.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(slave.cycles[i].time_s, periodic.cycles[i].time_s);
    EXPECT_EQ(slave.cycles[i].period_s, periodic.cycles[i].period_s);
  }
  // The event-driven one: no period on its first cycle, then the time since its last wake-up.
  ASSERT_EQ(ex.step(0.003).message, "");
  ASSERT_EQ(event.cycles.size(), 2u);
  EXPECT_TRUE(event.cycles[0].timed_out);
  EXPECT_NEAR(event.cycles[0].time_s, 0.003, 1e-12);
  EXPECT_EQ(event.cycles[0].period_s, 0.0);
  EXPECT_NEAR(event.cycles[1].period_s, 0.003, 1e-12);
  // After a stop and a start the period counts from the first cycle again.
  ASSERT_TRUE(periodic.stop());
  ASSERT_EQ(ex.step(0.004).message, "");
  ASSERT_TRUE(periodic.start());
  periodic.cycles.clear();
  ASSERT_EQ(ex.step(0.004).message, "");
  ASSERT_EQ(periodic.cycles.size(), 2u);
  EXPECT_NEAR(periodic.cycles[0].period_s, 0.002, 1e-12);
}

TEST(Lockstep, EventDrivenRunsWhenItsEventPortReceivesData) {
  samples::Counter counter("counter");
  samples::Adder adder("adder");
  ASSERT_EQ(counter.port("count")->connect_to(*adder.port("a"), ConnPolicy::data()).message, "");
  ASSERT_EQ(adder.port("sum")->connect_to(*adder.port("b"), ConnPolicy::data()).message, "");  // b is no event port
  run(counter);
  run(adder);
  Activity ac(counter, ActivitySpec::periodic(0.01));
  Activity aa(adder, ActivitySpec::event_driven());
  adder.port("a")->set_trigger(&aa.trigger());
  LockstepExecutor ex;
  ex.add(&ac);
  ex.add(&aa);
  ASSERT_EQ(ex.step(0.095).message, "");
  EXPECT_EQ(ac.stats().cycles, 10u);
  EXPECT_EQ(aa.stats().cycles, 10u);  // once per count, never re-triggered by its own sum
}

TEST(Lockstep, EventDrivenTimeoutFiresInSimulatedTime) {
  samples::Adder adder("adder");
  run(adder);
  ActivitySpec s = ActivitySpec::event_driven();
  s.timeout_s = 0.05;
  Activity aa(adder, s);
  LockstepExecutor ex;
  ex.add(&aa);
  ASSERT_EQ(ex.step(0.2).message, "");
  EXPECT_EQ(aa.stats().cycles, 4u);
}

TEST(RealTime, PeriodicThreadRunsAndRecordsTiming) {
  samples::Counter c("c");
  run(c);
  Activity a(c, ActivitySpec::periodic(0.001));
  a.start_thread();
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  a.stop_thread();
  ActivityStats s = a.stats();
  EXPECT_GT(s.cycles, 5u);  // a loaded machine may run fewer than 50; it must run
  EXPECT_GE(s.max_s, s.mean_s);
  EXPECT_GT(s.mean_s, 0.0);
}

// SCHED_FIFO priority 100 is beyond Linux's 1..99, so the system refuses it whatever the privileges
// (root, CAP_SYS_NICE, an rtprio limit): the refusal is reported loudly, and the activity runs on.
TEST(RealTime, RefusedRealTimeSchedulingStillRuns) {
  samples::Counter c("c");
  run(c);
  ActivitySpec s = ActivitySpec::periodic(0.001);
  s.scheduler = "ORO_SCHED_RT";
  s.priority = 100;
  Activity a(c, s);
  testing::internal::CaptureStderr();
  a.start_thread();
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  a.stop_thread();
  const std::string warning = testing::internal::GetCapturedStderr();
  EXPECT_FALSE(a.realtime_granted());
  EXPECT_NE(warning.find("real-time scheduling refused (SCHED_FIFO priority 100 for c"), std::string::npos)
      << warning;
  EXPECT_GT(a.stats().cycles, 0u);
}

TEST(RealTime, OperationRunsInTheComponentsThread) {
  samples::Counter c("c");
  ASSERT_TRUE(c.set_property_text("step", "0"));
  run(c);
  Activity a(c, ActivitySpec::periodic(0.001));
  a.start_thread();
  Expected<Value> v = c.call("add", {Value(5.0)});
  a.stop_thread();
  ASSERT_TRUE(v) << v.message;
  EXPECT_EQ(std::get<double>(v.value), 5.0);
}

TEST(RealTime, EventDrivenThreadWakesOnPortData) {
  samples::Counter counter("counter");
  samples::Adder adder("adder");
  ASSERT_EQ(counter.port("count")->connect_to(*adder.port("a"), ConnPolicy::data()).message, "");
  run(counter);
  run(adder);
  Activity ac(counter, ActivitySpec::periodic(0.002));
  Activity aa(adder, ActivitySpec::event_driven());
  adder.port("a")->set_trigger(&aa.trigger());
  aa.start_thread();
  ac.start_thread();
  std::this_thread::sleep_for(std::chrono::milliseconds(60));
  ac.stop_thread();
  aa.stop_thread();
  EXPECT_GT(aa.stats().cycles, 3u);
  EXPECT_LE(aa.stats().cycles, ac.stats().cycles + 1);
}
