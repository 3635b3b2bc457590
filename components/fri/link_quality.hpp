// What a KRC computes about its remote: answer rate, latency, jitter and misses over the last
// 100 packets, and the FRI quality derived from them (docs/krc-rules.md, "Link statistics").
// The emulator uses it to fill the measurement's interface state and to decide, through
// KrcFriStateMachine, whether commanding is allowed.
//
// A cycle is one measurement sent, with the time its answer is due (`answer_by`: the emulator
// passes the next cycle's deadline, or half a period after a late send, whichever is later, so
// the emulator's own lateness never shortens the remote's time). The answer reflecting its
// sendSeqCount is on time if it was received by then; after that the cycle is a miss (and the
// answer counts in late_answers()). Several cycles may be in flight at once; a cycle joins the
// window when it is answered or when it is found overdue (close_due(), called by every send).
//
// Outputs, over the last 100 decided cycles (friComm.h: "average rating over the last 100 packets"):
//   answer_rate  answered cycles / cycles in the window
//   miss_rate    missed cycles / cycles in the window (= 1 - answer_rate once it has cycles)
//   latency      mean answer delay (t_received - t_sent) of the answered cycles, s
//   jitter       mean absolute deviation of those delays from their mean, s (friComm.h: "avg.
//                jitter"): one answer 0.8 ms late among 99 prompt ones adds 16 us, not 0.8 ms
//   miss_counter misses since construction or reset(), never windowed
//
// Quality (T = sample_time_s, defaults for T = 1 ms). Each criterion gives a level; the quality
// is the lowest of them:
//   answer rate   >= 0.99 PERFECT, >= 0.90 OK, >= 0.80 BAD, below UNACCEPTABLE
//   latency       <= 0.25 T PERFECT, <= 0.5 T OK, otherwise BAD
//   jitter        <= 0.25 T PERFECT, <= 0.5 T OK, otherwise BAD
//   recent misses PERFECT needs no miss in the last 10 cycles
//   warm-up       UNACCEPTABLE until the window holds min_cycles cycles (default: full, 100 ms),
//                 so commanding is never allowed on statistics of a handful of packets.
// friComm.h defines only what the levels allow (UNACCEPTABLE: commanding not allowed; BAD, OK,
// PERFECT: allowed); the numbers are the emulator's. Latency and jitter alone never make a link
// UNACCEPTABLE: only answers that do not come do.
#pragma once

#include "fri/fri_types.hpp"

#include <array>
#include <cstdint>

namespace safedoor::fri {

struct LinkStats {
  int cycles = 0;  // decided cycles in the window, 0..100
  double answer_rate = 0.0;
  double miss_rate = 0.0;
  double latency = 0.0;  // s
  double jitter = 0.0;   // s
  std::uint32_t miss_counter = 0;
  FriQuality quality = FriQuality::Unacceptable;
};

enum class AnswerClass : std::uint8_t {
  OnTime,     // answers a cycle in flight, by its answer_by time
  Late,       // answers a cycle after its answer_by time (a miss)
  Duplicate,  // answers a cycle already answered
  Unknown,    // reflects no sendSeqCount of the window or in flight
};

class LinkQualityMonitor {
 public:
  static constexpr int kWindow = 100;
  static constexpr int kMaxInFlight = 8;  // more unanswered cycles than this: the oldest is a miss

  struct Config {
    double sample_time_s = 0.001;
    int min_cycles = kWindow;
    double perfect_answer_rate = 0.99, ok_answer_rate = 0.90, bad_answer_rate = 0.80;
    double perfect_delay_fraction = 0.25, ok_delay_fraction = 0.5;  // of T, latency and jitter
    int perfect_clean_cycles = 10;
  };

  LinkQualityMonitor() noexcept : LinkQualityMonitor(Config{}) {}
  explicit LinkQualityMonitor(const Config& config) noexcept : config_(config) {}

  // A measurement went out at t_sent_s; its answer is due by answer_by_s. Closes the cycles
  // overdue at t_sent_s first. Without answer_by_s: one period after the send.
  void on_measurement_sent(std::uint16_t seq, double t_sent_s, double answer_by_s) noexcept;
  void on_measurement_sent(std::uint16_t seq, double t_sent_s) noexcept {
    on_measurement_sent(seq, t_sent_s, t_sent_s + config_.sample_time_s);
  }
  // Cycles whose answer was due by now_s and has not come become misses.
  void close_due(double now_s) noexcept;
  AnswerClass on_command_received(std::uint16_t refl_seq, double t_received_s) noexcept;

  // Computed once per change of the window (the emulator asks three times a cycle).
  LinkStats stats() const noexcept;
  FriQuality quality() const noexcept { return stats().quality; }
  // Fills answer_rate, latency, jitter, miss_rate, miss_counter and quality.
  void write_to(InterfaceState& intf) const noexcept;

  std::uint32_t miss_counter() const noexcept { return miss_counter_; }
  std::uint64_t late_answers() const noexcept { return late_; }
  std::uint64_t duplicate_answers() const noexcept { return duplicate_; }
  std::uint64_t unknown_answers() const noexcept { return unknown_; }
  int in_flight() const noexcept { return flight_count_; }
  const Config& config() const noexcept { return config_; }

  void reset() noexcept;

 private:
  struct Slot {
    std::uint16_t seq = 0;
    bool answered = false;
    double delay_s = 0.0;
  };
  struct Flight {
    std::uint16_t seq = 0;
    double sent_s = 0.0, answer_by_s = 0.0;
  };

  void push(const Slot& slot) noexcept;  // every change of the statistics goes through here
  LinkStats compute_stats() const noexcept;
  void land(int k) noexcept;  // removes in-flight entry k, keeping the order of the rest
  FriQuality grade(const LinkStats& s, bool recent_miss) const noexcept;

  Config config_;
  std::array<Slot, kWindow> ring_{};
  int head_ = 0;   // next slot to write
  int count_ = 0;  // slots in use
  std::array<Flight, kMaxInFlight> flight_{};  // oldest first
  int flight_count_ = 0;
  std::uint32_t miss_counter_ = 0;
  std::uint64_t late_ = 0, duplicate_ = 0, unknown_ = 0;
  mutable LinkStats stats_{};
  mutable bool stats_valid_ = false;
};

}  // namespace safedoor::fri
