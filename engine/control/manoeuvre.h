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

/// From wherever the robot is: back off the object, step out to the circle, then drive along it
/// without stopping (the shorter way round) to the point at angle `target_angle` (rad, in W around
/// the centre), finishing with a short straight move. Returns false when a move failed (blocked).
bool walk_bound_all_circle(Rig& rig, const BoundAllCircle& circle, double target_angle);

}  // namespace pushbench
