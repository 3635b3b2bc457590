// A non-blocking IPv4 UDP socket, the "udp" implementation of a datagram link (datagram_link.hpp).
// Made for links of one datagram per cycle each way, so the per-cycle calls never block, never
// allocate and never throw; only bind() and UdpAddress::resolve(), called at configure time, may throw.
#pragma once

#include <netinet/in.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <sys/types.h>

namespace safedoor::net {

// An IPv4 endpoint: what receive() reports as the sender and send_to() takes as the destination.
struct UdpAddress {
  sockaddr_in sa{};  // sin_family is AF_INET once set; zero (invalid) by default

  // A dotted IPv4 address ("127.0.0.1", "0.0.0.0") or "localhost"; no name lookup, so
  // configuring never waits on a name server. Port 0..65535. Throws std::runtime_error naming host:port.
  static UdpAddress resolve(const std::string& host, int port);

  bool valid() const noexcept { return sa.sin_family == AF_INET; }
  std::uint16_t port() const noexcept { return ntohs(sa.sin_port); }
  std::string to_string() const;  // "a.b.c.d:port"; allocates, so not for the per-cycle path

  bool operator==(const UdpAddress& o) const noexcept {
    return sa.sin_family == o.sa.sin_family && sa.sin_port == o.sa.sin_port &&
           sa.sin_addr.s_addr == o.sa.sin_addr.s_addr;
  }
  bool operator!=(const UdpAddress& o) const noexcept { return !(*this == o); }
};

class UdpSocket {
 public:
  UdpSocket() = default;
  ~UdpSocket() { close(); }
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;
  UdpSocket(UdpSocket&& o) noexcept;
  UdpSocket& operator=(UdpSocket&& o) noexcept;

  // Opens the socket (closing any previous one) and binds it; port 0 picks an ephemeral port
  // (see local_port()). No SO_REUSEADDR: a port already taken must be refused, not shared.
  // Throws std::runtime_error "cannot bind UDP socket to host:port: <strerror>".
  void bind(const std::string& host, int port);
  void close() noexcept;

  bool is_open() const noexcept { return fd_ >= 0; }
  int fd() const noexcept { return fd_; }  // for poll(): readable when a datagram waits
  std::uint16_t local_port() const noexcept { return local_port_; }
  const UdpAddress& local_address() const noexcept { return local_; }

  // Sends one datagram; false if it did not go out whole (buffer full, no route: see last_error()).
  bool send_to(const UdpAddress& to, const std::uint8_t* data, std::size_t size) noexcept;
  template <std::size_t N>
  bool send_to(const UdpAddress& to, const std::array<std::uint8_t, N>& bytes) noexcept {
    return send_to(to, bytes.data(), N);
  }

  // Takes one waiting datagram into buf and returns its length, or -1 when none waits (EAGAIN is
  // not an error: last_error() is then 0) or on an error (last_error() is the errno).
  // As recv(MSG_TRUNC), the length returned is the datagram's own, which may exceed cap; the
  // buffer then holds only its first cap bytes. So a datagram too long for its type is seen as
  // too long (and refused by the decoder's size check), never cut down to a plausible size.
  ssize_t receive(std::uint8_t* buf, std::size_t cap, UdpAddress& from) noexcept;
  template <std::size_t N>
  ssize_t receive(std::array<std::uint8_t, N>& buf, UdpAddress& from) noexcept {
    return receive(buf.data(), N, from);
  }

  int last_error() const noexcept { return last_error_; }

 private:
  int fd_ = -1;
  std::uint16_t local_port_ = 0;
  UdpAddress local_;
  int last_error_ = 0;
};

}  // namespace safedoor::net
