#include "net/udp_socket.hpp"

#include <arpa/inet.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <utility>

namespace safedoor::net {
namespace {

std::string endpoint_text(const std::string& host, int port) {
  return host + ":" + std::to_string(port);
}

}  // namespace

UdpAddress UdpAddress::resolve(const std::string& host, int port) {
  if (port < 0 || port > 65535)
    throw std::runtime_error("invalid UDP endpoint " + endpoint_text(host, port) +
                             ": port must be 0..65535");
  UdpAddress a;
  a.sa.sin_family = AF_INET;
  a.sa.sin_port = htons(static_cast<std::uint16_t>(port));
  // Numeric addresses only (and "localhost"): configure must not wait on a name server.
  const std::string ip = host == "localhost" ? "127.0.0.1" : host;
  if (inet_pton(AF_INET, ip.c_str(), &a.sa.sin_addr) != 1)
    throw std::runtime_error("invalid UDP endpoint " + endpoint_text(host, port) +
                             ": not a dotted IPv4 address");
  return a;
}

std::string UdpAddress::to_string() const {
  char ip[INET_ADDRSTRLEN] = "?";
  inet_ntop(AF_INET, &sa.sin_addr, ip, sizeof ip);
  return std::string(ip) + ":" + std::to_string(port());
}

UdpSocket::UdpSocket(UdpSocket&& o) noexcept
    : fd_(std::exchange(o.fd_, -1)),
      local_port_(std::exchange(o.local_port_, 0)),
      local_(std::exchange(o.local_, UdpAddress{})),
      last_error_(o.last_error_) {}

UdpSocket& UdpSocket::operator=(UdpSocket&& o) noexcept {
  if (this != &o) {
    close();
    fd_ = std::exchange(o.fd_, -1);
    local_port_ = std::exchange(o.local_port_, 0);
    local_ = std::exchange(o.local_, UdpAddress{});
    last_error_ = o.last_error_;
  }
  return *this;
}

void UdpSocket::bind(const std::string& host, int port) {
  close();
  UdpAddress addr = UdpAddress::resolve(host, port);
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0)
    throw std::runtime_error("cannot open UDP socket for " + endpoint_text(host, port) + ": " +
                             std::strerror(errno));
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&addr.sa), sizeof addr.sa) != 0) {
    const int err = errno;
    ::close(fd);
    throw std::runtime_error("cannot bind UDP socket to " + endpoint_text(host, port) + ": " +
                             std::strerror(err));
  }
  socklen_t len = sizeof addr.sa;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr.sa), &len);
  fd_ = fd;
  local_ = addr;
  local_port_ = addr.port();
  last_error_ = 0;
}

void UdpSocket::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  local_port_ = 0;
  local_ = UdpAddress{};
}

bool UdpSocket::send_to(const UdpAddress& to, const std::uint8_t* data, std::size_t size) noexcept {
  ssize_t n;
  do {
    n = ::sendto(fd_, data, size, MSG_DONTWAIT | MSG_NOSIGNAL,
                 reinterpret_cast<const sockaddr*>(&to.sa), sizeof to.sa);
  } while (n < 0 && errno == EINTR);
  if (n < 0) {
    last_error_ = errno;
    return false;
  }
  last_error_ = 0;
  return static_cast<std::size_t>(n) == size;
}

ssize_t UdpSocket::receive(std::uint8_t* buf, std::size_t cap, UdpAddress& from) noexcept {
  ssize_t n;
  socklen_t len;
  do {
    len = sizeof from.sa;
    n = ::recvfrom(fd_, buf, cap, MSG_DONTWAIT | MSG_TRUNC,
                   reinterpret_cast<sockaddr*>(&from.sa), &len);
  } while (n < 0 && errno == EINTR);
  if (n < 0) {
    last_error_ = (errno == EAGAIN || errno == EWOULDBLOCK) ? 0 : errno;
    return -1;
  }
  last_error_ = 0;
  return n;
}

}  // namespace safedoor::net
