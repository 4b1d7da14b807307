// Inside the plan module: the geometry the validity checks measure (no OMPL), shared by the
// object's planner (object_planner.cpp) and the public checks (clearance.cpp).
#pragma once

#include <limits>

#include "engine/plan/planner.h"

namespace pushbench::plan_detail {

/// About the thickness of a polygon (m): twice its area over its perimeter (a w x h rectangle
/// gives wh/(w+h), near w for a thin wall).
double thickness(const Polygon& p);

/// Least distance from a posed footprint to the obstacles, up to `cap` (an obstacle whose
/// bounding box is `cap` away is not measured), stopping early once it is below `enough` (the
/// validity check needs only to know that).
double clearance_of(const PlanRequest& r, const Polygon& f, double enough,
                    double cap = std::numeric_limits<double>::infinity());
/// Least distance from the posed footprint to the table's edge (m), negative where it overhangs.
double edge_margin(const PlanRequest& r, const Polygon& f);
/// Distance from `p` to the nearest obstacle (m; 0 inside one).
double point_clearance(const PlanRequest& r, Vec2 p);
/// The footprint at `X_WO` keeps `edge` from the table's edge and `clearance` from the obstacles.
bool valid_at(const PlanRequest& r, const Pose2& X_WO, double clearance, double edge);

}  // namespace pushbench::plan_detail
