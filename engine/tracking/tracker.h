// What the controller sees: poses at the camera rate, possibly late, noisy or stale.
// TruthTracker (simulation truth + noise + latency) and the camera tracker implement it.
#pragma once

#include "engine/core/geometry.h"

namespace pushbench {

/// One tracking report. Poses are those last seen; the fresh flags say whether this report
/// carries a new observation of each marker.
struct TrackedState {
  double time = 0.0;  // when the observed frame was taken (s)
  Pose2 X_WR;         // robot centre and heading
  Pose2 X_WO;         // object marker frame
  Vec2 p_WG;          // goal marker position (m)
  bool robot_fresh = false;
  bool object_fresh = false;
  bool goal_fresh = false;
};

class Tracker {
 public:
  virtual ~Tracker() = default;
  /// Called once per control tick with the current simulated (or wall) time (s).
  virtual TrackedState update(double now) = 0;
  /// Moves the goal marker (simulation: the operator placed a new goal).
  virtual void set_goal(Vec2 p_WG) = 0;
  /// Detections refused so far (weak decodes, duplicates, jumps); 0 for trackers that refuse none.
  virtual long rejections() const { return 0; }
};

}  // namespace pushbench
