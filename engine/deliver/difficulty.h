// How hard a layout is for a delivery, measured on the way the one rule admits (admission.h):
// its length, its turns, its narrowest gap against the object, the goal's depth in a pocket.
#pragma once

#include <string>
#include <vector>

#include "engine/deliver/admission.h"

namespace pushbench {

/// A turn of a way: its heading changes by more than this (rad, 60 degrees) ...
inline constexpr double kSharpTurn = kPi / 3.0;
/// ... within this much of it (m).
inline constexpr double kTurnWithin = 0.4;

/// What a way asks of a delivery.
struct WayDifficulty {
  double length = 0.0;  // m
  int turns = 0;        // turns over kSharpTurn within kTurnWithin of the way
  // The least free width across the way (m): at points every 2 cm, the distance to the nearest
  // obstacle or the table's edge to the left plus that to the right, square to the way.
  double narrowest = 0.0;
};

/// The way's positions measured among `obstacles` on a table of `table_size` (m).
WayDifficulty way_difficulty(const std::vector<Vec2>& way, const std::vector<Polygon>& obstacles,
                             Vec2 table_size);

/// A generated layout's difficulty as its description states it: for the paper object with the
/// largest extent, from start A, on the way the rule admits (`iterations` of the planner);
/// `pocket_depth` (m) the goal's depth in a pocket, 0 for none. "" when the rule refuses it.
std::string layout_difficulty(const SceneDef& scene, const std::vector<ObjectDef>& objects,
                              double pocket_depth, unsigned iterations = kAdmitIterations);

}  // namespace pushbench
