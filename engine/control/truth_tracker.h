// Simulation truth delivered like a camera would: Gaussian pose noise and a fixed latency.
#pragma once

#include <deque>

#include "engine/core/rng.h"
#include "engine/scene/scene_def.h"
#include "engine/sim/world.h"
#include "engine/tracking/tracker.h"

namespace pushbench {

class TruthTracker : public Tracker {
 public:
  TruthTracker(const World& world, const TrackingDef& def, Vec2 goal, Rng rng);
  TrackedState update(double now) override;
  void set_goal(Vec2 p_WG) override { goal_ = p_WG; }

 private:
  struct Truth {
    double time;  // s
    Pose2 X_WR, X_WO;
  };
  const World& world_;
  TrackingDef def_;
  Vec2 goal_;
  Rng rng_;
  std::deque<Truth> history_;  // newest at the back, trimmed to the latency window
};

}  // namespace pushbench
