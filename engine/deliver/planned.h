// Delivery among obstacles: the planner (engine/plan) finds the object's way, the learned
// strategy pushes it along: sub-goals along the path, each a leg of deliver_learned (coarse, at
// full speed, to the intermediate ones; fine at the last), a corridor about the path that the
// general case's pushes keep to, and a new plan when the object strays from the path, a leg gets
// stuck or the obstacles change (planned.cpp). And what decides whether a goal admits such a
// delivery: room, a way, a layout's starts, in words (admission.cpp).
#pragma once

#include <algorithm>
#include <functional>
#include <string>
#include <vector>

#include "engine/deliver/deliver.h"
#include "engine/plan/planner.h"

namespace pushbench {

/// The footprint's least distance to an obstacle on a planned way (m): the robot's diameter and
/// a margin, so that the robot can get round the object there.
inline constexpr double kPlanClearance = 0.12;
/// The footprint's least distance to an obstacle and to the table's edge at a goal beside them
/// (m): the edge guard's, so that an object may be delivered beside a wall, a box or the edge;
/// the way keeps kPlanClearance elsewhere (PlanRequest::goal_clearance).
inline constexpr double kGoalClearance = 0.02;
/// Asked of the way first: room to turn the object anywhere on it (PlanRequest::spin_clearance,
/// m), and where that cannot be had, room to turn it without touching.
inline constexpr double kSpinClearance = 0.06;
inline constexpr double kSpinClearanceTight = 0.01;
/// m of clearance per m travelled, from a start nearer an obstacle than the clearance.
inline constexpr double kStartRamp = 0.5;

/// The planner a planned delivery asks for its ways: plan_object_path, or a caller's wrapper of
/// it (one that times each query, say).
using PlanFunction = std::function<PlanResult(const PlanRequest&)>;

/// What a planned delivery is given beyond its request.
struct PlannedInputs {
  Polygon footprint;  // the object's outline in its marker frame (m): the planner's, never the
                      // strategy's
  uint32_t seed = 1;  // the planner's; each query's is drawn from it and the query's number
  // The obstacles as the delivery knows them now (empty: the scene's); a change makes a new plan.
  std::function<std::vector<Polygon>()> obstacles;
  PlanFunction planner;  // empty: plan_object_path
};

/// Delivers to the request's goal along planned ways; every push is reported to `on_push` as a
/// supplemental sample.
DeliveryResult deliver_planned(Rig& rig, KernelRegression& regression,
                               const DeliveryRequest& request, const PlannedInputs& inputs,
                               const std::function<void(const PushSample&)>& on_push = nullptr);

/// Why `object` cannot be delivered among the scene's obstacles from `start` to `goal`, or "":
/// its outline overlaps an obstacle at the start, or (with `clearance` > 0) it has no room at the
/// goal at any of 16 headings with that clearance. Names the scene and the point.
std::string fit_problem(const SceneDef& scene, const ObjectDef& object, const StartPose& start,
                        Vec2 goal, double clearance);
/// The goal's part of it: why `goal` leaves `object` no room at any of 16 headings with
/// `clearance` (m) to every obstacle and to the table's edge (the planner's edge margin where
/// that is less), or "".
std::string goal_room_problem(const SceneDef& scene, const ObjectDef& object, Vec2 goal,
                              double clearance);

/// Where on the table a planned delivery of `object` may be sent: cells of `step` (m) from the
/// table's bottom-left corner, row by row upwards, '1' where the cell's centre leaves the
/// object room with kGoalClearance (goal_room_problem), '0' where not. Empty without obstacles.
struct GoalRoom {
  double step = 0.0;  // m
  int columns = 0;    // along x
  int rows = 0;       // along y
  std::string cells;  // rows x columns of '0' / '1'
};
GoalRoom goal_room(const SceneDef& scene, const ObjectDef& object, double step = 0.05);

/// The default time limit among obstacles for a way of `way_length` (m): Fig. 10's 480 s for its
/// 0.8 m, pro rata, never less than 480 s.
inline double way_time_limit(double way_length) {
  return std::max(480.0, 480.0 / 0.8 * way_length);
}

/// The request a planned delivery asks its ways with, before the spin clearance, the budget and
/// the seed: from `start` (the marker's pose X_WO) to `goal`, the footprint kept the delivery's
/// clearance from `obstacles`, that clearance ramped from a start nearer than it.
PlanRequest way_request(Vec2 table_size, const std::vector<Polygon>& obstacles,
                        const Polygon& footprint, const Pose2& start, Vec2 goal);

/// The way a planned delivery would take from `start` to `goal` with a generous budget
/// (`iterations` of the planner, the delivery's clearance and start ramp, no spin clearance):
/// what decides whether a layout admits a delivery at all. `seed` is the planner's.
PlanResult admissible_way(const SceneDef& scene, const ObjectDef& object, const StartPose& start,
                          Vec2 goal, unsigned iterations, uint32_t seed);
/// The same from the object's marker pose `X_WO` where it lies (m, rad).
PlanResult admissible_way(const SceneDef& scene, const ObjectDef& object, const Pose2& X_WO,
                          Vec2 goal, unsigned iterations, uint32_t seed);
/// The planner's budget for the way that admits a delivery and sets its time limit (iterations).
inline constexpr unsigned kAdmitIterations = 100000;
/// Why no planned delivery can take `object` from `from` to `goal` (W, m), in an operator's
/// words, for a `way` not found: the planner's reason and what to do about it.
std::string no_way_words(const PlanResult& way, const std::string& object, Vec2 from, Vec2 goal);

/// Why `scene` admits no delivery of some of `objects` from its named starts to its goal, or "":
/// a robot start within the trials' perturbation (1 cm) of an obstacle or of an object, an
/// object or the goal without room, or no admissible way in `iterations`. Names the start, the
/// object and the planner's reason.
std::string layout_problem(const SceneDef& scene, const std::vector<ObjectDef>& objects,
                           unsigned iterations);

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
