// One end of the FRI link locked to its peer (docs/safety.md, "Network"). FRI 1.0 has no
// authentication: any host that reaches a port can send plausible datagrams to it. So each end
// takes datagrams from one source only:
//   - a configured constraint: a host (INADDR_ANY: any) and a port (0: any);
//   - within it, the first sender whose datagram is valid locks the link (lock());
//   - from then on a datagram from any other source is foreign: ignored before it is decoded,
//     counted, and the newest one's source kept, so diagnostics can name it.
// The remote (FRIComponent) is constrained by krc_host/krc_port (unset: anything), the KRC
// emulator by remote_host/remote_port, the address it sends its measurements to.
// The per-cycle calls neither allocate nor throw.
#pragma once

#include "net/udp_socket.hpp"

#include <cstddef>
#include <cstdint>

namespace safedoor::fri {

class PeerLock {
 public:
  // No constraint, nothing locked: the first valid sender locks.
  void reset() noexcept { *this = PeerLock{}; }
  // Only `allowed` may lock; its INADDR_ANY host or port 0 mean any host or any port.
  void reset(const net::UdpAddress& allowed) noexcept;

  // True when `from` is the locked peer, or, before the lock, within the constraint.
  bool admits(const net::UdpAddress& from) const noexcept;
  // Locks to `from` if nothing is locked yet (call it with the source of a valid datagram).
  void lock(const net::UdpAddress& from) noexcept;
  // Counts a datagram that admits() refused; the first one since reset is reported on stderr in
  // one line naming `who`, the sender and the peer (one write(2): no lock, no allocation).
  void refuse(const net::UdpAddress& from, const char* who) noexcept;

  bool locked() const noexcept { return locked_; }
  const net::UdpAddress& peer() const noexcept { return peer_; }  // valid once locked
  std::uint64_t foreign() const noexcept { return foreign_; }
  const net::UdpAddress& last_foreign() const noexcept { return last_foreign_; }

 private:
  std::uint32_t host_ = 0;  // network order; 0: any
  std::uint16_t port_ = 0;  // network order; 0: any
  bool locked_ = false;
  net::UdpAddress peer_, last_foreign_;
  std::uint64_t foreign_ = 0;
};

// "a.b.c.d:port" into buf without allocating (for messages on the per-cycle path).
void format_address(const net::UdpAddress& a, char* buf, std::size_t size) noexcept;
// The IPv4 address as a number (a.b.c.d -> a*2^24 + b*2^16 + c*2^8 + d), for status records.
std::uint32_t address_number(const net::UdpAddress& a) noexcept;

}  // namespace safedoor::fri
