// Delivery among obstacles: the planner (engine/plan) finds the object's way, the learned
// strategy pushes it along: sub-goals along the path, each a leg of deliver_learned (coarse, at
// full speed, to the intermediate ones; fine at the last), a corridor about the path that the
// general case's pushes keep to, and a new plan when the object strays from the path, a leg gets
// stuck or the obstacles change (planned.cpp). Whether a goal admits one is admission.h.
#pragma once

#include <algorithm>
#include <functional>
#include <string>
#include <vector>

#include "engine/deliver/admission.h"
#include "engine/deliver/deliver.h"
#include "engine/plan/planner.h"

namespace pushbench {

/// Asked of the way first: room to turn the object anywhere on it (PlanRequest::spin_clearance,
/// m), and where that cannot be had, room to turn it without touching.
inline constexpr double kSpinClearance = 0.06;
inline constexpr double kSpinClearanceTight = 0.01;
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
  // The way the goal was admitted with (admit), from where the object lay: where the
  // delivery's own plans find none, it goes along this one from where the object lies.
  PlanResult admitted_way;
};

/// Delivers to the request's goal along planned ways; every push is reported to `on_push` as a
/// supplemental sample.
DeliveryResult deliver_planned(Rig& rig, KernelRegression& regression,
                               const DeliveryRequest& request, const PlannedInputs& inputs,
                               const std::function<void(const PushSample&)>& on_push = nullptr);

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
