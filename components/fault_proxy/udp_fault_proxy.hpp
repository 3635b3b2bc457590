// UdpFaultProxy: a bad network between the KRC and the remote, for fault-injection runs (instance
// `FaultProxy` in deployment/door_sim_faults.xml). It takes the remote's place for the KRC and the
// KRC's place for the remote, so neither end changes:
//   - the KRC (LWRSim) sends its measurements to krc_side_port; each is forwarded, from a second,
//     ephemeral socket, to remote_host:remote_port (the FRI component);
//   - the remote answers to the address the measurement came from, that second socket; each answer
//     is forwarded, from krc_side_port, to the address the last measurement came from (the KRC
//     accepts answers only from where it sends, docs/fri-1.0-wire.md "General").
//
// Each datagram, in each direction independently (msr_: measurements KRC -> remote, cmd_: commands
// remote -> KRC), is decided once on arrival, with its own rate per fault, in this order:
//   dropped        never forwarded;
//   corrupted      corrupt_mode "flip": flip_bytes random bytes XORed with a random non-zero byte
//                  (header included, so size and id faults too); "nan": a quiet NaN written over a
//                  random float of the robot data (measurement) or robot command (command), which
//                  the decoders must refuse; "mixed": either, evenly;
//   delayed        held for delay_s plus a uniform [0, delay_jitter_s);
//   reordered      held until the next datagram of its direction has gone out, then sent right
//                  after it (or after max_hold_s if none comes);
//   duplicated     sent twice in a row.
// Faults apply from faults_from_s until faults_until_s (0: no end) on the component's clock
// (the cycle's time: simulated in lockstep, CLOCK_MONOTONIC in real time); outside that window every
// datagram is forwarded at once. Decisions come from std::mt19937_64 seeded with `seed` at configure,
// so a lockstep run with faults is as repeatable as one without.
//
// Event-driven on its two sockets (FileDescriptorActivity; with link "in_process", woken by the
// in-process link's trigger instead) with a Timeout, which is the resolution
// of the delays: a held datagram goes out at the first wake-up at or after its due time. In lockstep
// that is exact to the Timeout; in real time poll() rounds the Timeout to whole milliseconds.
//
// Counters on the output port `stats` (names: operation stat_names). Rates and times may also be
// changed while it runs with the operation set_fault(name, value), executed between two cycles.
//
// The per-cycle path allocates nothing and throws nothing: held datagrams sit in a pre-sized pool
// of slots; when the pool is full a datagram is forwarded at once instead (counted in pool_full).
#pragma once

#include "net/datagram_link.hpp"
#include "runtime/component.hpp"

#include <Eigen/Dense>

#include <array>
#include <cstdint>
#include <memory>
#include <random>
#include <string>

namespace safedoor::faults {

class UdpFaultProxy : public Component {
 public:
  // Per direction, then the shared ones (the order of the `stats` port).
  static constexpr const char* kDirectionStatNames[] = {
      "received", "forwarded", "dropped", "corrupted", "delayed", "reordered", "duplicated",
      "send_failures"};
  static constexpr int kDirectionStats = 8;
  static constexpr const char* kSharedStatNames[] = {"foreign", "unroutable", "pool_full", "oversize"};
  static constexpr int kSharedStats = 4;
  static constexpr int kStatCount = 2 * kDirectionStats + kSharedStats;
  using Stats = Eigen::Matrix<double, kStatCount, 1>;
  enum class Mode : std::uint8_t { Flip, Nan, Mixed };  // corrupt_mode

  explicit UdpFaultProxy(const std::string& name);

  std::uint16_t krc_side_port() const noexcept { return krc_socket_ ? krc_socket_->local_port() : 0; }
  std::uint16_t remote_side_port() const noexcept { return remote_socket_ ? remote_socket_->local_port() : 0; }
  // The component's own copy: read it from its thread or while it is not running.
  const Stats& stats() const noexcept { return stats_; }
  // "msr_received", ..., "cmd_send_failures", "foreign", ...: the names of stats(), in order.
  static Strings stat_names();
  // Changes a fault property (a rate, delay_s, corrupt_mode, ...; not the sockets nor the seed) while
  // it runs; refused, nothing changed, for another name or a value the property refuses.
  Result set_fault(const std::string& name, const Value& value);

 protected:
  Result configureHook() override;
  Result startHook() override;
  void updateHook(const Cycle& cycle) override;
  void cleanupHook() override;

 private:
  enum Direction : int { kToRemote = 0, kToKrc = 1 };
  enum Stat : int { kReceived, kForwarded, kDropped, kCorrupted, kDelayed, kReordered, kDuplicated, kSendFailures };
  enum SharedStat : int { kForeign, kUnroutable, kPoolFull, kOversize };

  struct Rates {
    double drop = 0.0, corrupt = 0.0, delay = 0.0, reorder = 0.0, duplicate = 0.0;
  };
  // Larger than any FRI datagram; a longer one is forwarded cut to this (and counted in oversize),
  // which its receiver refuses on size as it would the whole.
  static constexpr std::size_t kMaxDatagram = 2048;
  // At 1 kHz each way, 128 slots hold 64 ms of traffic: far more than any delay a 1 ms link survives.
  static constexpr int kSlots = 128;
  static constexpr int kMaxDatagramsPerCycle = 64;

  struct Slot {
    enum class Use : std::uint8_t { Free, Delayed, Reordered };
    Use use = Use::Free;
    Direction dir = kToRemote;
    std::uint16_t size = 0;
    double due_s = 0.0;
    std::uint64_t order = 0;  // arrival order: ties of due time go out first come, first served
    std::array<std::uint8_t, kMaxDatagram> bytes{};
  };

  void add_direction_properties(const char* prefix, const char* what, Rates& r);
  void receive_all(Direction dir, double now, bool active) noexcept;
  void decide(Direction dir, std::size_t size, double now) noexcept;
  void corrupt(Direction dir, std::uint8_t* bytes, std::size_t size) noexcept;
  Slot* hold(Direction dir, const std::uint8_t* bytes, std::size_t size, Slot::Use use, double due_s) noexcept;
  void release_due(double now) noexcept;
  void release_reordered(Direction dir) noexcept;
  void forward(Direction dir, const std::uint8_t* bytes, std::size_t size) noexcept;  // send, then the reordered
  void send(Direction dir, const std::uint8_t* bytes, std::size_t size) noexcept;
  bool chance(double rate) noexcept;
  double& stat(Direction dir, Stat s) noexcept { return stats_[dir * kDirectionStats + s]; }
  double& shared(SharedStat s) noexcept { return stats_[2 * kDirectionStats + s]; }

  // Properties.
  std::string link_kind_ = "udp";
  std::string local_host_ = "127.0.0.1";
  int krc_side_port_ = 0;
  std::string remote_host_ = "127.0.0.1";
  int remote_port_ = 49938;
  Rates rates_[2];
  double delay_s_ = 0.002;
  double delay_jitter_s_ = 0.0;
  double max_hold_s_ = 0.05;
  std::string corrupt_mode_ = "mixed";
  int flip_bytes_ = 1;
  double faults_from_s_ = 0.0;
  double faults_until_s_ = 0.0;
  int seed_ = 1;

  // Link.
  // Both of the kind `link` names (datagram_link.hpp), so the proxy sits in a UDP or an in-process loop.
  std::unique_ptr<net::DatagramLink> krc_socket_;     // bound at krc_side_port: measurements in, commands out
  std::unique_ptr<net::DatagramLink> remote_socket_;  // ephemeral: measurements out, commands in
  net::UdpAddress remote_, krc_, from_;
  std::array<std::uint8_t, kMaxDatagram> rx_{};

  std::array<Slot, kSlots> slots_{};
  std::uint64_t arrivals_ = 0;
  Mode mode_ = Mode::Mixed;  // corrupt_mode_, parsed
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> unit_{0.0, 1.0};
  Stats stats_ = Stats::Zero();

  OutputPort<Stats> stats_out_{"stats", "counters since configure, in the order of stat_names()"};
};

}  // namespace safedoor::faults
