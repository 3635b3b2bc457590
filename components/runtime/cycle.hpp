// The cycle a component's hooks run in, passed to updateHook and errorHook (after ros2_control's
// update(time, period)): by the component's activity, or, for a slave, by its master.
#pragma once

namespace safedoor {

struct Cycle {
  // Simulated in lockstep, CLOCK_MONOTONIC in real time. Seconds.
  double time_s = 0.0;
  // Time since the previous cycle, seconds: a periodic activity's scheduled step (its period; a
  // multiple of it after skipped deadlines), an event-driven one's time since its last wake-up (0 on
  // the first cycle after a start), a slave's what its master says.
  double period_s = 0.0;
  // An event-driven activity woke by its timeout, not by data.
  bool timed_out = false;
};

}  // namespace safedoor
