#include "fri/peer_lock.hpp"

#include <arpa/inet.h>
#include <unistd.h>

#include <algorithm>

#include <cstdio>

namespace safedoor::fri {

void PeerLock::reset(const net::UdpAddress& allowed) noexcept {
  reset();
  host_ = allowed.sa.sin_addr.s_addr;
  port_ = allowed.sa.sin_port;
}

bool PeerLock::admits(const net::UdpAddress& from) const noexcept {
  if (locked_) return from == peer_;
  return (host_ == INADDR_ANY || from.sa.sin_addr.s_addr == host_) && (port_ == 0 || from.sa.sin_port == port_);
}

void PeerLock::lock(const net::UdpAddress& from) noexcept {
  if (locked_) return;
  peer_ = from;
  locked_ = true;
}

void PeerLock::refuse(const net::UdpAddress& from, const char* who) noexcept {
  last_foreign_ = from;
  if (++foreign_ != 1) return;
  char sender[32], peer[32] = "its peer";
  format_address(from, sender, sizeof sender);
  if (locked_) format_address(peer_, peer, sizeof peer);
  char line[256];
  const int n = std::snprintf(line, sizeof line,
                              "safedoor: WARNING: %s: datagram from %s ignored: the FRI link is locked to %s; "
                              "further ones are only counted (foreign)\n",
                              who, sender, peer);
  if (n > 0) (void)!::write(STDERR_FILENO, line, static_cast<std::size_t>(std::min<int>(n, sizeof line - 1)));
}

void format_address(const net::UdpAddress& a, char* buf, std::size_t size) noexcept {
  const std::uint32_t h = ntohl(a.sa.sin_addr.s_addr);
  std::snprintf(buf, size, "%u.%u.%u.%u:%u", (h >> 24) & 0xffu, (h >> 16) & 0xffu, (h >> 8) & 0xffu, h & 0xffu,
                static_cast<unsigned>(a.port()));
}

std::uint32_t address_number(const net::UdpAddress& a) noexcept {
  return ntohl(a.sa.sin_addr.s_addr);
}

}  // namespace safedoor::fri
