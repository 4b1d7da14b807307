// Delivery among obstacles (issue 15): the planner (engine/plan) finds the object's way, the
// learned strategy pushes it along: sub-goals along the path, each a leg of deliver_learned
// (coarse, at full speed, to the intermediate ones; fine at the last), a corridor about the path
// that the general case's pushes keep to, and a new plan when the object strays from the path,
// a leg gets stuck or the obstacles change.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "engine/deliver/deliver.h"

namespace pushbench {

struct PlannedParams {
  DeliveryParams delivery;  // each leg's; time_limit is the whole delivery's
  // The footprint's least distance to an obstacle on the planned way: the robot's diameter and
  // a margin, so that the robot can get round the object there.
  double clearance = 0.12;      // m
  double start_ramp = 0.5;      // m of clearance per m travelled from a start nearer than that
  double spacing = 0.10;        // m between sub-goals along the path
  double coarse_radius = 0.04;  // m: an intermediate sub-goal counts as reached this near
  // No way found this near the goal: the straight way, where the object would touch nothing.
  double direct_radius = 0.20;  // m; 0 = never
  double corridor = 0.10;       // m: the object has strayed when its marker is farther off the path
  double keep_inside = 0.6;     // fraction of the corridor the candidate pushes aim to stay within
  double keep_clear = 0.5;      // and the fraction of the clearance they aim to keep to obstacles
  // Asked of the way first (PlanRequest::spin_clearance), and dropped where it cannot be had.
  double spin_clearance = 0.06;  // m; 0 = never
  // Asked next where that cannot be had: the object turns anywhere on the way without touching,
  // if not with the robot's room all round (the L-shape's and irregular-corner's circles about
  // their markers fit the scenes' gaps only so; docs/RESULTS.md, "Among obstacles").
  double spin_clearance_tight = 0.01;  // m; 0 = never
  // A push stops, and the way is planned again, when the object's outline comes nearer an
  // obstacle than this and nearer than it was when the leg began (less `guard_drop`): a push
  // that would press it against the obstacle ends before, and the new way leads it off.
  double guard = 0.02;        // m; 0 = off
  double guard_drop = 0.003;  // m
  // Likewise when the marker comes nearer the table's edge than this (the object is lost over
  // the edge once the marker is past it; at a goal near the edge the outline may overhang).
  double guard_edge = 0.05;     // m; 0 = off
  int max_plans = 40;           // plans in one delivery before it gives up as stuck
  unsigned iterations = 20000;  // planner iterations per query (PlanRequest)
  int goal_headings = 16;
  // Each intermediate sub-goal asks for the way's heading this far past it (a soft goal: the
  // leg is judged on position; the queries ask for the rotation). Without it the follower
  // steered the position only and reached a gap with whatever heading it had. < 0: off.
  double heading_lookahead = 0.0;  // m
  double heading_window = 0.3;     // m: how far ahead a tight place makes a leg steer for it
  double tight_clear = 0.5;        // a place is tight where some heading leaves less than this
                                   // fraction of the clearances
  uint32_t seed = 1;  // the planner's; each query's seed is drawn from it and the query's number
};

/// Delivers to `goal_W` along planned ways. `footprint` is the object's outline in its marker
/// frame (m), which the planner needs and the strategy never sees. `obstacles` gives the
/// obstacles as the delivery knows them now (empty function: the scene's); a change in them
/// makes a new plan.
DeliveryResult deliver_planned(Rig& rig, KernelRegression& regression, Vec2 goal_W,
                               const PlannedParams& params, const Polygon& footprint,
                               const std::function<std::vector<Polygon>()>& obstacles = nullptr,
                               const std::function<void(const PushSample&)>& on_push = nullptr);

/// Why `object` cannot be delivered among the scene's obstacles from `start` to `goal`, or "":
/// its outline overlaps an obstacle at the start, or (with `clearance` > 0) it has no room at the
/// goal at any of 16 headings with that clearance. Names the scene and the point.
std::string fit_problem(const SceneDef& scene, const ObjectDef& object, const StartPose& start,
                        Vec2 goal, double clearance);

/// Distance from `p` to the polyline `path` (m) and the arc length at its nearest point (m).
struct PathProjection {
  double distance = 0.0;
  double along = 0.0;
};
PathProjection project_on_path(const std::vector<Vec2>& path, Vec2 p);

/// Points along `path` every `spacing` (m), ending with its last point; the first left out.
std::vector<Vec2> sub_goals(const std::vector<Vec2>& path, double spacing);

/// The way's heading (rad) at arc length `along` (m) of its positions, interpolated between its
/// poses; a turn made on the spot counts at the position where it is made.
double heading_along(const std::vector<Pose2>& way, double along);

}  // namespace pushbench
