// The in-process datagram link (net/in_process_link.hpp) behaves as loopback UDP does: bytes and
// sender addresses intact, taken addresses refused, datagrams to nobody or into a full queue lost,
// oversize ones seen with their own length; it wakes the receiver's trigger and never allocates.
#include "net/in_process_link.hpp"

#include "fri/fri_codec.hpp"
#include "net/udp_socket.hpp"
#include "heap_counter.hpp"
#include "runtime/event_trigger.hpp"

#include <gtest/gtest.h>

#include <array>
#include <stdexcept>
#include <string>

namespace safedoor::net {
namespace {

UdpAddress at(const InProcessLink& l) { return UdpAddress::resolve("127.0.0.1", l.local_port()); }

TEST(InProcessLink, CarriesTheBytesAndTheSendersAddress) {
  InProcessLink a, b;
  a.bind("127.0.0.1", 0);
  b.bind("127.0.0.1", 0);
  ASSERT_NE(a.local_port(), 0);
  ASSERT_NE(a.local_port(), b.local_port());
  fri::FriMeasurement m;
  m.send_seq_count = 4711;
  m.msr_jnt_pos << 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7;
  fri::MeasurementBytes bytes;
  fri::encode_measurement(m, bytes);
  ASSERT_TRUE(a.send_to(at(b), bytes));

  std::array<std::uint8_t, 2048> rx{};
  UdpAddress from;
  ASSERT_EQ(b.receive(rx, from), static_cast<ssize_t>(bytes.size()));
  EXPECT_TRUE(std::equal(bytes.begin(), bytes.end(), rx.begin()));
  EXPECT_EQ(from, at(a));  // so the receiver can answer it, or refuse a foreign sender
  fri::FriMeasurement back;
  ASSERT_EQ(fri::decode_measurement(rx.data(), bytes.size(), back), fri::DecodeStatus::Ok);
  EXPECT_EQ(back.send_seq_count, 4711);
  EXPECT_EQ(b.receive(rx, from), -1);  // nothing else waits
  EXPECT_EQ(b.last_error(), 0);
}

TEST(InProcessLink, RefusesATakenAddressButNotTheKernelsPort) {
  InProcessLink a, b;
  a.bind("127.0.0.1", 0);
  const int port = a.local_port();
  try {
    b.bind("127.0.0.1", port);
    FAIL() << "a taken address was bound twice";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("127.0.0.1:" + std::to_string(port)), std::string::npos) << e.what();
  }
  EXPECT_THROW(b.bind("0.0.0.0", port), std::runtime_error);  // any address overlaps it
  EXPECT_THROW(b.bind("not an address", 0), std::runtime_error);
  UdpSocket kernel;  // an in-process port is not the kernel's
  EXPECT_NO_THROW(kernel.bind("127.0.0.1", port));
  a.close();
  EXPECT_NO_THROW(b.bind("127.0.0.1", port));  // free again once closed
}

TEST(InProcessLink, AnEndBoundToAnyAddressReceivesForEveryHost) {
  InProcessLink any, sender;
  any.bind("0.0.0.0", 0);
  sender.bind("0.0.0.0", 0);
  const std::array<std::uint8_t, 3> bytes{1, 2, 3};
  ASSERT_TRUE(sender.send_to(UdpAddress::resolve("127.0.0.1", any.local_port()), bytes));
  std::array<std::uint8_t, 16> rx{};
  UdpAddress from;
  ASSERT_EQ(any.receive(rx, from), 3);
  EXPECT_EQ(from, UdpAddress::resolve("127.0.0.1", sender.local_port()));  // 0.0.0.0 reads as loopback
}

TEST(InProcessLink, LosesWhatNobodyReceivesAndWhatAFullQueueCannotHold) {
  InProcessLink a, b;
  a.bind("127.0.0.1", 0);
  b.bind("127.0.0.1", 0);
  const UdpAddress nobody = at(b);
  b.close();
  std::array<std::uint8_t, 8> tx{};
  EXPECT_TRUE(a.send_to(nobody, tx));  // as sendto on loopback: out, and lost

  b.bind("127.0.0.1", 0);
  for (std::size_t i = 0; i <= InProcessLink::kQueueDepth; ++i) {
    tx[0] = static_cast<std::uint8_t>(i);
    EXPECT_TRUE(a.send_to(at(b), tx));
  }
  EXPECT_EQ(b.overflows(), 1u);
  std::array<std::uint8_t, 8> rx{};
  UdpAddress from;
  for (std::size_t i = 0; i < InProcessLink::kQueueDepth; ++i) {
    ASSERT_EQ(b.receive(rx, from), 8);
    EXPECT_EQ(rx[0], static_cast<std::uint8_t>(i));  // first in, first out; the last one was lost
  }
  EXPECT_EQ(b.receive(rx, from), -1);
  EXPECT_FALSE(a.send_to(at(b), tx.data(), 70000));  // beyond UDP's payload, as sendto refuses it
}

TEST(InProcessLink, AnOversizeDatagramKeepsItsLengthAndIsRefusedByTheDecoder) {
  InProcessLink a, b;
  a.bind("127.0.0.1", 0);
  b.bind("127.0.0.1", 0);
  std::array<std::uint8_t, 3000> big{};
  big.fill(0x42);
  ASSERT_TRUE(a.send_to(at(b), big));
  std::array<std::uint8_t, 2048> rx{};
  UdpAddress from;
  const ssize_t n = b.receive(rx, from);
  EXPECT_EQ(n, 3000);  // recv(MSG_TRUNC): the datagram's own length, the buffer its first bytes
  EXPECT_EQ(rx[2047], 0x42);
  fri::FriCommand c;
  EXPECT_EQ(fri::decode_command(rx.data(), static_cast<std::size_t>(n), c), fri::DecodeStatus::WrongSize);
}

TEST(InProcessLink, WakesTheReceiversTriggerAndAllocatesNothingPerDatagram) {
  SAFEDOOR_REQUIRE_HEAP_COUNTER();
  InProcessLink a, b;
  a.bind("127.0.0.1", 0);
  b.bind("127.0.0.1", 0);
  EventTrigger trigger;
  b.set_wake_trigger(&trigger);
  fri::CommandBytes tx{};
  std::array<std::uint8_t, 2048> rx{};
  UdpAddress from;
  const UdpAddress to = at(b);
  heap::begin();
  int received = 0;
  for (int i = 0; i < 1000; ++i) {
    a.send_to(to, tx);
    if (!trigger.consume()) break;
    received += b.receive(rx, from) == static_cast<ssize_t>(tx.size());
  }
  EXPECT_EQ(heap::end(), 0);
  EXPECT_EQ(received, 1000);
  EXPECT_FALSE(trigger.pending());
}

}  // namespace
}  // namespace safedoor::net
