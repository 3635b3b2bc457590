#include "runtime/activity.hpp"

#include <poll.h>
#include <pthread.h>
#include <sched.h>
#include <sys/eventfd.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <mutex>

#include "runtime/component.hpp"

namespace safedoor {

const char* to_string(ActivityKind k) {
  switch (k) {
    case ActivityKind::Periodic: return "PeriodicActivity";
    case ActivityKind::EventDriven: return "EventDrivenActivity";
    case ActivityKind::Slave: return "SlaveActivity";
  }
  return "?";
}

int64_t monotonic_ns() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

Activity::Activity(Component& component, ActivitySpec spec) : component_(component), spec_(std::move(spec)) {
  component_.set_activity(this);
}

Activity::~Activity() {
  stop_thread();
  if (component_.activity() == this) component_.set_activity(nullptr);
}

void Activity::record(double seconds, bool overrun) noexcept {
  cycles_.fetch_add(1, std::memory_order_relaxed);
  last_s_.store(seconds, std::memory_order_relaxed);
  sum_s_.store(sum_s_.load(std::memory_order_relaxed) + seconds, std::memory_order_relaxed);
  if (seconds > max_s_.load(std::memory_order_relaxed)) max_s_.store(seconds, std::memory_order_relaxed);
  if (overrun) overruns_.fetch_add(1, std::memory_order_relaxed);
}

ActivityStats Activity::stats() const {
  ActivityStats s;
  s.cycles = cycles_.load(std::memory_order_relaxed);
  s.overruns = overruns_.load(std::memory_order_relaxed);
  s.last_s = last_s_.load(std::memory_order_relaxed);
  s.max_s = max_s_.load(std::memory_order_relaxed);
  s.mean_s = s.cycles ? sum_s_.load(std::memory_order_relaxed) / static_cast<double>(s.cycles) : 0.0;
  return s;
}

Cycle Activity::cycle_at(int64_t now_ns, bool timed_out) noexcept {
  Cycle c;
  c.time_s = static_cast<double>(now_ns) * 1e-9;
  c.timed_out = timed_out;
  const bool running = component_.is_running();
  if (running && has_last_) c.period_s = static_cast<double>(now_ns - last_ns_) * 1e-9;
  else if (spec_.kind == ActivityKind::Periodic) c.period_s = spec_.period_s;
  // A cycle in which the component did not run (stopped) is no reference: the first one after a start
  // has the nominal period (periodic) or none (event-driven).
  has_last_ = running;
  last_ns_ = now_ns;
  return c;
}

void Activity::step(int64_t now_ns, bool timed_out) noexcept {
  const Cycle cycle = cycle_at(now_ns, timed_out);
  int64_t t0 = monotonic_ns();
  component_.update(cycle);
  double dt = static_cast<double>(monotonic_ns() - t0) * 1e-9;
  // In lockstep simulated time waits for every cycle, so none is late: no overrun is counted, and what a run
  // reports (a supervisor's findings among it) does not depend on the machine's load. The cycle times are kept.
  record(dt, false);
}

void Activity::run_slaves(const Cycle& cycle) noexcept {
  for (Activity* s : slaves_) {
    int64_t t0 = monotonic_ns();
    s->component_.update(cycle);
    s->record(static_cast<double>(monotonic_ns() - t0) * 1e-9, false);
  }
}

bool Activity::ready(bool poll_descriptors) noexcept {
  if (!component_.is_running()) return false;
  if (trigger_.pending()) return true;
  const auto& fds = component_.event_fds();
  if (!poll_descriptors || fds.empty()) return false;
  pollfd pfds[16];
  nfds_t n = 0;
  for (int fd : fds)
    if (n < 16) pfds[n++] = {fd, POLLIN, 0};
  return ::poll(pfds, n, 0) > 0;
}

void Activity::apply_scheduling() {
  static std::once_flag warned_rt, warned_cpu;
  if (spec_.scheduler == "ORO_SCHED_RT") {
    sched_param p{};
    p.sched_priority = spec_.priority > 0 ? spec_.priority : 1;
    int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
    rt_granted_ = (rc == 0);
    if (rc != 0) {
      std::call_once(warned_rt, [&] {
        std::fprintf(stderr,
                     "safedoor: WARNING: real-time scheduling refused (SCHED_FIFO priority %d for %s: %s); "
                     "activities run with SCHED_OTHER and timing is not guaranteed. Grant CAP_SYS_NICE or an "
                     "rtprio limit to run real time. This warning is shown once.\n",
                     p.sched_priority, component_.name().c_str(), std::strerror(rc));
      });
    }
  }
  if (spec_.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(spec_.cpu, &set);
    int rc = pthread_setaffinity_np(pthread_self(), sizeof set, &set);
    if (rc != 0) {
      std::call_once(warned_cpu, [&] {
        std::fprintf(stderr, "safedoor: WARNING: CPU affinity %d refused for %s: %s; running on any CPU.\n",
                     spec_.cpu, component_.name().c_str(), std::strerror(rc));
      });
    }
  }
}

void Activity::start_thread() {
  if (spec_.kind == ActivityKind::Slave || thread_.joinable()) return;
  stop_requested_ = false;
  stop_fd_ = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (spec_.kind == ActivityKind::EventDriven) {
    trigger_fd_ = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
    trigger_.set_fd(trigger_fd_);
  }
  thread_ = std::thread([this] {
    apply_scheduling();
    if (spec_.kind == ActivityKind::Periodic) run_periodic();
    else run_event_driven();
  });
}

void Activity::stop_thread() {
  if (!thread_.joinable()) return;
  stop_requested_ = true;
  uint64_t one = 1;
  ssize_t r = ::write(stop_fd_, &one, sizeof one);
  (void)r;
  thread_.join();
  trigger_.set_fd(-1);
  ::close(stop_fd_);
  stop_fd_ = -1;
  if (trigger_fd_ >= 0) ::close(trigger_fd_);
  trigger_fd_ = -1;
}

void Activity::run_periodic() {
  const int64_t period = static_cast<int64_t>(spec_.period_s * 1e9);
  int64_t next = monotonic_ns();
  while (!stop_requested_.load(std::memory_order_acquire)) {
    int64_t t0 = monotonic_ns();
    component_.update(cycle_at(next, false));
    int64_t t1 = monotonic_ns();
    next += period;
    bool overrun = false;
    while (next <= t1) {  // missed deadlines are skipped, not caught up in a burst
      next += period;
      overrun = true;
    }
    record(static_cast<double>(t1 - t0) * 1e-9, overrun);
    timespec ts{static_cast<time_t>(next / 1000000000LL), static_cast<long>(next % 1000000000LL)};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
  }
}

void Activity::run_event_driven() {
  const int timeout_ms = spec_.timeout_s > 0 ? static_cast<int>(spec_.timeout_s * 1000.0 + 0.5) : 100;
  int64_t last = monotonic_ns();
  while (!stop_requested_.load(std::memory_order_acquire)) {
    pollfd pfds[18];
    nfds_t n = 0;
    pfds[n++] = {stop_fd_, POLLIN, 0};
    // A component that does not run leaves its data unread: wait for the stop signal only, briefly.
    bool running = component_.is_running();
    if (running) {
      pfds[n++] = {trigger_fd_, POLLIN, 0};
      for (int fd : component_.event_fds())
        if (n < 18) pfds[n++] = {fd, POLLIN, 0};
    }
    int rc = ::poll(pfds, n, running ? timeout_ms : 10);
    if (!running) {
      last = monotonic_ns();
      continue;
    }
    if (stop_requested_.load(std::memory_order_acquire)) break;
    int64_t now = monotonic_ns();
    if (rc > 0) {
      trigger_.consume();
      step(now, false);
      last = now;
    } else if (rc == 0 && spec_.timeout_s > 0 && now - last >= static_cast<int64_t>(spec_.timeout_s * 1e9)) {
      step(now, true);
      last = now;
    }
  }
}

}  // namespace safedoor
