#include "engine/plan/clearance.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pushbench {

namespace plan_detail {

namespace {

/// 0 when the polygons overlap (or touch), else the least distance between their outlines.
/// Two segments that do not cross are as far apart as the nearest of their ends to the other
/// segment, so each polygon's vertices against the other's edges cover every pair. Squared
/// distances and one square root at the end: the validity check runs this per state.
double polygon_distance(const Polygon& p, const Polygon& q) {
  if (contains(q, p[0]) || contains(p, q[0])) return 0.0;
  double best2 = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < p.size(); ++i) {
    const Vec2 a = p[i], b = p[(i + 1) % p.size()];
    for (size_t j = 0; j < q.size(); ++j) {
      const Vec2 c = q[j], d = q[(j + 1) % q.size()];
      const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
      const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
      if (((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0 && d3 != 0 &&
          d4 != 0)
        return 0.0;  // a proper crossing
      best2 = std::min({best2, segment_distance2(c, d, a), segment_distance2(a, b, c)});
    }
  }
  return std::sqrt(best2);
}

struct Box {
  Vec2 lo, hi;  // m
};
Box box_of(const Polygon& p) {
  Box b{p[0], p[0]};
  for (Vec2 v : p) {
    b.lo = {std::min(b.lo.x, v.x), std::min(b.lo.y, v.y)};
    b.hi = {std::max(b.hi.x, v.x), std::max(b.hi.y, v.y)};
  }
  return b;
}
/// A lower bound of the distance between two polygons: that of their bounding boxes (m).
double box_distance(const Box& a, const Box& b) {
  const double dx = std::max({0.0, a.lo.x - b.hi.x, b.lo.x - a.hi.x});
  const double dy = std::max({0.0, a.lo.y - b.hi.y, b.lo.y - a.hi.y});
  return std::hypot(dx, dy);
}

}  // namespace

double clearance_of(const PlanRequest& r, const Polygon& f, double enough, double cap) {
  double best = cap;
  const Box fb = box_of(f);
  for (const Polygon& o : r.obstacles) {
    if (box_distance(fb, box_of(o)) >= best) continue;
    best = std::min(best, polygon_distance(f, o));
    if (best < enough) break;
  }
  return best;
}

double thickness(const Polygon& p) {
  double perimeter = 0.0;
  for (size_t i = 0; i < p.size(); ++i) perimeter += norm(p[(i + 1) % p.size()] - p[i]);
  return perimeter > 0.0 ? 2.0 * std::abs(signed_area(p)) / perimeter : 0.0;
}

double edge_margin(const PlanRequest& r, const Polygon& f) {
  double m = std::numeric_limits<double>::infinity();
  for (Vec2 v : f) m = std::min(m, point_edge_margin(r, v));
  return m;
}

double point_clearance(const PlanRequest& r, Vec2 p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Polygon& o : r.obstacles)
    best = std::min(best, contains(o, p) ? 0.0 : boundary_distance(o, p));
  return best;
}

bool valid_at(const PlanRequest& r, const Pose2& X_WO, double clearance, double edge) {
  const Polygon f = transformed(r.footprint, X_WO);
  if (edge_margin(r, f) < edge) return false;
  return clearance_of(r, f, clearance, clearance) >= clearance;
}

}  // namespace plan_detail

using namespace plan_detail;

double footprint_clearance(const PlanRequest& r, const Pose2& X_WO) {
  return clearance_of(r, transformed(r.footprint, X_WO), 0.0);
}

double point_edge_margin(const PlanRequest& r, Vec2 p) {
  return std::min(0.5 * r.table_size.x - std::abs(p.x), 0.5 * r.table_size.y - std::abs(p.y));
}

double footprint_edge_margin(const PlanRequest& r, const Pose2& X_WO) {
  return edge_margin(r, transformed(r.footprint, X_WO));
}

bool footprint_valid(const PlanRequest& r, const Pose2& X_WO) {
  return valid_at(r, X_WO, r.clearance, r.edge_clearance);
}

}  // namespace pushbench
