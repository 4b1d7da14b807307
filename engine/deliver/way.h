// The way a planned delivery follows, as geometry (way.cpp): where the marker projects onto
// it, its heading along it, its sub-goals, the part ahead, the guard's test, the straight way's
// test near the goal.
#pragma once

#include <vector>

#include "engine/plan/planner.h"

namespace pushbench {

/// Distance from `p` to the polyline `path` (m) and the arc length at its nearest point (m).
struct PathProjection {
  double distance = 0.0;
  double along = 0.0;
};
PathProjection project_on_path(const std::vector<Vec2>& path, Vec2 p);

/// The part of `way` ahead of where the marker at `X_WO` projects onto it, starting at `X_WO`:
/// what a delivery goes on along when no new way can be found from where the object was
/// stopped beside an obstacle or the table's edge.
PlanResult way_ahead(const PlanResult& way, const Pose2& X_WO);

/// Points along `path` every `spacing` (m), ending with its last point; the first left out.
std::vector<Vec2> sub_goals(const std::vector<Vec2>& path, double spacing);

/// The way's heading (rad) at arc length `along` (m) of its positions, interpolated between its
/// poses; a turn made on the spot counts at the position where it is made.
double heading_along(const std::vector<Pose2>& way, double along);

inline constexpr double kGuard = 0.02;       // m
inline constexpr double kGuardDrop = 0.003;  // m
// On the last leg to a goal with less than the full clearances, where the footprint is to lie
// kGoalClearance from an obstacle, give or take the success radius's error (m).
inline constexpr double kGuardGoal = 0.005;
inline constexpr double kGuardEdge = 0.05;  // m
// The outline's distance from the table's edge at which a push closing on it stops (m).
inline constexpr double kGuardOutlineEdge = 0.02;

/// True when a push must stop, the object closing on what it may not touch: its outline
/// `clearance` (m) within kGuard of an obstacle and kGuardDrop nearer than `clearance0` when the
/// leg began, or its marker `edge` (m) within kGuardEdge of the table's edge and nearer than
/// `edge0`. On the last leg to a goal beside an obstacle the obstacle's part is `guard`.
bool closing_in(double clearance, double clearance0, double edge, double edge0,
                double guard = kGuard);

/// Near the goal (within kDirectRadius), where the planner finds no way: the straight way, if the
/// object moved along it as it lies would touch nothing. `request` holds the obstacles and the
/// footprint.
bool straight_way_free(const PlanRequest& request, const Pose2& X_WO, Vec2 goal);

inline constexpr double kDirectRadius = 0.20;  // m

}  // namespace pushbench
