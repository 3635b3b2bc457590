// One end of a datagram link: bind to host:port, send a datagram to an address, take the waiting ones
// with their senders' addresses. Two implementations, chosen by name (a component's `link` property):
//   "udp"         a UdpSocket (udp_socket.hpp): the kernel, across processes and hosts; the default,
//                 and the only choice for a real KRC;
//   "in_process"  an InProcessLink (in_process_link.hpp): the same bytes, with the same addresses,
//                 through a pre-allocated queue in this process, for lockstep runs whose ends all
//                 live in one process. No socket, no system call.
// The link carries datagrams: it neither encodes nor checks them.
//
// bind() (configure time) may throw std::runtime_error naming host:port; every other call is for the
// per-cycle path and never blocks, allocates or throws.
#pragma once
#include "runtime/result.hpp"

#include "net/udp_socket.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <sys/types.h>

namespace safedoor {
class EventTrigger;
}

namespace safedoor::net {

enum class LinkKind : std::uint8_t { Udp, InProcess };

// The largest datagram a link takes whole (more than any FRI datagram, so that an oversize one is seen
// whole and refused), and the most datagrams a component takes from its link in one cycle.
inline constexpr std::size_t kMaxDatagramBytes = 2048;
inline constexpr int kMaxDatagramsPerCycle = 64;

// Validator of a `link` property: empty if `name` is "udp" or "in_process", else why not.
Result link_kind_problem(const std::string& name);
LinkKind parse_link_kind(const std::string& name);  // "in_process" -> InProcess, anything else -> Udp
// The text a `link` property's description starts with.
inline constexpr const char* kLinkPropertyHelp =
    "'udp' (default: the kernel, any process or host) or 'in_process' (lockstep runs with both ends in "
    "this process: the same datagrams through a pre-allocated queue, no system call)";

class DatagramLink {
 public:
  virtual ~DatagramLink() = default;

  // Binds (closing any previous binding); port 0 picks a free one (see local_port()). An address
  // already bound is refused: "cannot bind <kind> link to host:port: <why>".
  virtual void bind(const std::string& host, int port) = 0;
  virtual void close() noexcept = 0;
  virtual bool is_open() const noexcept = 0;
  virtual std::uint16_t local_port() const noexcept = 0;
  virtual const UdpAddress& local_address() const noexcept = 0;

  // One datagram to `to`; false if it did not go out whole (see last_error()). As on loopback UDP, a
  // datagram to an address nobody has bound, or to a full queue, goes out and is lost.
  virtual bool send_to(const UdpAddress& to, const std::uint8_t* data, std::size_t size) noexcept = 0;
  // One waiting datagram into buf: its length, or -1 when none waits (last_error() 0) or on an error.
  // The length is the datagram's own (recv with MSG_TRUNC), which may exceed cap: a datagram too long
  // for its type is seen as too long and refused by the decoder, never cut down to a plausible size.
  virtual ssize_t receive(std::uint8_t* buf, std::size_t cap, UdpAddress& from) noexcept = 0;
  virtual int last_error() const noexcept = 0;

  // How the owner is woken when a datagram arrives: a descriptor to poll (UDP), or -1 and the owner's
  // activity trigger is signalled on each arrival instead (in-process; see set_wake_trigger).
  virtual int wake_fd() const noexcept = 0;
  virtual void set_wake_trigger(EventTrigger* trigger) noexcept = 0;
  // CLOCK_MONOTONIC seconds at which the datagram last received reached this end (UDP: the kernel's
  // receive stamp; in-process: when it was sent, which is when it arrived). Real-time runs only.
  virtual double receive_time_s() const noexcept = 0;

  template <std::size_t N>
  bool send_to(const UdpAddress& to, const std::array<std::uint8_t, N>& bytes) noexcept {
    return send_to(to, bytes.data(), N);
  }
  template <std::size_t N>
  ssize_t receive(std::array<std::uint8_t, N>& buf, UdpAddress& from) noexcept {
    return receive(buf.data(), N, from);
  }
  // Takes every waiting datagram (a new session starts clean).
  void discard_waiting() noexcept;
};

std::unique_ptr<DatagramLink> make_datagram_link(LinkKind kind);

}  // namespace safedoor::net
