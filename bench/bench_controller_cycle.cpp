// Per-cycle cost of the controller side of the 1 ms loop, with the real components wired by
// deployment/lwr_controller.xml: FRIComponent receives a measurement datagram over loopback UDP,
// decodes and publishes it, runs its slaves TrajectoryGenerator (6)-(9) and CartesianImpedance
// (10)-(14), encodes and sends the command. The bench plays the KRC: it sends a measurement (command
// mode, JNT_IMP, a moving arm), waits until it is readable, times the FRI activity's cycle, and checks
// the answer. Heap allocations inside the timed cycles are counted by the tests' heap counter
// (test/components/heap_counter.hpp: malloc interposed, where operator new and Eigen both end up).
//
//   bench_controller_cycle [--cycles N] [--root DIR] [--json FILE]
#include "controllers/cartesian_types.hpp"
#include "fri/fri_codec.hpp"
#include "fri/fri_component.hpp"
#include "heap_counter.hpp"
#include "kinematics/lwr_kinematics.hpp"
#include "net/udp_socket.hpp"
#include "register_all.hpp"
#include "runtime/activity.hpp"
#include "runtime/deployment.hpp"
#include "runtime/source_tree.hpp"
#include "bench_options.hpp"

#include <poll.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

using namespace safedoor;

namespace {

double now_us() { return static_cast<double>(monotonic_ns()) * 1e-3; }

double percentile(const std::vector<double>& sorted, double p) {
  const std::size_t i = static_cast<std::size_t>(std::ceil(p * static_cast<double>(sorted.size())));
  return sorted[std::min(sorted.size() - 1, i == 0 ? 0 : i - 1)];
}

// Median cost of fn() in µs over n calls, timed in batches of 100 (the clock costs ~25 ns).
template <typename F>
double median_us(int n, F fn) {
  std::vector<double> t;
  for (int i = 0; i < n / 100 + 1; ++i) {
    const double t0 = now_us();
    for (int k = 0; k < 100; ++k) fn();
    t.push_back((now_us() - t0) / 100.0);
  }
  std::sort(t.begin(), t.end());
  return percentile(t, 0.5);
}

[[noreturn]] void die(const std::string& why) {
  std::fprintf(stderr, "bench_controller_cycle: %s\n", why.c_str());
  std::exit(1);
}

// The command line.
struct Options {
  long cycles = 100000;
  std::string root;
  std::string json;
};

Options parse_options(int argc, char** argv) {
  Options o;
  o.root = source_path("");
  if (!bench::parse_options(argc, argv, {{"--cycles", [&](const char* v) { o.cycles = std::atol(v); }},
                                         {"--root", [&](const char* v) { o.root = v; }},
                                         {"--json", [&](const char* v) { o.json = v; }}}))
    die("usage: bench_controller_cycle [--cycles N] [--root DIR] [--json FILE]");
  if (o.cycles < 10) die("--cycles must be at least 10");
  return o;
}

// lwr_controller.xml, started, with the components the bench drives and times.
struct Controller {
  std::unique_ptr<Deployment> deployment;
  fri::FRIComponent* fri = nullptr;
  Component* tg = nullptr;
  Component* ci = nullptr;
};

Controller load_controller(const std::string& root) {
  setenv("SAFEDOOR_SOURCE_DIR", root.c_str(), 1);  // CartesianImpedance's default urdf_path
  register_all_components();
  Controller c;
  try {
    c.deployment = Deployment::load(root + "/deployment/lwr_controller.xml", {{"FRI.local_port", "0"}},
                                    RunMode::Lockstep);
  } catch (const DeploymentError& e) {
    die(e.what());
  }
  if (Result r = c.deployment->apply_auto(); !r.ok) die(r.message);
  c.fri = dynamic_cast<fri::FRIComponent*>(c.deployment->find("FRI"));
  c.tg = c.deployment->find("TrajectoryGenerator");
  c.ci = c.deployment->find("CartesianImpedance");
  if (!c.fri || !c.tg || !c.ci) die("lwr_controller.xml lacks FRI, TrajectoryGenerator or CartesianImpedance");
  return c;
}

// The KRC's measurements: a moving arm in command mode, JNT_IMP, 1000 poses along a joint-space sine,
// with its flange frame and Jacobian from the URDF, as the emulator sends them.
std::vector<fri::FriMeasurement> moving_arm(const std::string& root) {
  kinematics::LwrKinematics kin(root + "/models/lwr4plus.urdf", "flange");
  fri::FriMeasurement msr;
  msr.intf.state = fri::FriState::Command;
  msr.intf.quality = fri::FriQuality::Perfect;
  msr.intf.desired_msr_sample_time = msr.intf.desired_cmd_sample_time = 0.001;
  msr.intf.answer_rate = 1.0;
  msr.robot.control = fri::ControlScheme::JntImp;
  msr.robot.power = 0x7f;
  JointVector q0;
  q0 << 0.2, 0.6, -0.3, -1.4, 0.4, 0.8, -0.5;
  std::vector<fri::FriMeasurement> samples(1000, msr);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    auto& s = samples[k];
    s.msr_jnt_pos = q0 + JointVector::Constant(0.05 * std::sin(2.0 * M_PI * k / samples.size()));
    s.cmd_jnt_pos = s.msr_jnt_pos;
    s.msr_cart_pos = kin.forward(s.msr_jnt_pos).matrix().topRows<3>();
    s.jacobian = kin.jacobian(s.msr_jnt_pos);
    s.gravity = kin.gravity_torque(s.msr_jnt_pos);
    s.est_ext_tcp_ft << 0.0, 0.0, -3.0, 0.0, 0.0, 0.0;
  }
  return samples;
}

// The task layer's command, written every 10 cycles outside the timed part (the host may allocate).
HostMatrix task_command() {
  control::CartesianCommand c;
  c.stiffness << 4000, 4000, 4000, 200, 200, 200;
  c.damping << 80, 80, 80, 5, 5, 5;
  c.velocity[2] = 0.01;
  return HostCodec<control::CartesianCommand>::to_host(c);
}

// What the timed cycles gave: their times (sorted), the heap allocations in them, the answers checked.
struct Loop {
  long warmup = 0, total = 0;
  std::vector<double> t_us;
  long allocations = 0, right_answers = 0, commanding = 0;
  fri::FriCommand last_answer;
};

// The bench as the KRC: one measurement sent, awaited, the FRI activity's cycle timed, its answer checked.
Loop run_cycles(Controller& c, std::vector<fri::FriMeasurement>& samples, long cycles) {
  net::UdpSocket krc;
  krc.bind("127.0.0.1", 0);
  const net::UdpAddress to = net::UdpAddress::resolve("127.0.0.1", c.fri->bound_port());
  const HostMatrix command = task_command();
  Activity* act = c.fri->activity();
  const int fri_fd = c.fri->event_fds().at(0);
  Loop l;
  l.warmup = std::min(1000L, cycles / 10);
  l.total = l.warmup + cycles;
  l.t_us.reserve(static_cast<std::size_t>(cycles));
  fri::MeasurementBytes tx{};
  std::array<std::uint8_t, 2048> rx{};
  int64_t sim_ns = 0;
  for (long i = 0; i < l.total; ++i, sim_ns += 1000000) {
    if (i % 10 == 0)
      if (Result r = c.tg->port("command")->host_write(command); !r) die(r.message);
    fri::FriMeasurement& m = samples[static_cast<std::size_t>(i) % samples.size()];
    m.send_seq_count = static_cast<std::uint16_t>(i + 1);
    m.intf.timestamp = static_cast<double>(sim_ns) * 1e-9;
    fri::encode_measurement(m, tx);
    if (!krc.send_to(to, tx)) die("send failed");
    pollfd p{fri_fd, POLLIN, 0};
    if (::poll(&p, 1, 1000) != 1) die("the measurement did not arrive");
    heap::begin();
    const double t0 = now_us();
    act->step(sim_ns);
    const double t1 = now_us();
    l.allocations += heap::end();
    if (i >= l.warmup) l.t_us.push_back(t1 - t0);
    net::UdpAddress from;
    pollfd a{krc.fd(), POLLIN, 0};
    if (::poll(&a, 1, 1000) != 1) die("no answer");
    const ssize_t n = krc.receive(rx, from);
    fri::FriCommand& answer = l.last_answer;
    if (n > 0 && fri::decode_command(rx.data(), static_cast<std::size_t>(n), answer) == fri::DecodeStatus::Ok &&
        answer.refl_seq_count == m.send_seq_count) {
      ++l.right_answers;
      if (answer.cmd_flags & fri::kFlagJntTrq) ++l.commanding;
    }
  }
  std::sort(l.t_us.begin(), l.t_us.end());
  return l;
}

// The codec alone, and the slaves' own means (their activities time them).
struct Parts {
  double decode_us = 0, encode_us = 0, tg_us = 0, ci_us = 0;
};

Parts time_parts(const Controller& c, const fri::FriMeasurement& sample, const fri::FriCommand& answer) {
  fri::FriMeasurement out;
  fri::MeasurementBytes tx{};
  fri::CommandBytes cmd_bytes{};
  fri::encode_measurement(sample, tx);
  Parts parts;
  parts.decode_us = median_us(20000, [&] { fri::decode_measurement(tx.data(), tx.size(), out); });
  parts.encode_us = median_us(20000, [&] { fri::encode_command(answer, cmd_bytes); });
  parts.tg_us = c.tg->activity()->stats().mean_s * 1e6;
  parts.ci_us = c.ci->activity()->stats().mean_s * 1e6;
  return parts;
}

void report(const Options& o, const Loop& l, const Parts& parts) {
  const double med = percentile(l.t_us, 0.5), p99 = percentile(l.t_us, 0.99), p999 = percentile(l.t_us, 0.999);
  const double mx = l.t_us.back();
  std::printf("controller cycle: FRIComponent + slaves TrajectoryGenerator, CartesianImpedance "
              "(deployment/lwr_controller.xml), measurements over loopback UDP\n");
  std::printf("  cycles timed        %ld (after %ld warm-up), answered correctly %ld of %ld, commanding %ld\n",
              o.cycles, l.warmup, l.right_answers, l.total, l.commanding);
  std::printf("  cycle time          median %.2f us  p99 %.2f us  p99.9 %.2f us  max %.2f us"
              "   (targets: median <= 5, p99.9 <= 25)\n", med, p99, p999, mx);
  std::printf("  parts (median/mean) decode %.2f us, TrajectoryGenerator %.2f us, CartesianImpedance %.2f us, "
              "encode %.2f us; the rest (recv, send, publish, ports) %.2f us\n", parts.decode_us, parts.tg_us,
              parts.ci_us, parts.encode_us, med - parts.decode_us - parts.tg_us - parts.ci_us - parts.encode_us);
  std::printf("  heap allocations    %ld in %ld cycles (%.3f per cycle)%s\n", l.allocations, l.total,
              static_cast<double>(l.allocations) / l.total, heap::kAvailable ? "" : " (not counted: AddressSanitizer)");
  if (o.json.empty()) return;
  if (FILE* f = std::fopen(o.json.c_str(), "w")) {
    std::fprintf(f,
                 "{\"cycles\": %ld, \"median_us\": %.3f, \"p99_us\": %.3f, \"p999_us\": %.3f, \"max_us\": %.3f,\n"
                 " \"decode_us\": %.3f, \"encode_us\": %.3f, \"trajectory_generator_us\": %.3f,\n"
                 " \"cartesian_impedance_us\": %.3f, \"allocations\": %ld,\n"
                 " \"right_answers\": %ld, \"commanding\": %ld, \"total_cycles\": %ld}\n",
                 o.cycles, med, p99, p999, mx, parts.decode_us, parts.encode_us, parts.tg_us, parts.ci_us,
                 l.allocations, l.right_answers, l.commanding, l.total);
    std::fclose(f);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse_options(argc, argv);
  Controller c = load_controller(o.root);
  std::vector<fri::FriMeasurement> samples = moving_arm(o.root);
  // The counter sees allocations at all (under AddressSanitizer, which owns malloc, it cannot).
  if (heap::kAvailable && !heap::self_check()) die("the heap counter does not work");
  const Loop l = run_cycles(c, samples, o.cycles);
  report(o, l, time_parts(c, samples[0], l.last_answer));
  c.deployment->stop();
  c.deployment->cleanup();
  return l.right_answers == l.total ? 0 : 1;
}
