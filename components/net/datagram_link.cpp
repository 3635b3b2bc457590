#include "net/datagram_link.hpp"

#include "net/in_process_link.hpp"

#include <linux/sockios.h>
#include <sys/ioctl.h>
#include <time.h>

#include <algorithm>
#include <stdexcept>

namespace safedoor::net {
namespace {

double clock_s(clockid_t id) noexcept {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// The kernel's loopback: a UdpSocket.
class UdpLink final : public DatagramLink {
 public:
  void bind(const std::string& host, int port) override {
    socket_.bind(host, port);
    // The first SIOCGSTAMPNS switches the kernel's receive timestamps on (receive_time_s()).
    timespec ts{};
    (void)::ioctl(socket_.fd(), SIOCGSTAMPNS, &ts);
  }
  void close() noexcept override { socket_.close(); }
  bool is_open() const noexcept override { return socket_.is_open(); }
  std::uint16_t local_port() const noexcept override { return socket_.local_port(); }
  const UdpAddress& local_address() const noexcept override { return socket_.local_address(); }
  bool send_to(const UdpAddress& to, const std::uint8_t* data, std::size_t size) noexcept override {
    return socket_.send_to(to, data, size);
  }
  ssize_t receive(std::uint8_t* buf, std::size_t cap, UdpAddress& from) noexcept override {
    return socket_.receive(buf, cap, from);
  }
  int last_error() const noexcept override { return socket_.last_error(); }
  int wake_fd() const noexcept override { return socket_.fd(); }
  void set_wake_trigger(EventTrigger*) noexcept override {}
  double receive_time_s() const noexcept override {
    timespec ts{};
    if (::ioctl(socket_.fd(), SIOCGSTAMPNS, &ts) == 0) {
      // Kernel stamps are CLOCK_REALTIME; move them to the monotonic clock the cycles run on.
      const double stamp = static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
      const double real = clock_s(CLOCK_REALTIME), mono = clock_s(CLOCK_MONOTONIC);
      return std::min(mono, stamp - (real - mono));
    }
    return clock_s(CLOCK_MONOTONIC);
  }

 private:
  UdpSocket socket_;
};

}  // namespace

Result link_kind_problem(const std::string& name) {
  return name == "udp" || name == "in_process" ? Result::success()
                                               : Result::failure("'" + name + "' is neither 'udp' nor 'in_process'");
}

LinkKind parse_link_kind(const std::string& name) {
  return name == "in_process" ? LinkKind::InProcess : LinkKind::Udp;
}

void DatagramLink::discard_waiting() noexcept {
  std::array<std::uint8_t, 64> scratch;
  UdpAddress from;
  while (receive(scratch, from) >= 0) {
  }
}

std::unique_ptr<DatagramLink> make_datagram_link(LinkKind kind) {
  if (kind == LinkKind::InProcess) return std::make_unique<InProcessLink>();
  return std::make_unique<UdpLink>();
}

}  // namespace safedoor::net
