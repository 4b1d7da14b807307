#include "engine/core/overlap.h"

// Boost 1.74 rescales coordinates to an integer grid for robustness by default, which costs
// about 1e-8 of the area here; the outlines are metres with no near-degenerate edges, so the
// exact floating-point path is taken.
#define BOOST_GEOMETRY_NO_ROBUSTNESS
#include <algorithm>
#include <boost/geometry/algorithms/area.hpp>
#include <boost/geometry/algorithms/correct.hpp>
#include <boost/geometry/algorithms/intersection.hpp>
#include <boost/geometry/geometries/multi_polygon.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#include <cmath>
#include <stdexcept>

namespace pushbench {

namespace {

namespace bg = boost::geometry;
using BPoint = bg::model::d2::point_xy<double>;
using BPolygon = bg::model::polygon<BPoint>;  // clockwise, closed (Boost's defaults)
using BMulti = bg::model::multi_polygon<BPolygon>;

BPolygon to_boost(const Polygon& poly) {
  BPolygon b;
  for (const Vec2& v : poly) b.outer().emplace_back(v.x, v.y);
  bg::correct(b);  // closes the ring and orients it as the type wants
  return b;
}

}  // namespace

double intersection_area(const Polygon& a, const Polygon& b) {
  if (a.size() < 3 || b.size() < 3) return 0.0;
  BMulti common;
  bg::intersection(to_boost(a), to_boost(b), common);
  return std::max(0.0, bg::area(common));
}

double coverage(const Polygon& footprint, const Pose2& X_WO, const Pose2& goal_WO) {
  const double whole = std::abs(signed_area(footprint));
  if (!(whole > 0.0)) throw std::invalid_argument("coverage: the outline has no area");
  const double c =
      intersection_area(transformed(footprint, X_WO), transformed(footprint, goal_WO)) / whole;
  return std::clamp(c, 0.0, 1.0);
}

}  // namespace pushbench
