// Diagnostics (paper, section 3.2: "internal diagnostics"): a periodic supervisor, 50 ms by default, on a
// thread of its own and never on the 1 ms path. It reads the FRI status, the controller's saturation and
// watchdog, every 1 ms sample of the tool wrench and twist (through buffered connections), every
// component's state and cycle statistics, and publishes a record with a level OK / WARN / ERROR and a
// message naming the worst finding.
#pragma once
#include <Eigen/Dense>

#include "diagnostics/diagnostics_record.hpp"
#include "fri/fri_status.hpp"
#include "runtime/component.hpp"

namespace safedoor::diag {

class Diagnostics : public Component {
 public:
  explicit Diagnostics(const std::string& name);

  // Operations; called between two periods (from the component's thread when it runs).
  std::string finding() const;  // the latest finding, "OK" when all is well
  std::string report() const;   // every component's state and cycle timing, as of the last period
  void reset_peaks();

 protected:
  Result configureHook() override;
  Result startHook() override;
  void updateHook(const Cycle& cycle) override;

 private:
  void raise(Level level, const char* fmt, ...) noexcept __attribute__((format(printf, 3, 4)));
  void check_fri_link() noexcept;
  void check_force_and_speed() noexcept;
  void check_saturation_and_watchdog() noexcept;
  void check_components() noexcept;

  // Safety monitors: above these the record is ERROR (the task layer stops on it).
  double force_limit_n_ = 40.0;
  double speed_limit_mps_ = 0.2;
  double quality_warn_below_ = 2;  // OK

  InputPort<fri::FriStatus> fri_in_{"friStatus", "FRIComponent's status"};
  InputPort<Vector6> wrench_in_{"toolWrench", "tool wrench in E, every 1 ms sample (connect with a circular buffer)"};
  InputPort<Vector6> twist_in_{"toolTwist", "tool twist in E, every 1 ms sample (connect with a circular buffer)"};
  InputPort<int64_t> saturated_in_{"saturatedCycles", "CartesianImpedance's clamped cycles"};
  InputPort<bool> watchdog_in_{"watchdogTripped", "TrajectoryGenerator's watchdog"};
  OutputPort<DiagnosticsRecord> record_out_{"record", "the record of this period (fields: diagnostics_record.hpp)"};
  OutputPort<int64_t> level_out_{"level", "0 OK, 1 WARN, 2 ERROR"};

  DiagnosticsRecord record_;
  Level level_ = Level::Ok;
  char message_[256] = {};
  char report_[4096] = {};
  bool seen_command_mode_ = false;
};

}  // namespace safedoor::diag
