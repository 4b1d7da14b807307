// Obstacle layouts no rule was tuned on: random tables with walls from the table's edges and
// free-standing ones, gaps from narrow to wide, L- and U-shaped walls, pockets, dead ends and
// clutter, seeded, for the held-out test of deliveries among obstacles.
#pragma once

#include <cstdint>
#include <string>

#include "engine/scene/scene_def.h"

namespace pushbench {

/// A drawn layout and what it is made of, in words.
struct RandomScene {
  SceneDef scene;
  std::string description;  // "gen2-07: 2.4 x 1.8 m; a wall from the bottom edge, ..."
};

/// Layout `index` of the set drawn from `seed`, draw `attempt` of it (a caller that finds a
/// draw unusable asks for the next attempt): the table 1.8 x 1.3 m (the paper's), 2.4 x 1.8 or
/// 3.0 x 2.0, starts A-F in its left strip (object pose and robot behind it), the goal in its
/// right strip, and between them one to three of: walls from an edge leaving a gap against the
/// other edge (0.45-0.9 m), a wall across with a gap inside (the same widths), free-standing
/// walls, an L of walls, a U round the goal (the goal in a pocket), a U facing the starts (a
/// dead end), boxes of 6-20 cm. Robot, camera, tracking and physics are `base`'s. Named
/// "gen<seed>-<index>"; the same arguments give the same layout. Valid by `validate`; whether a
/// way exists is the caller's question.
RandomScene random_scene(const SceneDef& base, uint64_t seed, int index, int attempt);

}  // namespace pushbench
