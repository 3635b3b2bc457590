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

}  // namespace

int main(int argc, char** argv) {
  long cycles = 100000;
  const char* env_root = std::getenv("SAFEDOOR_SOURCE_DIR");
  std::string root = env_root && *env_root ? env_root : SAFEDOOR_SOURCE_DIR;
  std::string json;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--cycles" && i + 1 < argc) cycles = std::atol(argv[++i]);
    else if (a == "--root" && i + 1 < argc) root = argv[++i];
    else if (a == "--json" && i + 1 < argc) json = argv[++i];
    else die("usage: bench_controller_cycle [--cycles N] [--root DIR] [--json FILE]");
  }
  if (cycles < 10) die("--cycles must be at least 10");
  setenv("SAFEDOOR_SOURCE_DIR", root.c_str(), 1);  // CartesianImpedance's default urdf_path
  register_all_components();

  std::unique_ptr<Deployment> d;
  try {
    d = Deployment::load(root + "/deployment/lwr_controller.xml", {{"FRI.local_port", "0"}}, RunMode::Lockstep);
  } catch (const DeploymentError& e) {
    die(e.what());
  }
  if (Result r = d->apply_auto(); !r.ok) die(r.message);
  auto* fri_c = dynamic_cast<fri::FRIComponent*>(d->find("FRI"));
  Component* tg = d->find("TrajectoryGenerator");
  Component* ci = d->find("CartesianImpedance");
  if (!fri_c || !tg || !ci) die("lwr_controller.xml lacks FRI, TrajectoryGenerator or CartesianImpedance");
  Activity* act = fri_c->activity();
  const int fri_fd = fri_c->event_fds().at(0);

  // The KRC: a moving arm in command mode, JNT_IMP, 1000 poses along a joint-space sine, with its
  // flange frame and Jacobian from the URDF, as the emulator sends them.
  net::UdpSocket krc;
  krc.bind("127.0.0.1", 0);
  const net::UdpAddress to = net::UdpAddress::resolve("127.0.0.1", fri_c->bound_port());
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

  // The task layer's command, written every 10 cycles outside the timed part (the host may allocate).
  control::CartesianCommand c;
  c.stiffness << 4000, 4000, 4000, 200, 200, 200;
  c.damping << 80, 80, 80, 5, 5, 5;
  c.velocity[2] = 0.01;
  const HostMatrix command = HostCodec<control::CartesianCommand>::to_host(c);

  // The counter sees allocations at all (under AddressSanitizer, which owns malloc, it cannot).
  if (heap::kAvailable && !heap::self_check()) die("the heap counter does not work");
  long allocations = 0;

  const long warmup = std::min(1000L, cycles / 10);
  std::vector<double> t_us;
  t_us.reserve(static_cast<std::size_t>(cycles));
  fri::MeasurementBytes tx{};
  std::array<std::uint8_t, 2048> rx{};
  fri::FriCommand answer;
  long right_answers = 0, commanding = 0;
  int64_t sim_ns = 0;
  for (long i = 0; i < warmup + cycles; ++i) {
    if (i % 10 == 0)
      if (Result r = tg->port("command")->host_write(command); !r) die(r.message);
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
    allocations += heap::end();

    if (i >= warmup) t_us.push_back(t1 - t0);
    net::UdpAddress from;
    pollfd a{krc.fd(), POLLIN, 0};
    if (::poll(&a, 1, 1000) != 1) die("no answer");
    const ssize_t n = krc.receive(rx, from);
    if (n > 0 && fri::decode_command(rx.data(), static_cast<std::size_t>(n), answer) == fri::DecodeStatus::Ok &&
        answer.refl_seq_count == m.send_seq_count) {
      ++right_answers;
      if (answer.cmd_flags & fri::kFlagJntTrq) ++commanding;
    }
    sim_ns += 1000000;
  }

  // The codec alone, and the slaves' own means (their activities time them).
  fri::FriMeasurement out;
  fri::CommandBytes cmd_bytes{};
  fri::encode_measurement(samples[0], tx);
  const double decode_us = median_us(20000, [&] { fri::decode_measurement(tx.data(), tx.size(), out); });
  const double encode_us = median_us(20000, [&] { fri::encode_command(answer, cmd_bytes); });
  const double tg_us = tg->activity()->stats().mean_s * 1e6;
  const double ci_us = ci->activity()->stats().mean_s * 1e6;

  std::sort(t_us.begin(), t_us.end());
  const double med = percentile(t_us, 0.5), p99 = percentile(t_us, 0.99), p999 = percentile(t_us, 0.999);
  const double mx = t_us.back();
  const long total = warmup + cycles;
  std::printf("controller cycle: FRIComponent + slaves TrajectoryGenerator, CartesianImpedance "
              "(deployment/lwr_controller.xml), measurements over loopback UDP\n");
  std::printf("  cycles timed        %ld (after %ld warm-up), answered correctly %ld of %ld, commanding %ld\n",
              cycles, warmup, right_answers, total, commanding);
  std::printf("  cycle time          median %.2f us  p99 %.2f us  p99.9 %.2f us  max %.2f us"
              "   (targets: median <= 5, p99.9 <= 25)\n", med, p99, p999, mx);
  std::printf("  parts (median/mean) decode %.2f us, TrajectoryGenerator %.2f us, CartesianImpedance %.2f us, "
              "encode %.2f us; the rest (recv, send, publish, ports) %.2f us\n",
              decode_us, tg_us, ci_us, encode_us, med - decode_us - tg_us - ci_us - encode_us);
  std::printf("  heap allocations    %ld in %ld cycles (%.3f per cycle)%s\n", allocations, total,
              static_cast<double>(allocations) / total, heap::kAvailable ? "" : " (not counted: AddressSanitizer)");
  if (!json.empty()) {
    if (FILE* f = std::fopen(json.c_str(), "w")) {
      std::fprintf(f,
                   "{\"cycles\": %ld, \"median_us\": %.3f, \"p99_us\": %.3f, \"p999_us\": %.3f, \"max_us\": %.3f,\n"
                   " \"decode_us\": %.3f, \"encode_us\": %.3f, \"trajectory_generator_us\": %.3f,\n"
                   " \"cartesian_impedance_us\": %.3f, \"allocations\": %ld,\n"
                   " \"right_answers\": %ld, \"commanding\": %ld, \"total_cycles\": %ld}\n",
                   cycles, med, p99, p999, mx, decode_us, encode_us, tg_us, ci_us, allocations, right_answers,
                   commanding, total);
      std::fclose(f);
    }
  }
  d->stop();
  d->cleanup();
  return right_answers == total ? 0 : 1;
}
