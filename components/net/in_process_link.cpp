#include "net/in_process_link.hpp"

#include "runtime/event_trigger.hpp"

#include <time.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <mutex>
#include <stdexcept>

namespace safedoor::net {
namespace in_process {

// The largest datagram UDP over IPv4 carries; a longer one is refused on send, as sendto does.
constexpr std::size_t kMaxUdpPayload = 65507;
constexpr std::uint16_t kFirstEphemeral = 32768, kLastEphemeral = 60999;  // Linux's default range
static_assert((InProcessLink::kQueueDepth & (InProcessLink::kQueueDepth - 1)) == 0, "a power of two");

struct Cell {
  std::atomic<std::size_t> seq{0};
  UdpAddress from;
  std::size_t size = 0;  // the datagram's own length; bytes holds at most kMaxDatagram of it
  double sent_s = 0.0;
  std::array<std::uint8_t, InProcessLink::kMaxDatagram> bytes{};
};

// One bound end: a bounded multi-producer, multi-consumer queue (each cell's sequence number says
// whether it is free for the producer at that position or filled for the consumer).
struct Endpoint {
  std::atomic<std::uint64_t> key{0};  // 0: free; else bound_key(address)
  std::atomic<EventTrigger*> wake{nullptr};
  std::atomic<std::uint64_t> overflows{0};
  alignas(64) std::atomic<std::size_t> enqueue{0};
  alignas(64) std::atomic<std::size_t> dequeue{0};
  Cell cells[InProcessLink::kQueueDepth];

  void reset() noexcept {
    for (std::size_t i = 0; i < InProcessLink::kQueueDepth; ++i) cells[i].seq.store(i, std::memory_order_relaxed);
    enqueue.store(0, std::memory_order_relaxed);
    dequeue.store(0, std::memory_order_relaxed);
    overflows.store(0, std::memory_order_relaxed);
    wake.store(nullptr, std::memory_order_relaxed);
  }

  bool push(const UdpAddress& from, const std::uint8_t* data, std::size_t size, double sent_s) noexcept {
    std::size_t pos = enqueue.load(std::memory_order_relaxed);
    Cell* c;
    for (;;) {
      c = &cells[pos & (InProcessLink::kQueueDepth - 1)];
      const std::size_t seq = c->seq.load(std::memory_order_acquire);
      const auto dif = static_cast<std::ptrdiff_t>(seq - pos);
      if (dif == 0) {
        if (enqueue.compare_exchange_weak(pos, pos + 1, std::memory_order_relaxed)) break;
      } else if (dif < 0) {
        return false;  // full
      } else {
        pos = enqueue.load(std::memory_order_relaxed);
      }
    }
    c->from = from;
    c->size = size;
    c->sent_s = sent_s;
    std::memcpy(c->bytes.data(), data, std::min(size, InProcessLink::kMaxDatagram));
    c->seq.store(pos + 1, std::memory_order_release);
    return true;
  }

  // The datagram's length, or -1 if none waits.
  ssize_t pop(std::uint8_t* buf, std::size_t cap, UdpAddress& from, double& sent_s) noexcept {
    std::size_t pos = dequeue.load(std::memory_order_relaxed);
    Cell* c;
    for (;;) {
      c = &cells[pos & (InProcessLink::kQueueDepth - 1)];
      const std::size_t seq = c->seq.load(std::memory_order_acquire);
      const auto dif = static_cast<std::ptrdiff_t>(seq - (pos + 1));
      if (dif == 0) {
        if (dequeue.compare_exchange_weak(pos, pos + 1, std::memory_order_relaxed)) break;
      } else if (dif < 0) {
        return -1;  // empty
      } else {
        pos = dequeue.load(std::memory_order_relaxed);
      }
    }
    from = c->from;
    sent_s = c->sent_s;
    const std::size_t size = c->size;
    std::memcpy(buf, c->bytes.data(), std::min({size, cap, InProcessLink::kMaxDatagram}));
    c->seq.store(pos + InProcessLink::kQueueDepth, std::memory_order_release);
    return static_cast<ssize_t>(size);
  }
};

std::uint64_t bound_key(const UdpAddress& a) noexcept {
  return (1ull << 48) | (static_cast<std::uint64_t>(a.sa.sin_addr.s_addr) << 16) | a.port();
}
std::uint16_t key_port(std::uint64_t k) noexcept { return static_cast<std::uint16_t>(k & 0xffff); }
std::uint32_t key_ip(std::uint64_t k) noexcept { return static_cast<std::uint32_t>((k >> 16) & 0xffffffffu); }

// The process's table of ends. Slots are created on first use and never freed (they are reused).
struct Hub {
  std::mutex mutex;  // bind and close only
  std::atomic<Endpoint*> slots[InProcessLink::kMaxEndpoints] = {};
  std::atomic<int> used{0};                 // slots [0, used) may hold an end
  std::atomic<std::uint64_t> generation{1};  // changes on every bind and close
  std::uint16_t next_ephemeral = kFirstEphemeral;

  // Bound to a port that `ip` on `port` would clash with (UDP: the same address, or either is 0.0.0.0).
  bool taken(std::uint32_t ip, std::uint16_t port) const noexcept {
    for (int i = 0; i < used.load(std::memory_order_relaxed); ++i) {
      const Endpoint* e = slots[i].load(std::memory_order_relaxed);
      const std::uint64_t k = e ? e->key.load(std::memory_order_relaxed) : 0;
      if (k && key_port(k) == port && (key_ip(k) == ip || key_ip(k) == INADDR_ANY || ip == INADDR_ANY)) return true;
    }
    return false;
  }

  // The end that receives what is sent to `to`, or nullptr. Lock-free.
  Endpoint* find(const UdpAddress& to) const noexcept {
    const std::uint16_t port = to.port();
    const std::uint32_t ip = to.sa.sin_addr.s_addr;
    const int n = used.load(std::memory_order_acquire);
    for (int i = 0; i < n; ++i) {
      Endpoint* e = slots[i].load(std::memory_order_acquire);
      const std::uint64_t k = e ? e->key.load(std::memory_order_acquire) : 0;
      if (k && key_port(k) == port && (key_ip(k) == ip || key_ip(k) == htonl(INADDR_ANY))) return e;
    }
    return nullptr;
  }
};

Hub& hub() {
  static Hub h;
  return h;
}

double monotonic_s() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace in_process

void InProcessLink::bind(const std::string& host, int port) {
  using namespace in_process;
  close();
  UdpAddress addr;
  try {
    addr = UdpAddress::resolve(host, port);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("cannot bind in-process link: ") + e.what());
  }
  Hub& h = hub();
  std::lock_guard<std::mutex> lock(h.mutex);
  const std::uint32_t ip = addr.sa.sin_addr.s_addr;
  if (port == 0) {
    int tries = kLastEphemeral - kFirstEphemeral + 1;
    while (tries-- > 0 && h.taken(ip, h.next_ephemeral))
      h.next_ephemeral = h.next_ephemeral == kLastEphemeral ? kFirstEphemeral : h.next_ephemeral + 1;
    if (tries < 0)
      throw std::runtime_error("cannot bind in-process link to " + host + ":0: no free port");
    addr.sa.sin_port = htons(h.next_ephemeral);
    h.next_ephemeral = h.next_ephemeral == kLastEphemeral ? kFirstEphemeral : h.next_ephemeral + 1;
  } else if (h.taken(ip, static_cast<std::uint16_t>(port))) {
    throw std::runtime_error("cannot bind in-process link to " + host + ":" + std::to_string(port) +
                             ": Address already in use");
  }
  int slot = -1;
  for (int i = 0; i < h.used.load(std::memory_order_relaxed) && slot < 0; ++i) {
    const Endpoint* e = h.slots[i].load(std::memory_order_relaxed);
    if (e && e->key.load(std::memory_order_relaxed) == 0) slot = i;
  }
  if (slot < 0) {
    const int n = h.used.load(std::memory_order_relaxed);
    if (n >= kMaxEndpoints)
      throw std::runtime_error("cannot bind in-process link to " + host + ":" + std::to_string(port) + ": all " +
                               std::to_string(kMaxEndpoints) + " in-process ends of this process are bound");
    h.slots[n].store(new Endpoint(), std::memory_order_release);
    h.used.store(n + 1, std::memory_order_release);
    slot = n;
  }
  Endpoint* e = h.slots[slot].load(std::memory_order_relaxed);
  e->reset();
  e->key.store(bound_key(addr), std::memory_order_release);
  h.generation.fetch_add(1, std::memory_order_acq_rel);
  end_ = e;
  local_ = addr;
  source_ = addr;
  if (source_.sa.sin_addr.s_addr == htonl(INADDR_ANY)) source_.sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  cached_end_ = nullptr;
  received_sent_s_ = 0.0;
  last_error_ = 0;
}

void InProcessLink::close() noexcept {
  using namespace in_process;
  if (!end_) return;
  Hub& h = hub();
  {
    std::lock_guard<std::mutex> lock(h.mutex);
    end_->wake.store(nullptr, std::memory_order_release);
    end_->key.store(0, std::memory_order_release);
    h.generation.fetch_add(1, std::memory_order_acq_rel);
  }
  end_ = nullptr;
  cached_end_ = nullptr;
  local_ = source_ = UdpAddress{};
}

void InProcessLink::set_wake_trigger(EventTrigger* trigger) noexcept {
  if (end_) end_->wake.store(trigger, std::memory_order_release);
}

std::uint64_t InProcessLink::overflows() const noexcept {
  return end_ ? end_->overflows.load(std::memory_order_relaxed) : 0;
}

bool InProcessLink::send_to(const UdpAddress& to, const std::uint8_t* data, std::size_t size) noexcept {
  using namespace in_process;
  if (!end_) {
    last_error_ = EBADF;
    return false;
  }
  if (size > kMaxUdpPayload || !to.valid()) {
    last_error_ = size > kMaxUdpPayload ? EMSGSIZE : EAFNOSUPPORT;
    return false;
  }
  last_error_ = 0;
  const std::uint64_t g = hub().generation.load(std::memory_order_acquire);
  if (g != cached_generation_ || to != cached_to_) {
    cached_end_ = hub().find(to);
    cached_to_ = to;
    cached_generation_ = g;
  }
  Endpoint* dest = cached_end_;
  if (!dest) return true;  // nobody bound there: lost, as on loopback UDP
  if (!dest->push(source_, data, size, monotonic_s())) {
    dest->overflows.fetch_add(1, std::memory_order_relaxed);
    return true;  // the receiver's queue is full: lost at the receiver, as UDP's socket buffer drops it
  }
  if (EventTrigger* t = dest->wake.load(std::memory_order_acquire)) t->signal();
  return true;
}

ssize_t InProcessLink::receive(std::uint8_t* buf, std::size_t cap, UdpAddress& from) noexcept {
  if (!end_) {
    last_error_ = EBADF;
    return -1;
  }
  last_error_ = 0;
  return end_->pop(buf, cap, from, received_sent_s_);
}

}  // namespace safedoor::net
