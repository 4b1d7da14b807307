// The engine's pace: ticks at `speed` simulated s per wall s on a clock, each due one step after
// the last; a tick that starts more than a step late is a missed deadline, and the schedule
// catches up from there instead of racing through the backlog.
#pragma once

#include "engine/core/clock.h"

namespace pushbench {

class Pacer {
 public:
  explicit Pacer(const MonotonicClock& clock) : clock_(clock) {}
  /// Starts the schedule afresh at the next tick (a new rig, a new speed).
  void restart() { anchored_ = false; }
  /// When the tick about to run is due (clock s), for a control period of `period` simulated s
  /// at `speed`; counts it when it starts late.
  double next_due(double period, double speed);
  long misses() const { return misses_; }
  double max_lateness() const { return max_late_; }  // s
  const MonotonicClock& clock() const { return clock_; }

 private:
  const MonotonicClock& clock_;
  bool anchored_ = false;
  double due_ = 0.0;  // clock s
  long misses_ = 0;
  double max_late_ = 0.0;  // s
};

}  // namespace pushbench
