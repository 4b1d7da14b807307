// Re-positioning among obstacles: the bound-all circle walk of paper Fig. 3, kept off the
// obstacles. Where a wall cuts the circle the stance is approached from inside it; where the arc
// is blocked both ways round, the robot's own way is planned (OMPL, engine/plan).
#pragma once

#include "engine/control/manoeuvre.h"

namespace pushbench {

struct RepositionStats {
  int planned = 0;  // walks that needed a planned way (the arc was blocked both ways)
};

/// From wherever the robot is, to the stance `stance_W` inside `circle` (m), the way the robot
/// knows is free: the scene's obstacles, and the object as the disk of `circle` less
/// `circle_margin`, or as `outline_W` (m) where that is given. Where the outline is given, the
/// way is round it: out of its hull grown by the robot's radius and margin, the shortest way
/// round that, and in (the circle bounds the object at every heading and so lies well clear of
/// most of it; the job's activity then shows no bound-all circle). Without the outline, on a table
/// without obstacles, this is the walk round the circle and a straight move in. Returns false when
/// no way was found or a move failed.
bool reposition(Rig& rig, const BoundAllCircle& circle, Vec2 stance_W, double circle_margin,
                const WalkOptions& walk, RepositionStats* stats = nullptr,
                const Polygon& outline_W = {});

/// True when the robot could stand at `stance_W` (m): its centre kOnTable inside the table's
/// edge, clear of every obstacle.
bool stance_free(const Rig& rig, Vec2 stance_W);

}  // namespace pushbench
