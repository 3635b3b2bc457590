#include <gtest/gtest.h>

#include "runtime/component.hpp"
#include "samples/counter.hpp"

using namespace safedoor;

namespace {
class Hooks : public Component {
 public:
  explicit Hooks(const std::string& n) : Component(n) {}
  bool refuse_start = false;
  bool refuse_configure_silently = false;
  bool throw_configure = false;
  int configured = 0, started = 0, stopped = 0, cleaned = 0, updates = 0, errors = 0;
  void raise_error() { error("sensor lost"); }

 protected:
  Result configureHook() override {
    if (throw_configure) throw std::runtime_error("bad file");
    if (refuse_configure_silently) return Result::failure("");
    ++configured;
    return Result::success();
  }
  Result startHook() override {
    if (refuse_start) return Result::failure("not homed");
    ++started;
    return Result::success();
  }
  void updateHook(const Cycle&) override { ++updates; }
  void errorHook(const Cycle&) override { ++errors; }
  void stopHook() override { ++stopped; }
  void cleanupHook() override { ++cleaned; }
};
}  // namespace

TEST(Lifecycle, FullCycleCallsEachHookOnce) {
  Hooks c("c");
  EXPECT_EQ(c.state(), TaskState::PreOperational);
  ASSERT_TRUE(c.configure());
  EXPECT_EQ(c.state(), TaskState::Stopped);
  ASSERT_TRUE(c.start());
  EXPECT_EQ(c.state(), TaskState::Running);
  c.update(Cycle{});
  ASSERT_TRUE(c.stop());
  EXPECT_EQ(c.state(), TaskState::Stopped);
  ASSERT_TRUE(c.cleanup());
  EXPECT_EQ(c.state(), TaskState::PreOperational);
  EXPECT_EQ(c.configured + c.started + c.updates + c.stopped + c.cleaned, 5);
}

TEST(Lifecycle, RefusedTransitionsSayWhy) {
  Hooks c("arm");
  Result r = c.start();
  EXPECT_FALSE(r);
  EXPECT_NE(r.message.find("cannot start arm: it is PreOperational"), std::string::npos) << r.message;
  EXPECT_FALSE(c.stop());
  EXPECT_FALSE(c.recover());
  r = c.cleanup();
  EXPECT_NE(r.message.find("PreOperational already"), std::string::npos) << r.message;
  ASSERT_TRUE(c.configure());
  ASSERT_TRUE(c.start());
  r = c.cleanup();
  EXPECT_NE(r.message.find("stop it first"), std::string::npos) << r.message;
  r = c.configure();
  EXPECT_FALSE(r);
  EXPECT_EQ(c.state(), TaskState::Running);
}

TEST(Lifecycle, HookRefusalKeepsStateAndGivesReason) {
  Hooks c("arm");
  c.refuse_start = true;
  ASSERT_TRUE(c.configure());
  Result r = c.start();
  EXPECT_FALSE(r);
  EXPECT_EQ(r.message, "arm: start refused: not homed");
  EXPECT_EQ(c.state(), TaskState::Stopped);
}

TEST(Lifecycle, AHookRefusalWithoutAReasonSaysSo) {
  Hooks c("arm");
  c.refuse_configure_silently = true;
  Result r = c.configure();
  EXPECT_EQ(r.message, "arm: configure refused: the hook refused without a reason");
  EXPECT_EQ(c.state(), TaskState::PreOperational);
}

TEST(Lifecycle, ReconfigureFromStoppedIsAllowed) {
  Hooks c("c");
  ASSERT_TRUE(c.configure());
  ASSERT_TRUE(c.configure());
  EXPECT_EQ(c.configured, 2);
}

TEST(Lifecycle, ThrowingHookLeavesExceptionWithMessage) {
  Hooks c("c");
  c.throw_configure = true;
  Result r = c.configure();
  EXPECT_FALSE(r);
  EXPECT_EQ(c.state(), TaskState::Exception);
  EXPECT_NE(c.message().find("bad file"), std::string::npos) << c.message();
  EXPECT_FALSE(c.start());
  EXPECT_FALSE(c.recover());
  ASSERT_TRUE(c.cleanup());
  EXPECT_EQ(c.state(), TaskState::PreOperational);
}

TEST(Lifecycle, ThrowInUpdateStopsTheComponent) {
  samples::Counter c("counter");
  ASSERT_TRUE(c.set_property_text("throw_at", "3"));
  ASSERT_TRUE(c.configure());
  ASSERT_TRUE(c.start());
  for (int i = 0; i < 5; ++i) c.update(Cycle{});
  EXPECT_EQ(c.state(), TaskState::Exception);
  EXPECT_NE(c.message().find("throw_at"), std::string::npos);
  EXPECT_FALSE(c.stop());  // an Exception is not Running: stop is refused, cleanup is the way out
  EXPECT_TRUE(c.cleanup());
}

TEST(Lifecycle, RunTimeErrorRunsErrorHookUntilRecovered) {
  Hooks c("c");
  ASSERT_TRUE(c.configure());
  ASSERT_TRUE(c.start());
  c.update(Cycle{});
  c.raise_error();
  EXPECT_EQ(c.state(), TaskState::RunTimeError);
  EXPECT_EQ(c.message(), "sensor lost");
  c.update(Cycle{});
  c.update(Cycle{});
  EXPECT_EQ(c.updates, 1);
  EXPECT_EQ(c.errors, 2);
  ASSERT_TRUE(c.recover());
  EXPECT_EQ(c.state(), TaskState::Running);
  c.update(Cycle{});
  EXPECT_EQ(c.updates, 2);
  ASSERT_TRUE(c.stop());  // stop is allowed from RunTimeError too
}
