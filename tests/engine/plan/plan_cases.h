// The planner's hand-made cases, shared by its tests and its benchmark: one place that says
// what each case is (1.8 x 1.3 m table, 2 cm clearance to obstacles and to the table's edge).
#pragma once

#include <vector>

#include "engine/plan/planner.h"

namespace pushbench::plan_cases {

inline Polygon rect(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

/// A wall across the table at x = 0 (2 cm thick) with one gap of `gap` centred on y = 0.
inline std::vector<Polygon> wall_with_gap(double gap) {
  return {rect(-0.01, -0.65, 0.01, -0.5 * gap), rect(-0.01, 0.5 * gap, 0.01, 0.65)};
}

inline PlanRequest request(Polygon footprint, Pose2 start, Vec2 goal,
                           std::vector<Polygon> obstacles) {
  PlanRequest r;
  r.footprint = std::move(footprint);
  r.start = start;
  r.goal = goal;
  r.obstacles = std::move(obstacles);
  r.clearance = 0.02;
  r.edge_clearance = 0.02;
  return r;
}

/// A 10 cm box across an empty table.
inline PlanRequest free_table() {
  return request(rect(-0.05, -0.05, 0.05, 0.05), {{-0.5, -0.3}, 0.0}, {0.5, 0.3}, {});
}
/// The same box, a 30 cm box in its straight way.
inline PlanRequest detour() {
  return request(rect(-0.05, -0.05, 0.05, 0.05), {{-0.5, 0.0}, 0.0}, {0.5, 0.0},
                 {rect(-0.15, -0.15, 0.15, 0.15)});
}
/// A 12 cm square and a 14 cm gap: it needs 12 + 2 x 2 cm at any heading.
inline PlanRequest gap_too_narrow() {
  return request(rect(-0.06, -0.06, 0.06, 0.06), {{-0.5, 0.0}, 0.0}, {0.5, 0.0},
                 wall_with_gap(0.14));
}
/// A 30 x 6 cm bar started across the 14 cm gap: it fits only turned along x.
inline PlanRequest gap_passable_turned() {
  return request(rect(-0.15, -0.03, 0.15, 0.03), {{-0.5, 0.0}, 0.5 * kPi}, {0.5, 0.0},
                 wall_with_gap(0.14));
}
/// A 6 cm box and a 4 mm wall from y = -0.45 to the table's edge: round its open end.
inline PlanRequest thin_wall() {
  return request(rect(-0.03, -0.03, 0.03, 0.03), {{-0.3, 0.0}, 0.0}, {0.3, 0.0},
                 {rect(-0.002, -0.45, 0.002, 0.65)});
}

}  // namespace pushbench::plan_cases
