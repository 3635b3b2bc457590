// UdpSocket (net/udp_socket.hpp): receiving never blocks and reports a datagram's whole length; a bad
// host is refused naming host and port.
#include "net/udp_socket.hpp"

#include <gtest/gtest.h>
#include <poll.h>

#include <array>
#include <stdexcept>
#include <string>

namespace safedoor::net {
namespace {

bool wait_readable(int fd, int timeout_ms) {
  pollfd p{fd, POLLIN, 0};
  return ::poll(&p, 1, timeout_ms) == 1;
}

TEST(UdpSocket, ReceiveNeverBlocksAndReportsTheWholeLengthOfALongDatagram) {
  UdpSocket a, b;
  a.bind("127.0.0.1", 0);
  b.bind("127.0.0.1", 0);
  std::array<std::uint8_t, 16> buf{};
  UdpAddress from;
  EXPECT_EQ(b.receive(buf, from), -1);
  EXPECT_EQ(b.last_error(), 0);
  std::array<std::uint8_t, 40> big{};
  ASSERT_TRUE(a.send_to(b.local_address(), big));
  ASSERT_TRUE(wait_readable(b.fd(), 1000));
  EXPECT_EQ(b.receive(buf, from), 40);
  EXPECT_EQ(from.port(), a.local_port());
  EXPECT_EQ(from.to_string(), "127.0.0.1:" + std::to_string(a.local_port()));
}

TEST(UdpSocket, ABadHostIsRefusedNamingHostAndPort) {
  UdpSocket s;
  try {
    s.bind("no.such.host", 4242);
    FAIL() << "bind succeeded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no.such.host:4242"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace safedoor::net
