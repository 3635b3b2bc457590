// The in-process datagram link (datagram_link.hpp, link "in_process"): ends that all live in one process
// exchange their datagrams through pre-allocated queues instead of the kernel's loopback, and behave as
// loopback UDP does, so that no end can tell but by speed: IPv4 host:port addresses in a namespace of
// their own, the sender's address on each datagram, a datagram to nobody or into a full queue lost, one
// longer than kMaxDatagram truncated and received with its own length (as recv with MSG_TRUNC); the
// receiving end's activity trigger is signalled on each arrival.
//
// bind and close take a mutex (configure and cleanup only); send and receive are lock-free and never
// allocate, so several lockstep deployments may run on several threads. The whole contract:
// docs/architecture.md, "The datagram links".
#pragma once

#include "net/datagram_link.hpp"

#include <cstdint>

namespace safedoor::net {

namespace in_process {
struct Endpoint;
}

class InProcessLink final : public DatagramLink {
 public:
  static constexpr std::size_t kMaxDatagram = kMaxDatagramBytes;
  static constexpr std::size_t kQueueDepth = 64;     // datagrams waiting per end
  static constexpr int kMaxEndpoints = 256;          // ends bound at once in the process

  InProcessLink() = default;
  ~InProcessLink() override { close(); }
  InProcessLink(const InProcessLink&) = delete;
  InProcessLink& operator=(const InProcessLink&) = delete;

  void bind(const std::string& host, int port) override;
  void close() noexcept override;
  bool is_open() const noexcept override { return end_ != nullptr; }
  std::uint16_t local_port() const noexcept override { return local_.valid() ? local_.port() : 0; }
  const UdpAddress& local_address() const noexcept override { return local_; }
  using DatagramLink::receive;  // the std::array forms
  using DatagramLink::send_to;
  bool send_to(const UdpAddress& to, const std::uint8_t* data, std::size_t size) noexcept override;
  ssize_t receive(std::uint8_t* buf, std::size_t cap, UdpAddress& from) noexcept override;
  int last_error() const noexcept override { return last_error_; }
  int wake_fd() const noexcept override { return -1; }
  void set_wake_trigger(EventTrigger* trigger) noexcept override;
  double receive_time_s() const noexcept override { return received_sent_s_; }

  // Datagrams lost at this end because its queue was full (since bind).
  std::uint64_t overflows() const noexcept;

 private:
  in_process::Endpoint* end_ = nullptr;
  UdpAddress local_, source_;  // source_: what receivers see as the sender (0.0.0.0 -> 127.0.0.1)
  // The last destination looked up, valid while the table has not changed since (generation).
  UdpAddress cached_to_;
  in_process::Endpoint* cached_end_ = nullptr;
  std::uint64_t cached_generation_ = 0;
  double received_sent_s_ = 0.0;
  int last_error_ = 0;
};

}  // namespace safedoor::net
