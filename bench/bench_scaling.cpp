// The runtime's overhead against the size of a deployment, in lockstep, with the sample components
// (components/samples: Counter, Adder). Each case is a deployment file written to /tmp and loaded as
// the deployer loads any other:
//   chain:   a periodic 1 ms Counter and N-1 Adders as its slaves, each reading the previous sum;
//   fan-out: a Counter and 64 Adder slaves, of which N read Counter.count (one connection each),
//            so the number of components stays the same and only the connections change;
//   port:    OutputPort<double>::write with N DATA connections, no components (the write alone).
// The cost per cycle is the wall time of Deployment::step over many cycles; the slopes of the
// fitted lines are the cost per component-cycle and per connection-write.
//   load:    N periodic 1 ms Counters, N = 100 ... 20 000, each in a child process of its own: the wall
//            time of Deployment::load, of configuring and starting them all (apply_auto), of one 1 ms
//            cycle, and the resident memory the deployment added.
//
//   bench_scaling [--cycles N] [--load-sizes N,N,...] [--json FILE]
#include "runtime/deployment.hpp"
#include "runtime/port.hpp"
#include "samples/register.hpp"
#include "bench_options.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

using namespace safedoor;

namespace {

const std::vector<int> kSizes = {1, 2, 4, 8, 16, 32, 64};

std::string component(const std::string& name, const std::string& type, const std::string& activity,
                      const std::vector<std::pair<std::string, std::string>>& ports) {
  std::ostringstream s;
  s << "  <struct name=\"" << name << "\" type=\"" << type << "\">\n" << activity
    << "    <simple name=\"AutoConf\" type=\"boolean\"><value>1</value></simple>\n"
    << "    <simple name=\"AutoStart\" type=\"boolean\"><value>1</value></simple>\n";
  if (!ports.empty()) {
    s << "    <struct name=\"Ports\" type=\"PropertyBag\">\n";
    for (auto& [port, conn] : ports)
      s << "      <simple name=\"" << port << "\" type=\"string\"><value>" << conn << "</value></simple>\n";
    s << "    </struct>\n";
  }
  s << "  </struct>\n";
  return s.str();
}

const char* kPeriodic =
    "    <struct name=\"Activity\" type=\"PeriodicActivity\">\n"
    "      <simple name=\"Period\" type=\"double\"><value>0.001</value></simple>\n    </struct>\n";
const char* kSlave =
    "    <struct name=\"Activity\" type=\"SlaveActivity\">\n"
    "      <simple name=\"Master\" type=\"string\"><value>C</value></simple>\n    </struct>\n";

// Counter C, then `adders` Adder slaves; reads(i) is the connection Adder i reads as `a` ("" none),
// writes(i) the one its `sum` feeds ("" none).
template <typename R, typename W>
std::string deployment_xml(int adders, const std::string& counter_out, R reads, W writes) {
  std::string x = "<?xml version=\"1.0\"?>\n<properties>\n";
  std::vector<std::pair<std::string, std::string>> cp;
  if (!counter_out.empty()) cp.push_back({"count", counter_out});
  x += component("C", "Counter", kPeriodic, cp);
  for (int i = 1; i <= adders; ++i) {
    std::vector<std::pair<std::string, std::string>> p;
    if (!reads(i).empty()) p.push_back({"a", reads(i)});
    if (!writes(i).empty()) p.push_back({"sum", writes(i)});
    x += component("A" + std::to_string(i), "Adder", kSlave, p);
  }
  return x + "</properties>\n";
}

// A loaded, started deployment (the XML goes through a temporary file, as any deployment file does).
std::unique_ptr<Deployment> load(const std::string& xml) {
  char path[] = "/tmp/bench_scaling_XXXXXX.xml";
  const int fd = mkstemps(path, 4);
  if (fd < 0) { std::perror("mkstemps"); std::exit(1); }
  close(fd);
  std::ofstream(path) << xml;
  auto d = Deployment::load(path, {}, RunMode::Lockstep);
  std::remove(path);
  if (Result r = d->apply_auto(); !r.ok) { std::fprintf(stderr, "%s\n", r.message.c_str()); std::exit(1); }
  d->step(0.1);  // warm-up
  return d;
}

// Wall time per 1 ms cycle (ns) over `cycles` cycles.
double ns_per_cycle(Deployment& d, long cycles) {
  const int64_t t0 = monotonic_ns();
  d.step(0.001 * static_cast<double>(cycles));
  return static_cast<double>(monotonic_ns() - t0) / static_cast<double>(cycles);
}

// One output port with n DATA connections, written alone (no components).
struct FanOutPort {
  OutputPort<double> out{"out"};
  std::vector<std::unique_ptr<InputPort<double>>> ins;
  explicit FanOutPort(int n) {
    for (int i = 0; i < n; ++i) {
      ins.push_back(std::make_unique<InputPort<double>>("in" + std::to_string(i)));
      (void)out.connect_to(*ins.back(), ConnPolicy::data());
    }
  }
  double ns_per_write(long writes) {
    double x = 0.0;
    const int64_t t0 = monotonic_ns();
    for (long k = 0; k < writes; ++k) out.write(x += 1.0);
    return static_cast<double>(monotonic_ns() - t0) / static_cast<double>(writes);
  }
};

// Resident memory of this process (VmRSS), MB.
double resident_mb() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::atof(line.c_str() + 6) / 1024.0;
  return 0.0;
}

struct LoadFigures {
  double load_s = 0, configure_start_s = 0, cycle_us = 0, resident_mb = 0;
};

// N periodic Counters, measured in a child process so that each size starts from a clean heap.
LoadFigures measure_load(int n) {
  int fds[2];
  if (pipe(fds) != 0) { std::perror("pipe"); std::exit(1); }
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    std::string x = "<?xml version=\"1.0\"?>\n<properties>\n";
    for (int i = 0; i < n; ++i) x += component("C" + std::to_string(i), "Counter", kPeriodic, {});
    x += "</properties>\n";
    char path[] = "/tmp/bench_scaling_load_XXXXXX.xml";
    const int fd = mkstemps(path, 4);
    if (fd < 0) _exit(1);
    close(fd);
    std::ofstream(path) << x;
    x.clear();
    x.shrink_to_fit();
    LoadFigures f;
    const double rss0 = resident_mb();
    int64_t t0 = monotonic_ns();
    auto d = Deployment::load(path, {}, RunMode::Lockstep);
    f.load_s = static_cast<double>(monotonic_ns() - t0) * 1e-9;
    std::remove(path);
    t0 = monotonic_ns();
    if (!d->apply_auto().ok) _exit(1);
    f.configure_start_s = static_cast<double>(monotonic_ns() - t0) * 1e-9;
    d->step(0.001);  // warm-up
    t0 = monotonic_ns();
    d->step(0.010);
    f.cycle_us = static_cast<double>(monotonic_ns() - t0) * 1e-3 / 10.0;
    f.resident_mb = resident_mb() - rss0;
    if (write(fds[1], &f, sizeof f) != static_cast<ssize_t>(sizeof f)) _exit(1);
    _exit(0);
  }
  close(fds[1]);
  LoadFigures f;
  const bool got = read(fds[0], &f, sizeof f) == static_cast<ssize_t>(sizeof f);
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (!got || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::fprintf(stderr, "bench_scaling: loading %d Counters failed\n", n);
    std::exit(1);
  }
  return f;
}

// Least-squares line y = a + b x.
std::pair<double, double> fit(const std::vector<int>& xs, const std::vector<double>& ys) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(xs.size());
  for (std::size_t i = 0; i < xs.size(); ++i) {
    sx += xs[i]; sy += ys[i]; sxx += double(xs[i]) * xs[i]; sxy += xs[i] * ys[i];
  }
  const double b = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  return {(sy - b * sx) / n, b};
}

template <typename T>
std::string json_array(const std::vector<T>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
  return s + "]";
}

struct Options {
  long cycles = 20000;
  std::string json;
  std::vector<int> load_sizes = {100, 250, 500, 1000, 2500, 5000, 10000, 20000};
};

Options parse_options(int argc, char** argv) {
  Options o;
  const auto sizes = [&](const char* v) {
    o.load_sizes.clear();
    std::stringstream list(v);
    for (std::string item; std::getline(list, item, ',');)
      if (std::atoi(item.c_str()) > 0) o.load_sizes.push_back(std::atoi(item.c_str()));
  };
  if (!bench::parse_options(argc, argv, {{"--cycles", [&](const char* v) { o.cycles = std::atol(v); }},
                                         {"--json", [&](const char* v) { o.json = v; }},
                                         {"--load-sizes", sizes}})) {
    std::fprintf(stderr, "usage: bench_scaling [--cycles N] [--load-sizes N,N,...] [--json FILE]\n");
    std::exit(2);
  }
  if (o.cycles < 1) o.cycles = 1;
  return o;
}

// ns per cycle of each size in kSizes: the chain, the fan-out and the port alone.
struct Cases {
  std::vector<double> chain, fan, port;
};

// Every case is built first, then timed in 5 interleaved rounds, each keeping its fastest: the
// machine's other load drifts, and cases timed minutes apart would measure the drift.
Cases time_cases(long cycles) {
  auto conn = [](int i) { return "s" + std::to_string(i); };
  auto none = [](int) { return std::string(); };
  std::vector<std::unique_ptr<Deployment>> chains, fans;
  std::vector<std::unique_ptr<FanOutPort>> ports;
  for (int n : kSizes) {
    // chain of n components: C -> A1 -> ... -> A(n-1); the last sum feeds nothing.
    chains.push_back(load(deployment_xml(n - 1, n > 1 ? conn(0) : "", [&](int i) { return conn(i - 1); },
                                         [&](int i) { return i < n - 1 ? conn(i) : std::string(); })));
    // fan-out: 64 Adders, the first n read C.count.
    fans.push_back(load(deployment_xml(64, "fan", [&](int i) { return i <= n ? std::string("fan") : std::string(); }, none)));
    ports.push_back(std::make_unique<FanOutPort>(n));
  }
  const std::size_t k = kSizes.size();
  Cases c{std::vector<double>(k, 1e300), std::vector<double>(k, 1e300), std::vector<double>(k, 1e300)};
  for (int round = 0; round < 5; ++round)
    for (std::size_t i = 0; i < k; ++i) {
      c.chain[i] = std::min(c.chain[i], ns_per_cycle(*chains[i], cycles));
      c.fan[i] = std::min(c.fan[i], ns_per_cycle(*fans[i], cycles));
      c.port[i] = std::min(c.port[i], ports[i]->ns_per_write(cycles * 10));
    }
  return c;
}

// Linearity of the chain: the cost per component at 64 against that at 1 (1.0 for a straight line through 0).
double chain_growth(const Cases& c) { return c.chain.back() / kSizes.back() / c.chain.front(); }

void print_cases(const Cases& c, long cycles) {
  std::printf("runtime scaling, lockstep, %ld cycles of 1 ms per case (best of 5 interleaved rounds)\n", cycles);
  std::printf("  %4s %14s %16s %16s %10s\n", "N", "chain ns/cycle", "ns/component", "fan-out ns/cycle", "write ns");
  for (std::size_t i = 0; i < kSizes.size(); ++i)
    std::printf("  %4d %14.0f %16.1f %16.0f %10.1f\n", kSizes[i], c.chain[i], c.chain[i] / kSizes[i], c.fan[i],
                c.port[i]);
  const auto [ca, cb] = fit(kSizes, c.chain);
  const auto [fa, fb] = fit(kSizes, c.fan);
  const auto [pa, pb] = fit(kSizes, c.port);
  std::printf("  per component-cycle     %.1f ns (chain fit: %.0f ns + %.1f ns x N; per component %.0f ns at N = 1, "
              "%.0f ns at N = 64: x %.2f)\n", cb, ca, cb, c.chain.front(), c.chain.back() / kSizes.back(),
              chain_growth(c));
  std::printf("  per connection (fan-out) %.1f ns per reader added (write into its channel + its read); "
              "64 components cost %.0f ns + %.1f ns x readers\n", fb, fa, fb);
  std::printf("  per connection-write    %.1f ns (OutputPort<double>::write: %.1f ns + %.1f ns x connections)\n",
              pb, pa, pb);
}

// The load figures of each N, a column each.
struct Loads {
  std::vector<double> load_s, setup_s, cycle_us, rss_mb;
  // Linearity: the load time and memory per component at the largest N against those at the smallest.
  double load_growth = 0, rss_growth = 0;
};

Loads measure_loads(const std::vector<int>& sizes) {
  std::printf("loading N periodic Counters (Deployment::load, then apply_auto: configure and start), each N in a "
              "fresh process\n");
  std::printf("  %6s %10s %12s %18s %12s %14s %14s\n", "N", "load s", "load us/comp", "configure+start s",
              "cycle us", "resident MB", "KB/component");
  Loads l;
  for (int n : sizes) {
    const LoadFigures f = measure_load(n);
    l.load_s.push_back(f.load_s);
    l.setup_s.push_back(f.configure_start_s);
    l.cycle_us.push_back(f.cycle_us);
    l.rss_mb.push_back(f.resident_mb);
    std::printf("  %6d %10.3f %12.1f %18.3f %12.1f %14.1f %14.2f\n", n, f.load_s, f.load_s * 1e6 / n,
                f.configure_start_s, f.cycle_us, f.resident_mb, f.resident_mb * 1024.0 / n);
    std::fflush(stdout);
  }
  l.load_growth = (l.load_s.back() / sizes.back()) / (l.load_s.front() / sizes.front());
  l.rss_growth = (l.rss_mb.back() / sizes.back()) / (l.rss_mb.front() / sizes.front());
  const auto [la, lb] = fit(sizes, l.load_s);
  const auto [ra, rb] = fit(sizes, l.rss_mb);
  std::printf("  load fit: %.3f s + %.1f us x N; resident memory fit: %.1f MB + %.2f KB x N\n", la, lb * 1e6, ra,
              rb * 1024.0);
  std::printf("  per component from N = %d to %d: load time x %.2f, resident memory x %.2f\n", sizes.front(),
              sizes.back(), l.load_growth, l.rss_growth);
  return l;
}

void write_json(const Options& o, const Cases& c, const Loads& l) {
  const auto [ca, cb] = fit(kSizes, c.chain);
  const auto [fa, fb] = fit(kSizes, c.fan);
  const auto [pa, pb] = fit(kSizes, c.port);
  const auto [la, lb] = fit(o.load_sizes, l.load_s);
  const auto [ra, rb] = fit(o.load_sizes, l.rss_mb);
  std::ofstream f(o.json);
  f << "{\"cycles\": " << o.cycles << ", \"sizes\": [1, 2, 4, 8, 16, 32, 64],\n \"chain_ns\": " << json_array(c.chain)
    << ",\n \"fanout_ns\": " << json_array(c.fan) << ",\n \"write_ns\": " << json_array(c.port)
    << ",\n \"chain_fit\": [" << ca << ", " << cb << "], \"fanout_fit\": [" << fa << ", " << fb
    << "], \"write_fit\": [" << pa << ", " << pb << "], \"chain_growth\": " << chain_growth(c)
    << ",\n \"load_sizes\": " << json_array(o.load_sizes) << ", \"load_s\": " << json_array(l.load_s)
    << ",\n \"configure_start_s\": " << json_array(l.setup_s) << ", \"load_cycle_us\": " << json_array(l.cycle_us)
    << ",\n \"resident_mb\": " << json_array(l.rss_mb) << ", \"load_growth\": " << l.load_growth
    << ", \"resident_growth\": " << l.rss_growth << ",\n \"load_fit\": [" << la << ", " << lb
    << "], \"resident_fit\": [" << ra << ", " << rb << "]}\n";
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse_options(argc, argv);
  samples::register_components();
  const Cases cases = time_cases(o.cycles);
  print_cases(cases, o.cycles);
  const Loads loads = measure_loads(o.load_sizes);
  if (!o.json.empty()) write_json(o, cases, loads);
  return 0;
}
