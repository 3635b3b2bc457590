// UdpFaultProxy: a bad network between the KRC and the remote, for fault-injection runs (instance
// `FaultProxy` in deployment/door_sim_faults.xml). It takes the remote's place for the KRC and the
// KRC's place for the remote, so neither end changes: measurements arrive on krc_side_port and go on,
// from a second socket, to remote_host:remote_port; answers go back from krc_side_port to where the last
// measurement came from (docs/safety.md, "The fault proxy", has the whole behaviour).
//
// Each datagram, in each direction on its own (msr_: KRC -> remote, cmd_: remote -> KRC), is decided once
// on arrival, with a rate per fault, in this order: dropped, corrupted (corrupt_mode flip, nan or mixed),
// delayed, reordered, duplicated; from faults_from_s until faults_until_s on the cycle's clock, seeded by
// `seed` at configure, so a lockstep run with faults is as repeatable as one without.
//
// Event-driven on its two sockets with a Timeout, the resolution of the delays. Counters on the port
// `stats` (operation stat_names); set_fault(name, value) changes a rate while it runs. The per-cycle path
// allocates nothing and throws nothing: held datagrams sit in a pre-sized pool (full: forwarded at once,
// counted in pool_full).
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
  static constexpr std::size_t kMaxDatagram = net::kMaxDatagramBytes;
  // At 1 kHz each way, 128 slots hold 64 ms of traffic: far more than any delay a 1 ms link survives.
  static constexpr int kSlots = 128;
  static constexpr int kMaxDatagramsPerCycle = net::kMaxDatagramsPerCycle;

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
