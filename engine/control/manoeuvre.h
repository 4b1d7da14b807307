// Composite moves built from the low-level commands: go to a point, walk the bound-all circle.
#pragma once

#include "engine/control/motion.h"

namespace pushbench {

/// The bound-all circle of paper Fig. 3: centred on the object's marker, radius robot radius +
/// object bounding radius + margin, so that a robot on it never touches the object.
struct BoundAllCircle {
  Vec2 centre;    // W (m)
  double radius;  // m
};

/// Faces `target_W` and drives to it (straight line). Returns the forward result.
MoveResult move_to(Rig& rig, Vec2 target_W);

struct WalkOptions {
  // Step out to the circle as a move of its own (stop, turn, drive, stop), or drive out and
  // along the circle in one motion: straight out while well inside, turning onto the circle as
  // it gets near.
  bool separate_step_out = true;
  // End with a straight move exactly onto the circle's point; off when the caller moves on
  // from there at once (the stance inside the circle).
  bool exact_end = true;
  int direction = 0;  // round the circle: +1 counter-clockwise, -1 clockwise, 0 the shorter way
};

/// From wherever the robot is: back off the object, out to the circle, then along it without
/// stopping (the shorter way round) to the point at angle `target_angle` (rad, in W around the
/// centre). Returns false when a move failed (blocked).
bool walk_bound_all_circle(Rig& rig, const BoundAllCircle& circle, double target_angle,
                           const WalkOptions& options = {});

}  // namespace pushbench
