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
#include "engine/deliver/way.h"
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

}  // namespace pushbench
