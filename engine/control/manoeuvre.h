// Composite moves built from the low-level commands: go to a point, walk the bound-all circle.
#pragma once

#include <vector>

#include "engine/control/motion.h"

namespace pushbench {

/// The bound-all circle of paper Fig. 3: centred on the object's marker, radius robot radius +
/// object bounding radius + margin, so that a robot on it never touches the object.
struct BoundAllCircle {
  Vec2 centre;    // W (m)
  double radius;  // m
};

// The robot's centre keeps this far inside the table's edge (m), at its stances, at the end of
// its pushes and on its walks: the judge's rule (the centre on the table) with a little to spare.
inline constexpr double kOnTable = 0.01;

// How much further inside the edge a walk round the circle aims (m): its steering's error
// (up to 1.3 cm where the edge meets the circle) is kept within kOnTable.
inline constexpr double kWalkSpare = 0.01;

/// The distance (m) from the circle's centre at `angle` (rad, in W) to the point the walk goes
/// through: the circle's own radius, or less where the circle leaves the table, so that the
/// robot's centre keeps kOnTable + kWalkSpare inside the edge; never less than the robot's
/// radius.
double walk_radius(const Rig& rig, const BoundAllCircle& circle, double angle);

/// Faces `target_W` and drives to it (straight line). Returns the forward result.
MoveResult move_to(Rig& rig, Vec2 target_W);

/// Drives through `points` (m, W) in order, from the first (where the robot is): on through each
/// without stopping (turning on the spot where the way turns sharply), and exactly onto the last
/// with move_to (as the walk round the circle's last move in). Returns false when a part before
/// the last took too long (blocked).
bool drive_through(Rig& rig, const std::vector<Vec2>& points);

struct WalkOptions {
  // Step out to the circle as a move of its own (stop, turn, drive, stop), or drive out and
  // along the circle in one motion: straight out while well inside, turning onto the circle as
  // it gets near.
  bool separate_step_out = true;
  // End with a straight move exactly onto the circle's point; off when the caller moves on
  // from there at once (the stance inside the circle).
  bool exact_end = true;
  int direction = 0;  // round the circle: +1 counter-clockwise, -1 clockwise, 0 the shorter way
  // Where the circle leaves the table, walk along the edge instead (walk_radius); off where the
  // caller has checked the arc on the table already (among obstacles).
  bool keep_to_table = true;
};

/// From wherever the robot is: back off the object, out to the circle, then along it without
/// stopping (the shorter way round) to the point at angle `target_angle` (rad, in W around the
/// centre). Where the circle leaves the table the walk keeps to the table (walk_radius, unless
/// `keep_to_table` is off), along its edge, inside the circle. Returns false when a move failed
/// (blocked).
bool walk_bound_all_circle(Rig& rig, const BoundAllCircle& circle, double target_angle,
                           const WalkOptions& options = {});

}  // namespace pushbench
