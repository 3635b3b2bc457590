// Wakes an event-driven activity when data arrives on one of its event ports.
// signal() is called by a writer every cycle: an atomic store plus, in real-time mode, one eventfd write.
#pragma once
#include <atomic>
#include <cstdint>
#include <unistd.h>

namespace safedoor {

class EventTrigger {
 public:
  void set_fd(int fd) { fd_ = fd; }
  int fd() const { return fd_; }

  void signal() noexcept {
    pending_.store(true, std::memory_order_release);
    if (fd_ >= 0) {
      uint64_t one = 1;
      ssize_t r = ::write(fd_, &one, sizeof one);  // never blocks: an eventfd counter only overflows at 2^64
      (void)r;
    }
  }

  // True once per burst of signals; drains the eventfd too.
  bool consume() noexcept {
    if (fd_ >= 0) {
      uint64_t n;
      ssize_t r = ::read(fd_, &n, sizeof n);  // the fd is non-blocking
      (void)r;
    }
    return pending_.exchange(false, std::memory_order_acq_rel);
  }

  bool pending() const noexcept { return pending_.load(std::memory_order_acquire); }

 private:
  std::atomic<bool> pending_{false};
  int fd_ = -1;
};

}  // namespace safedoor
