// Obstacle layouts no rule was tuned on: random tables with walls from the table's edges and
// free-standing ones, gaps from narrow to wide, L- and U-shaped walls, pockets, dead ends and
// clutter, seeded, for the held-out test of deliveries among obstacles.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/scene/scene_def.h"

namespace pushbench {

/// A drawn layout and what it is made of, in words.
struct RandomScene {
  SceneDef scene;
  std::string description;  // "gen2-07: 2.4 x 1.8 m; a wall from the bottom edge, ..."
  // How deep the goal lies in a pocket: the marker's distance from the pocket's opening (m); 0
  // where it is in none.
  double pocket_depth = 0.0;
};

/// The families of generated layouts: the mixed one, and those built to be hard.
enum class LayoutFamily {
  kMixed,   // random_scene: one to three elements of every kind
  kSnake,   // walls from alternating edges: the way snakes between them
  kPocket,  // the goal deep in a U whose opening faces away from the starts
  kBeside,  // the goal beside a wall, in the inner corner of an L, or in a table's corner
  kDeadEnd  // dead ends on the straight way: U's open towards the starts
};
/// "mixed", "snake", "pocket", "beside", "dead-end".
const char* family_name(LayoutFamily f);
/// The family named `name`, or none.
std::optional<LayoutFamily> parse_family(const std::string& name);
/// Every family, in the order above.
std::vector<LayoutFamily> layout_families();
/// Layout names are the family's prefix, the seed and the index: "gen2-07" for the mixed family
/// (as before there were others), "snake2-07", "pocket2-07", "beside2-07", "deadend2-07".
std::string layout_name(LayoutFamily f, uint64_t seed, int index);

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

/// Layout `index` of family `f` drawn from `seed`, draw `attempt` (the mixed family is
/// random_scene). The hard families, on tables of 1.8 x 1.3 to 3.0 x 2.0 m, starts A-F in the
/// left strip as the mixed one's:
/// - snake: two to four walls from alternating edges, each leaving a gap of 0.45-0.6 m against
///   the other edge, 0.5-0.65 m apart; the goal in the last strip on the side of the last wall,
///   so that the way turns back after each gap;
/// - pocket: a U 0.6-0.85 m wide inside whose opening faces away from the starts (towards the
///   far edge, or a side), the goal 0.3-0.55 m deep in it, and maybe a free wall on the way;
/// - beside: the goal 12-20 cm from a free wall's face, in the inner corner of an L of walls, or
///   in a corner of the table, with one or two other elements on the way;
/// - dead-end: one or two U's 0.5-0.8 m wide open towards the starts on the straight way, and
///   maybe a wall from an edge.
/// Valid by `validate`; whether every start admits a way is the caller's question.
RandomScene random_scene(const SceneDef& base, LayoutFamily f, uint64_t seed, int index,
                         int attempt);

}  // namespace pushbench
