// One push as the paper's robot makes it: spin, then forward; the sample from settled poses.
#pragma once

#include "engine/control/motion.h"
#include "engine/strategy/sample.h"

namespace pushbench {

struct PushResult {
  PushSample sample;    // in the object frame at the start of the push
  SettledPoses before;  // tracked, averaged while still
  SettledPoses after;
  MoveResult spin;
  MoveResult forward;
  bool object_moved = false;  // the marker moved by more than epsilon
};

/// Spins by `spin_angle` (rad), moves forward by `distance` (m), settles and measures. `stop_if`,
/// asked every tick of the forward motion, ends it early.
PushResult execute_push(Rig& rig, double spin_angle, double distance, double epsilon = 0.002,
                        const std::function<bool()>& stop_if = nullptr);

/// The paper's reset_robot(): face the object's marker and creep forward until the object
/// moves by `epsilon` (m). Gives up after `max_travel` (m). Returns true on contact.
bool approach_object(Rig& rig, double epsilon = 0.002, double max_travel = 0.8);

}  // namespace pushbench
