// The KRC end of an FRI link for tests: sends measurements on loopback UDP, reads the answers.
#pragma once

#include <gtest/gtest.h>
#include <poll.h>

#include <array>
#include <cstdint>

#include "fri/fri_codec.hpp"
#include "net/udp_socket.hpp"

namespace safedoor::fri {

inline bool wait_readable(int fd, int timeout_ms) {
  pollfd p{fd, POLLIN, 0};
  return ::poll(&p, 1, timeout_ms) > 0;
}

inline JointVector ramp(double first, double step) {
  JointVector v;
  for (int i = 0; i < 7; ++i) v(i) = first + step * i;
  return v;
}

// The KRC end of the link: sends measurements, reads the answers.
class FakeKrc {
 public:
  FakeKrc() {
    socket_.bind("127.0.0.1", 0);
    msr.intf.state = FriState::Monitor;
    msr.intf.quality = FriQuality::Perfect;
    msr.intf.desired_msr_sample_time = 0.001;
    msr.intf.desired_cmd_sample_time = 0.001;
    msr.robot.control = ControlScheme::JntImp;
    msr.robot.power = 0x7f;
    msr.msr_jnt_pos = ramp(0.1, 0.1);
    msr.cmd_jnt_pos = ramp(0.1, 0.1);
    msr.cmd_jnt_pos_fri_offset = ramp(0.01, 0.001);
  }

  void aim_at(std::uint16_t port) { remote_ = net::UdpAddress::resolve("127.0.0.1", port); }
  std::uint16_t port() const { return socket_.local_port(); }

  // Sends `msr` with the next sendSeqCount (or the one given).
  void send() { send_with_seq(static_cast<std::uint16_t>(seq_ + 1)); }
  void send_with_seq(std::uint16_t seq) {
    seq_ = seq;
    msr.send_seq_count = seq;
    msr.intf.timestamp += 0.001;
    encode_measurement(msr, bytes_);
    ASSERT_TRUE(socket_.send_to(remote_, bytes_));
  }
  void send_raw(const std::uint8_t* data, std::size_t size) {
    ASSERT_TRUE(socket_.send_to(remote_, data, size));
  }
  MeasurementBytes encoded(std::uint16_t seq) {
    msr.send_seq_count = seq;
    encode_measurement(msr, bytes_);
    return bytes_;
  }

  // One answer, decoded; false when none comes within the wait.
  bool receive(FriCommand& out, int wait_ms = 1000) {
    if (!wait_readable(socket_.fd(), wait_ms)) return false;
    net::UdpAddress from;
    const ssize_t n = socket_.receive(rx_, from);
    return n > 0 && decode_command(rx_.data(), static_cast<std::size_t>(n), out) == DecodeStatus::Ok;
  }
  int count_answers(int wait_ms = 20) {
    int n = 0;
    FriCommand c;
    while (receive(c, wait_ms)) ++n;
    return n;
  }

  FriMeasurement msr;

 private:
  net::UdpSocket socket_;
  net::UdpAddress remote_;
  MeasurementBytes bytes_{};
  std::array<std::uint8_t, 2048> rx_{};
  std::uint16_t seq_ = 100;
};

}  // namespace safedoor::fri
