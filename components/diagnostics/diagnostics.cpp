#include "diagnostics/diagnostics.hpp"

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>

#include "runtime/activity.hpp"
#include "runtime/factory.hpp"

namespace safedoor::diag {

Diagnostics::Diagnostics(const std::string& name) : Component(name) {
  add_property("force_limit_n", force_limit_n_, "ERROR when the tool force exceeds this", "N").range(0.1, 1000);
  add_property("speed_limit_mps", speed_limit_mps_, "ERROR when the tool speed exceeds this", "m/s").range(0.001, 10);
  add_property("quality_warn_below", quality_warn_below_, "WARN when FRI quality is below (0..3; 2 = OK)").range(0, 3);
  add_port(fri_in_);
  add_port(wrench_in_);
  add_port(twist_in_);
  add_port(saturated_in_);
  add_port(watchdog_in_);
  add_port(record_out_);
  add_port(level_out_);
  add_operation("message", &Diagnostics::finding, this,
                "the latest finding, e.g. 'WARN: FRI quality BAD'; 'OK' when all is well");
  add_operation("report", &Diagnostics::report, this,
                "every component's state and cycle timing, one line each, as of the last period");
  add_operation("reset_peaks", &Diagnostics::reset_peaks, this,
                "start the peak and minimum trackers again (a new phase of a run: its own peaks)");
}

std::string Diagnostics::finding() const { return message_; }

std::string Diagnostics::report() const { return report_; }

void Diagnostics::reset_peaks() {
  // As at start: the first sample after the reset sets each tracker (a pull's F_z > 0, a push's < 0).
  record_.peak_force_z_n = -INFINITY;
  record_.min_force_z_n = INFINITY;
  record_.peak_force_n = record_.peak_speed_z_mps = record_.peak_speed_mps = 0;
  record_.min_quality = fri::FriQuality::Perfect;
}

Result Diagnostics::configureHook() {
  if (activity() && activity()->kind() != ActivityKind::Periodic)
    return Result::failure("Diagnostics needs a PeriodicActivity (50 ms is usual), not a " +
                           std::string(to_string(activity()->kind())));
  return Result::success();
}

Result Diagnostics::startHook() {
  record_ = DiagnosticsRecord{};
  record_.min_quality = fri::FriQuality::Perfect;
  record_.peak_force_z_n = -INFINITY;
  record_.min_force_z_n = INFINITY;
  seen_command_mode_ = false;
  std::snprintf(message_, sizeof message_, "OK");
  return Result::success();
}

void Diagnostics::raise(Level level, const char* fmt, ...) noexcept {
  // The first finding of the worst level of this period is the message (a later one of the same
  // level, such as an overrun, does not hide it).
  if (level < level_ || (level == level_ && level_ != Level::Ok)) return;
  level_ = level;
  char text[200];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(text, sizeof text, fmt, args);
  va_end(args);
  std::snprintf(message_, sizeof message_, "%s: %s", to_string(level), text);
}

void Diagnostics::check_components() noexcept {
  int in_error = 0;
  uint64_t overruns = 0;
  std::size_t used = 0;
  report_[0] = '\0';
  for (const Component* c : peers()) {
    if (c == this) continue;
    TaskState s = c->state();
    ActivityStats st = c->activity() ? c->activity()->stats() : ActivityStats{};
    overruns += st.overruns;
    if (used < sizeof report_)
      used += static_cast<std::size_t>(std::snprintf(
          report_ + used, sizeof report_ - used, "%s (%s): %s, %llu cycles, mean %.1f us, max %.1f us, %llu overruns\n",
          c->name().c_str(), c->type().c_str(), to_string(s), static_cast<unsigned long long>(st.cycles),
          st.mean_s * 1e6, st.max_s * 1e6, static_cast<unsigned long long>(st.overruns)));
    if (s == TaskState::RunTimeError || s == TaskState::Exception) {
      ++in_error;
      // message() copies into a std::string: acceptable here, 20 times a second, off the 1 ms path.
      raise(Level::Error, "%s is in %s: %s", c->name().c_str(), to_string(s), c->message().c_str());
    }
  }
  if (overruns > record_.overruns)
    raise(Level::Warn, "activities overran their periods (%llu in all)", static_cast<unsigned long long>(overruns));
  record_.components_in_error = in_error;
  record_.overruns = overruns;
}

void Diagnostics::updateHook(const Cycle&) {
  level_ = Level::Ok;
  std::snprintf(message_, sizeof message_, "OK");
  check_fri_link();
  check_force_and_speed();
  check_saturation_and_watchdog();
  check_components();
  record_.level = level_;
  record_out_.write(record_);
  level_out_.write(static_cast<int64_t>(level_));
}

// The FRI link: the KRC leaving command mode, a poor quality, datagrams from a foreign host.
void Diagnostics::check_fri_link() noexcept {
  fri::FriStatus fri;
  if (fri_in_.read(fri) == FlowStatus::NoData) return;
  record_.fri_state = fri.state;
  record_.fri_quality = fri.quality;
  record_.link = fri.link;
  record_.rejected_packets = fri.rejected;
  if (fri.state == fri::FriState::Command) seen_command_mode_ = true;
  if (seen_command_mode_) record_.min_quality = std::min(record_.min_quality, record_.fri_quality);
  if (seen_command_mode_ && fri.state != fri::FriState::Command)
    raise(Level::Error, "the KRC left command mode (FRI quality %s)", fri::to_string(fri.quality));
  else if (static_cast<double>(record_.fri_quality) < quality_warn_below_)
    raise(Level::Warn, "FRI quality %s (answer rate %.2f, %u misses)", fri::to_string(fri.quality),
          fri.link.answer_rate, fri.link.miss_counter);
  if (fri.foreign > 0) {
    const std::uint32_t h = fri.foreign_host;
    raise(Level::Warn, "FRI ignored %llu datagrams from %u.%u.%u.%u:%u, not the KRC the link is locked to",
          static_cast<unsigned long long>(fri.foreign), (h >> 24) & 0xffu, (h >> 16) & 0xffu, (h >> 8) & 0xffu,
          h & 0xffu, static_cast<unsigned>(fri.foreign_port));
  }
}

// Every 1 ms wrench and twist since the last update: the peaks, and the safety limits on them.
void Diagnostics::check_force_and_speed() noexcept {
  Vector6 w, v;
  while (wrench_in_.read(w) == FlowStatus::NewData) {
    record_.force_z_n = w(2);
    record_.peak_force_z_n = std::max(record_.peak_force_z_n, w(2));
    record_.min_force_z_n = std::min(record_.min_force_z_n, w(2));  // a push's peak is -min F_z
    record_.peak_force_n = std::max(record_.peak_force_n, w.head<3>().norm());
    record_.wrench_samples += 1;
  }
  while (twist_in_.read(v) == FlowStatus::NewData) {
    record_.speed_z_mps = v(2);
    record_.peak_speed_z_mps = std::max(record_.peak_speed_z_mps, std::abs(v(2)));
    record_.peak_speed_mps = std::max(record_.peak_speed_mps, v.head<3>().norm());
  }
  if (record_.peak_force_n > force_limit_n_)
    raise(Level::Error, "tool force %.1f N above the safety limit %.1f N", record_.peak_force_n, force_limit_n_);
  if (record_.peak_speed_mps > speed_limit_mps_)
    raise(Level::Error, "tool speed %.3f m/s above the safety limit %.3f m/s", record_.peak_speed_mps, speed_limit_mps_);
}

// The controller's clamped-torque count and the task watchdog.
void Diagnostics::check_saturation_and_watchdog() noexcept {
  int64_t sat = 0;
  if (saturated_in_.read(sat) != FlowStatus::NoData) {
    if (sat > record_.saturated_cycles)
      raise(Level::Warn, "joint torques clamped to the LWR4+ limits (%lld cycles)", static_cast<long long>(sat));
    record_.saturated_cycles = sat;
  }
  bool wd = false;
  if (watchdog_in_.read(wd) != FlowStatus::NoData) {
    record_.watchdog_tripped = wd;
    if (wd) raise(Level::Warn, "no task command within the watchdog time: velocity zeroed");
  }
}

void register_components() {
  ComponentFactory::instance().add<Diagnostics>(
      "Diagnostics", "periodic supervisor: FRI link, component states and timing, saturation, force and speed monitors");
}

}  // namespace safedoor::diag
