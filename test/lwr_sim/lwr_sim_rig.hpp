// Test rig: LWRSim (the KRC) and, optionally, FRIComponent (the remote) in one lockstep
// deployment on loopback, both on ephemeral ports so that tests can run in parallel.
#pragma once

#include "fri/fri_codec.hpp"
#include "fri/fri_component.hpp"
#include "fri/krc_state_machine.hpp"
#include "fri/register.hpp"
#include "lwr_sim/lwr_sim.hpp"
#include "lwr_sim/register.hpp"
#include "net/udp_socket.hpp"
#include "runtime/deployment.hpp"

#include <gtest/gtest.h>
#include <poll.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <fstream>
#include <initializer_list>
#include <memory>
#include <string>
#include <vector>

namespace safedoor::sim::testing {

inline void register_types() {
  static const bool once = [] {
    fri::register_components();
    register_components();
    return true;
  }();
  (void)once;
}

inline std::string write_deployment(bool with_fri) {
  static std::atomic<int> counter{0};
  const std::string path = ::testing::TempDir() + "lwr_sim_rig_" + std::to_string(::getpid()) + "_" +
                           std::to_string(counter++) + ".xml";
  std::ofstream f(path);
  f << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<properties>\n"
    << "  <struct name=\"LWRSim\" type=\"LWRSim\">\n"
    << "    <struct name=\"Activity\" type=\"PeriodicActivity\">\n"
    << "      <simple name=\"Period\" type=\"double\"><value>0.001</value></simple>\n"
    << "    </struct>\n  </struct>\n";
  if (with_fri) {
    f << "  <struct name=\"FRI\" type=\"FRIComponent\">\n"
      << "    <struct name=\"Activity\" type=\"EventDrivenActivity\">\n"
      << "      <simple name=\"Timeout\" type=\"double\"><value>0.1</value></simple>\n"
      << "    </struct>\n"
      << "    <struct name=\"Properties\" type=\"PropertyBag\">\n"
      << "      <simple name=\"local_port\" type=\"long\"><value>0</value></simple>\n"
      << "    </struct>\n  </struct>\n";
  }
  f << "</properties>\n";
  return path;
}

inline HostMatrix joints(const JointVector& v) { return v; }

inline bool wait_readable(int fd, int timeout_ms) {
  pollfd p{fd, POLLIN, 0};
  return ::poll(&p, 1, timeout_ms) > 0;
}

// A remote of the test's own: receives measurements, answers them when told to.
struct TestRemote {
  net::UdpSocket socket;
  net::UdpAddress krc;
  std::array<std::uint8_t, 2048> rx{};
  fri::FriMeasurement msr;
  fri::RemoteModeRequester requester;
  std::uint16_t seq = 0;
  TestRemote() { socket.bind("127.0.0.1", 0); }

  // Takes every waiting measurement, keeps the newest (as FRIComponent does).
  bool receive(int wait_ms = 1000) {
    if (!wait_readable(socket.fd(), wait_ms)) return false;
    bool ok = false;
    for (ssize_t n; (n = socket.receive(rx, krc)) >= 0;)
      ok = fri::decode_measurement(rx.data(), static_cast<std::size_t>(n), msr) == fri::DecodeStatus::Ok;
    return ok;
  }
  // The monitor-mode mirror of the newest measurement, with the handshake's KRL block.
  fri::FriCommand mirror() {
    requester.observe(msr);
    fri::FriCommand c = fri::monitor_mode_mirror(msr);
    requester.fill(c.krl);
    return c;
  }
  void send(fri::FriCommand c) {
    c.send_seq_count = ++seq;
    fri::CommandBytes bytes;
    fri::encode_command(c, bytes);
    ASSERT_TRUE(socket.send_to(krc, bytes));
  }
  void answer() { send(mirror()); }
};

class Rig {
 public:
  // `remote_port`: where LWRSim sends when there is no FRI component (a test's own socket).
  explicit Rig(std::vector<Override> sim_overrides = {}, bool with_fri = true, int remote_port = 0) {
    register_types();
    path_ = write_deployment(with_fri);
    for (auto& o : sim_overrides) o.first = "LWRSim." + o.first;
    d_ = Deployment::load(path_, sim_overrides, RunMode::Lockstep);
    sim_ = dynamic_cast<LWRSim*>(d_->find("LWRSim"));
    if (with_fri) {
      fri_ = dynamic_cast<fri::FRIComponent*>(d_->find("FRI"));
      Result r = fri_->configure();
      EXPECT_TRUE(r.ok) << r.message;
      remote_port = fri_->bound_port();
    }
    Result s = sim_->set_property("remote_port", Value(static_cast<int64_t>(remote_port)));
    EXPECT_TRUE(s.ok) << s.message;
    Result c = sim_->configure();
    EXPECT_TRUE(c.ok) << c.message;
    if (fri_) {
      EXPECT_TRUE(fri_->start().ok);
    }
    Result st = sim_->start();
    EXPECT_TRUE(st.ok) << st.message;
  }
  Rig(std::initializer_list<Override> sim_overrides, bool with_fri = true, int remote_port = 0)
      : Rig(std::vector<Override>(sim_overrides), with_fri, remote_port) {}
  ~Rig() {
    d_.reset();
    std::remove(path_.c_str());
  }

  void step(double seconds) {
    Result r = d_->step(seconds);
    ASSERT_TRUE(r.ok) << r.message;
  }
  // One FRI cycle at a time, calling f() after each; stops early when f returns false.
  template <typename F>
  void cycles(int n, F f) {
    for (int i = 0; i < n; ++i) {
      step(0.001);
      if (!f()) return;
    }
  }

  void write(const char* fri_input, const JointVector& v) {
    ASSERT_EQ(fri_->port(fri_input)->host_write(joints(v)).message, "");
  }
  template <typename T>
  T read(const char* port) {
    Component* owner = sim_->port(port) ? static_cast<Component*>(sim_) : static_cast<Component*>(fri_);
    Expected<HostSample> sample = owner->port(port)->host_read();
    EXPECT_TRUE(sample) << sample.message;
    T out{};
    EXPECT_EQ(HostCodec<T>::from_host(sample.value.matrix, out).message, "");
    return out;
  }

  // Joint impedance parameters for the remote's answers (FRI input ports).
  void command(const JointVector& stiffness, const JointVector& damping, const JointVector& torque) {
    write("cmdJntStiff", stiffness);
    write("cmdJntDamp", damping);
    write("cmdJntTrq", torque);
  }
  // Warm-up (the KRC needs 100 cycles of statistics), handshake, until the KRC is in command mode.
  bool enter_command_mode() {
    step(0.15);
    EXPECT_TRUE(std::get<bool>(fri_->call("request_command_mode", {}).value));
    for (int i = 0; i < 50 && sim_->status().state != fri::FriState::Command; ++i) step(0.001);
    return sim_->status().state == fri::FriState::Command;
  }

  LWRSim& sim() { return *sim_; }
  fri::FRIComponent& fri() { return *fri_; }
  Deployment& deployment() { return *d_; }
  const ArmSample& arm() const { return sim_->physics()->sample(); }

 private:
  std::string path_;
  std::unique_ptr<Deployment> d_;
  LWRSim* sim_ = nullptr;
  fri::FRIComponent* fri_ = nullptr;
};

}  // namespace safedoor::sim::testing
