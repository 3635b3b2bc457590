// UdpFaultProxy between a fake KRC and a fake remote on loopback UDP, in lockstep: it forwards
// both ways transparently, and drops, delays, reorders, duplicates and corrupts exactly as its
// rates and seed say, without allocating per cycle.
#include "fault_proxy/udp_fault_proxy.hpp"

#include "fault_proxy/register.hpp"
#include "fri/fri_codec.hpp"
#include "net/udp_socket.hpp"
#include "heap_counter.hpp"
#include "runtime/activity.hpp"
#include "runtime/factory.hpp"
#include "runtime/lockstep_executor.hpp"

#include <gtest/gtest.h>
#include <poll.h>

#include <algorithm>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace safedoor::faults {
namespace {

bool wait_readable(int fd, int timeout_ms) {
  pollfd p{fd, POLLIN, 0};
  return ::poll(&p, 1, timeout_ms) > 0;
}

// One end of the link: a socket that sends tagged datagrams and collects what arrives.
class End {
 public:
  End() { socket.bind("127.0.0.1", 0); }
  // A datagram of `size` bytes whose first two carry `tag`.
  void send_tagged(const net::UdpAddress& to, std::uint16_t tag, std::size_t size = 64) {
    tx.fill(0x5a);
    tx[0] = static_cast<std::uint8_t>(tag);
    tx[1] = static_cast<std::uint8_t>(tag >> 8);
    ASSERT_TRUE(socket.send_to(to, tx.data(), std::min(size, tx.size())));
  }
  // Every datagram waiting (after up to wait_ms for the first): their tags, in arrival order.
  std::vector<int> tags(int wait_ms = 2) {
    std::vector<int> out;
    while (wait_readable(socket.fd(), wait_ms)) {
      const ssize_t n = socket.receive(rx, from);
      if (n < 0) break;
      last_size = static_cast<std::size_t>(n);
      out.push_back(rx[0] | (rx[1] << 8));
    }
    return out;
  }
  net::UdpAddress address() const { return net::UdpAddress::resolve("127.0.0.1", socket.local_port()); }

  net::UdpSocket socket;
  net::UdpAddress from;
  std::array<std::uint8_t, 4096> rx{}, tx{};
  std::size_t last_size = 0;
};

class ProxyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    set("remote_port", Value(static_cast<int64_t>(remote.socket.local_port())));
  }
  void set(const char* name, const Value& v) { ASSERT_TRUE(proxy->set_property(name, v)) << name; }
  void start() {
    ASSERT_TRUE(proxy->configure()) << proxy->message();
    ASSERT_TRUE(proxy->start());
    ex.add(&activity);
    to_proxy = net::UdpAddress::resolve("127.0.0.1", proxy->krc_side_port());
  }
  // The KRC sends one measurement-sized datagram tagged `tag`; the proxy runs for `seconds`.
  void krc_sends(std::uint16_t tag, double seconds = 0.001) {
    krc.send_tagged(to_proxy, tag);
    wait_readable(proxy->event_fds().at(0), 1000);
    step(seconds);
  }
  void step(double seconds) {
    ASSERT_EQ(ex.step(seconds).message, "");
  }
  // A measurement through the proxy (so that it knows where the KRC is), then the remote's answer tagged
  // `tag`, readable at the proxy; the proxy has not run on it yet.
  void remote_answers(std::uint16_t tag) {
    krc_sends(1);
    remote.tags();
    remote.send_tagged(remote.from, tag);
    wait_readable(proxy->event_fds().at(1), 1000);
  }
  // The KRC sends tags 0 .. n-1, one a cycle: the tags that reached the remote, in their order.
  std::vector<int> krc_sends_tags(std::uint16_t n) {
    std::vector<int> arrived;
    for (std::uint16_t i = 0; i < n; ++i) {
      krc_sends(i);
      for (int t : remote.tags(0)) arrived.push_back(t);
    }
    return arrived;
  }
  double stat(const std::string& name) const {
    const Strings names = UdpFaultProxy::stat_names();
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return proxy->stats()(static_cast<Eigen::Index>(i));
    ADD_FAILURE() << "no counter " << name;
    return -1;
  }

  std::unique_ptr<UdpFaultProxy> proxy = std::make_unique<UdpFaultProxy>("FaultProxy");
  Activity activity{*proxy, ActivitySpec::event_driven(0.0005)};
  LockstepExecutor ex;
  End krc, remote;
  net::UdpAddress to_proxy;
};

TEST_F(ProxyTest, WithoutFaultsItIsTransparentBothWays) {
  start();
  for (std::uint16_t i = 1; i <= 20; ++i) {
    krc_sends(i);
    ASSERT_EQ(remote.tags(), std::vector<int>{i});
    // The remote answers to where the measurement came from; the KRC gets it from where it sent.
    remote.send_tagged(remote.from, static_cast<std::uint16_t>(1000 + i), fri::kCommandSize);
    wait_readable(proxy->event_fds().at(1), 1000);
    step(0.001);
    ASSERT_EQ(krc.tags(), std::vector<int>{1000 + i});
    EXPECT_EQ(krc.from, to_proxy);
    EXPECT_EQ(krc.last_size, fri::kCommandSize);
  }
  EXPECT_EQ(stat("msr_forwarded"), 20);
  EXPECT_EQ(stat("cmd_forwarded"), 20);
  EXPECT_EQ(stat("msr_dropped") + stat("cmd_dropped"), 0);
}

TEST_F(ProxyTest, DropsAtItsRateAndCountsEveryDrop) {
  set("msr_drop_rate", Value(0.3));
  start();
  int arrived = 0;
  for (std::uint16_t i = 0; i < 1000; ++i) {
    krc_sends(i);
    arrived += static_cast<int>(remote.tags(0).size());
  }
  EXPECT_EQ(arrived + stat("msr_dropped"), 1000);
  EXPECT_NEAR(stat("msr_dropped"), 300, 60);  // seeded: the same count every run
  EXPECT_EQ(stat("cmd_dropped"), 0);
}

TEST_F(ProxyTest, ADelayedDatagramArrivesAfterItsDelayOnTheComponentClock) {
  set("msr_delay_rate", Value(1.0));
  set("delay_s", Value(0.003));
  start();
  krc.send_tagged(to_proxy, 7);
  wait_readable(proxy->event_fds().at(0), 1000);
  step(0.0025);
  EXPECT_TRUE(remote.tags(5).empty()) << "released before its 3 ms";
  step(0.001);
  EXPECT_EQ(remote.tags(), std::vector<int>{7});
  EXPECT_EQ(stat("msr_delayed"), 1);
}

TEST_F(ProxyTest, AReorderedDatagramGoesOutRightAfterTheNextOne) {
  set("msr_reorder_rate", Value(1.0));
  start();
  krc_sends(1);
  EXPECT_TRUE(remote.tags(5).empty());
  ASSERT_TRUE(proxy->call("set_fault", {Value(std::string("msr_reorder_rate")), Value(0.0)}));
  krc_sends(2);
  EXPECT_EQ(remote.tags(), (std::vector<int>{2, 1}));
}

TEST_F(ProxyTest, AReorderedDatagramWithNoSuccessorGoesOutAfterMaxHold) {
  set("cmd_reorder_rate", Value(1.0));
  set("max_hold_s", Value(0.01));
  start();
  remote_answers(9);
  step(0.005);
  EXPECT_TRUE(krc.tags(5).empty());
  step(0.006);
  EXPECT_EQ(krc.tags(), std::vector<int>{9});
}

TEST_F(ProxyTest, ADuplicatedDatagramArrivesTwice) {
  set("cmd_duplicate_rate", Value(1.0));
  start();
  remote_answers(5);
  step(0.001);
  EXPECT_EQ(krc.tags(), (std::vector<int>{5, 5}));
  EXPECT_EQ(stat("cmd_duplicated"), 1);
}

TEST_F(ProxyTest, NanCorruptionMakesTheDecoderRefuseTheMeasurement) {
  set("msr_corrupt_rate", Value(1.0));
  set("corrupt_mode", Value(std::string("nan")));
  start();
  fri::FriMeasurement m;
  fri::MeasurementBytes bytes;
  for (int i = 0; i < 50; ++i) {
    m.send_seq_count = static_cast<std::uint16_t>(i);
    fri::encode_measurement(m, bytes);
    ASSERT_TRUE(krc.socket.send_to(to_proxy, bytes));
    wait_readable(proxy->event_fds().at(0), 1000);
    step(0.001);
    ASSERT_TRUE(wait_readable(remote.socket.fd(), 1000));
    const ssize_t n = remote.socket.receive(remote.rx, remote.from);
    fri::FriMeasurement out;
    EXPECT_EQ(fri::decode_measurement(remote.rx.data(), static_cast<std::size_t>(n), out), fri::DecodeStatus::NonFiniteValue);
  }
  EXPECT_EQ(stat("msr_corrupted"), 50);
}

TEST_F(ProxyTest, FlipCorruptionChangesAtMostFlipBytesBytes) {
  set("msr_corrupt_rate", Value(1.0));
  set("corrupt_mode", Value(std::string("flip")));
  set("flip_bytes", Value(int64_t{3}));
  start();
  std::array<std::uint8_t, 200> sent{};
  for (std::size_t i = 0; i < sent.size(); ++i) sent[i] = static_cast<std::uint8_t>(i);
  int changed_somewhere = 0;
  for (int k = 0; k < 30; ++k) {
    ASSERT_TRUE(krc.socket.send_to(to_proxy, sent));
    wait_readable(proxy->event_fds().at(0), 1000);
    step(0.001);
    ASSERT_TRUE(wait_readable(remote.socket.fd(), 1000));
    ASSERT_EQ(remote.socket.receive(remote.rx, remote.from), 200);
    int diff = 0;
    for (std::size_t i = 0; i < sent.size(); ++i) diff += remote.rx[i] != sent[i];
    EXPECT_LE(diff, 3);
    changed_somewhere += diff > 0;
  }
  EXPECT_EQ(changed_somewhere, 30);  // a flip XORs a non-zero byte: never a no-op
}

TEST_F(ProxyTest, FaultsApplyOnlyWithinTheirTimeWindow) {
  set("msr_drop_rate", Value(1.0));
  set("faults_from_s", Value(0.010));
  set("faults_until_s", Value(0.020));
  start();
  const std::vector<int> arrived = krc_sends_tags(30);
  EXPECT_EQ(stat("msr_dropped"), 10);
  for (int t : arrived) EXPECT_TRUE(t < 10 || t >= 20) << "datagram " << t << " passed inside the window";
}

TEST_F(ProxyTest, TheSameSeedGivesTheSameFaults) {
  set("msr_drop_rate", Value(0.2));
  set("msr_delay_rate", Value(0.2));
  set("msr_duplicate_rate", Value(0.2));
  start();
  std::vector<int> first = krc_sends_tags(200);
  step(0.01);
  for (int t : remote.tags(0)) first.push_back(t);

  auto again = std::make_unique<UdpFaultProxy>("again");
  Activity a2{*again, ActivitySpec::event_driven(0.0005)};
  LockstepExecutor ex2;
  ASSERT_TRUE(again->set_property("remote_port", Value(static_cast<int64_t>(remote.socket.local_port()))));
  ASSERT_TRUE(again->set_property("msr_drop_rate", Value(0.2)));
  ASSERT_TRUE(again->set_property("msr_delay_rate", Value(0.2)));
  ASSERT_TRUE(again->set_property("msr_duplicate_rate", Value(0.2)));
  ASSERT_TRUE(again->configure());
  ASSERT_TRUE(again->start());
  ex2.add(&a2);
  const net::UdpAddress to2 = net::UdpAddress::resolve("127.0.0.1", again->krc_side_port());
  std::vector<int> second;
  for (std::uint16_t i = 0; i < 200; ++i) {
    krc.send_tagged(to2, i);
    wait_readable(again->event_fds().at(0), 1000);
    ASSERT_EQ(ex2.step(0.001).message, "");
    for (int t : remote.tags(0)) second.push_back(t);
  }
  ASSERT_EQ(ex2.step(0.01).message, "");
  for (int t : remote.tags(0)) second.push_back(t);
  EXPECT_EQ(first, second);
  EXPECT_EQ(proxy->stats(), again->stats());
}

TEST_F(ProxyTest, AnswersFromAnyoneButTheRemoteAreNotForwarded) {
  start();
  krc_sends(1);
  remote.tags();
  End stranger;
  stranger.send_tagged(remote.from, 66);
  wait_readable(proxy->event_fds().at(1), 1000);
  step(0.001);
  EXPECT_TRUE(krc.tags(5).empty());
  EXPECT_EQ(stat("foreign"), 1);
}

TEST_F(ProxyTest, ThePerCyclePathAllocatesNothing) {
  set("msr_drop_rate", Value(0.1));
  set("msr_delay_rate", Value(0.1));
  set("msr_reorder_rate", Value(0.1));
  set("msr_duplicate_rate", Value(0.1));
  set("msr_corrupt_rate", Value(0.1));
  set("cmd_delay_rate", Value(0.2));
  SAFEDOOR_REQUIRE_HEAP_COUNTER();
  start();
  for (std::uint16_t i = 0; i < 20; ++i) krc_sends(i);  // warm up
  remote.tags(0);
  heap::begin();
  for (std::uint16_t i = 0; i < 500; ++i) {
    krc.send_tagged(to_proxy, i);
    wait_readable(proxy->event_fds().at(0), 1000);
    if (!ex.step(0.001)) break;
    while (remote.socket.receive(remote.rx, remote.from) >= 0) {
      remote.socket.send_to(remote.from, remote.rx.data(), fri::kCommandSize);
    }
  }
  EXPECT_EQ(heap::end(), 0);
  EXPECT_GT(stat("cmd_forwarded"), 300);
}

TEST(ProxyConfigure, APeriodicActivityIsRefusedNamingTheNeed) {
  auto p = std::make_unique<UdpFaultProxy>("FaultProxy");
  Activity a{*p, ActivitySpec::periodic(0.001)};
  const Result r = p->configure();
  ASSERT_FALSE(r);
  EXPECT_NE(r.message.find("needs an event-driven activity"), std::string::npos) << r.message;
}

TEST(ProxyConfigure, ATakenPortIsRefusedNamingHostAndPort) {
  net::UdpSocket taken;
  taken.bind("127.0.0.1", 0);
  auto p = std::make_unique<UdpFaultProxy>("FaultProxy");
  ASSERT_TRUE(p->set_property("krc_side_port", Value(static_cast<int64_t>(taken.local_port()))));
  const Result r = p->configure();
  ASSERT_FALSE(r);
  EXPECT_NE(r.message.find("127.0.0.1:" + std::to_string(taken.local_port())), std::string::npos) << r.message;
}

TEST(ProxyConfigure, PropertiesAndSetFaultAreValidated) {
  auto p = std::make_unique<UdpFaultProxy>("FaultProxy");
  EXPECT_FALSE(p->set_property("msr_drop_rate", Value(1.5)));
  EXPECT_FALSE(p->set_property("corrupt_mode", Value(std::string("scramble"))));
  Expected<Value> link = p->call("set_fault", {Value(std::string("remote_port")), Value(int64_t{1})});
  EXPECT_FALSE(link);
  EXPECT_NE(link.message.find("'remote_port' is not a fault property"), std::string::npos) << link.message;
  EXPECT_FALSE(p->call("set_fault", {Value(std::string("cmd_drop_rate")), Value(-0.1)}));
  EXPECT_FALSE(p->call("set_fault", {Value(std::string("cmd_drop_rate"))}));
  EXPECT_TRUE(p->call("set_fault", {Value(std::string("cmd_drop_rate")), Value(0.5)}));
  EXPECT_EQ(std::get<double>(p->property("cmd_drop_rate")->get()), 0.5);
}

TEST(ProxyFactory, RegistersAsUdpFaultProxy) {
  register_components();
  EXPECT_TRUE(ComponentFactory::instance().has("UdpFaultProxy"));
}

}  // namespace
}  // namespace safedoor::faults
