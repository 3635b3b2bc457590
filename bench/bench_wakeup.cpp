// The platform's own real-time floor, without any of the stack (a small cyclictest): one thread,
// SCHED_FIFO at the FRI activities' priority when granted, sleeping to absolute 1 ms deadlines on
// CLOCK_MONOTONIC as PeriodicActivity does, recording how late each wake-up is. A 1 kHz FRI link
// cannot be steadier than this machine lets a thread wake.
//
//   bench_wakeup [--seconds S] [--priority P] [--json FILE]
#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace {

int64_t now_ns() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

double pct(const std::vector<double>& v, double p) {
  return v[std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size()))) - 1)];
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 10.0;
  int priority = 90;
  std::string json;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seconds" && i + 1 < argc) seconds = std::atof(argv[++i]);
    else if (a == "--priority" && i + 1 < argc) priority = std::atoi(argv[++i]);
    else if (a == "--json" && i + 1 < argc) json = argv[++i];
    else { std::fprintf(stderr, "usage: bench_wakeup [--seconds S] [--priority P] [--json FILE]\n"); return 2; }
  }
  sched_param sp{};
  sp.sched_priority = priority;
  const bool fifo = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0;
  const long cycles = std::max(1L, std::lround(seconds * 1000.0));
  std::vector<double> late_us;
  late_us.reserve(static_cast<std::size_t>(cycles));
  int64_t next = now_ns() + 1000000;
  for (long k = 0; k < cycles; ++k) {
    timespec ts{static_cast<time_t>(next / 1000000000LL), static_cast<long>(next % 1000000000LL)};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {}
    late_us.push_back(static_cast<double>(now_ns() - next) * 1e-3);
    next += 1000000;
  }
  const long over_100 = std::count_if(late_us.begin(), late_us.end(), [](double v) { return v > 100.0; });
  const long over_500 = std::count_if(late_us.begin(), late_us.end(), [](double v) { return v > 500.0; });
  std::sort(late_us.begin(), late_us.end());
  std::printf("wake-up latency, %ld absolute 1 ms sleeps, %s: median %.1f us, p99 %.1f us, p99.9 %.1f us, max %.0f us; "
              "%ld later than 100 us, %ld later than 500 us\n",
              cycles, fifo ? ("SCHED_FIFO " + std::to_string(priority)).c_str() : "SCHED_OTHER (FIFO refused)",
              pct(late_us, 0.5), pct(late_us, 0.99), pct(late_us, 0.999), late_us.back(), over_100, over_500);
  if (!json.empty()) {
    std::ofstream f(json);
    f << "{\"cycles\": " << cycles << ", \"fifo\": " << (fifo ? "true" : "false") << ", \"median_us\": "
      << pct(late_us, 0.5) << ", \"p99_us\": " << pct(late_us, 0.99) << ", \"p999_us\": " << pct(late_us, 0.999)
      << ", \"max_us\": " << late_us.back() << ", \"over_100us\": " << over_100 << ", \"over_500us\": " << over_500
      << "}\n";
  }
  return 0;
}
