#include "fri/link_quality.hpp"

#include <algorithm>

namespace safedoor::fri {

void LinkQualityMonitor::on_measurement_sent(std::uint16_t seq, double t_sent_s) noexcept {
  // Sending the next measurement closes the previous cycle: unanswered by now means missed.
  if (in_flight_ && !in_flight_answered_) {
    push(Slot{in_flight_seq_, false, 0.0});
    ++miss_counter_;
  }
  in_flight_ = true;
  in_flight_answered_ = false;
  in_flight_seq_ = seq;
  in_flight_sent_s_ = t_sent_s;
}

AnswerClass LinkQualityMonitor::on_command_received(std::uint16_t refl_seq,
                                                    double t_received_s) noexcept {
  if (in_flight_ && refl_seq == in_flight_seq_) {
    if (in_flight_answered_) {
      ++duplicate_;
      return AnswerClass::Duplicate;
    }
    in_flight_answered_ = true;
    push(Slot{refl_seq, true, std::max(0.0, t_received_s - in_flight_sent_s_)});
    return AnswerClass::OnTime;
  }
  // Newest first: with 100 slots and u16 counters a sequence number is unique in the window.
  for (int k = 1; k <= count_; ++k) {
    const Slot& s = ring_[(head_ - k + kWindow) % kWindow];
    if (s.seq != refl_seq) continue;
    if (s.answered) {
      ++duplicate_;
      return AnswerClass::Duplicate;
    }
    ++late_;
    return AnswerClass::Late;
  }
  ++unknown_;
  return AnswerClass::Unknown;
}

LinkStats LinkQualityMonitor::stats() const noexcept {
  LinkStats s;
  s.cycles = count_;
  s.miss_counter = miss_counter_;
  int answered = 0;
  double sum = 0.0, lo = 0.0, hi = 0.0;
  bool recent_miss = false;
  for (int k = 1; k <= count_; ++k) {
    const Slot& slot = ring_[(head_ - k + kWindow) % kWindow];
    if (!slot.answered) {
      recent_miss = recent_miss || k <= config_.perfect_clean_cycles;
      continue;
    }
    lo = answered == 0 ? slot.delay_s : std::min(lo, slot.delay_s);
    hi = answered == 0 ? slot.delay_s : std::max(hi, slot.delay_s);
    sum += slot.delay_s;
    ++answered;
  }
  if (count_ > 0) {
    s.answer_rate = static_cast<double>(answered) / count_;
    s.miss_rate = static_cast<double>(count_ - answered) / count_;
  }
  if (answered > 0) {
    s.latency = sum / answered;
    s.jitter = hi - lo;
  }
  s.quality = grade(s, recent_miss);
  return s;
}

FriQuality LinkQualityMonitor::grade(const LinkStats& s, bool recent_miss) const noexcept {
  const Config& c = config_;
  if (s.cycles < std::max(1, c.min_cycles)) return FriQuality::Unacceptable;

  FriQuality by_rate = FriQuality::Unacceptable;
  if (s.answer_rate >= c.perfect_answer_rate && !recent_miss)
    by_rate = FriQuality::Perfect;
  else if (s.answer_rate >= c.ok_answer_rate)
    by_rate = FriQuality::Ok;
  else if (s.answer_rate >= c.bad_answer_rate)
    by_rate = FriQuality::Bad;

  const auto by_delay = [&](double d) {
    if (d <= c.perfect_delay_fraction * c.sample_time_s) return FriQuality::Perfect;
    if (d <= c.ok_delay_fraction * c.sample_time_s) return FriQuality::Ok;
    return FriQuality::Bad;
  };
  return std::min({by_rate, by_delay(s.latency), by_delay(s.jitter)});
}

void LinkQualityMonitor::write_to(InterfaceState& intf) const noexcept {
  const LinkStats s = stats();
  intf.answer_rate = s.answer_rate;
  intf.latency = s.latency;
  intf.jitter = s.jitter;
  intf.miss_rate = s.miss_rate;
  intf.miss_counter = s.miss_counter;
  intf.quality = s.quality;
}

void LinkQualityMonitor::reset() noexcept { *this = LinkQualityMonitor(config_); }

void LinkQualityMonitor::push(const Slot& slot) noexcept {
  ring_[head_] = slot;
  head_ = (head_ + 1) % kWindow;
  count_ = std::min(count_ + 1, kWindow);
}

}  // namespace safedoor::fri
