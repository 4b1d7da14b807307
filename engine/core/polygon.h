// Simple-polygon helpers: area, centroid, orientation, self-intersection, containment.
#pragma once

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/geometry.h"

namespace pushbench {

using Polygon = std::vector<Vec2>;  // vertices in order (m)

/// Signed area (m^2): positive when counter-clockwise.
double signed_area(const Polygon& poly);
/// Area centroid (m); the polygon must have non-zero area.
Vec2 centroid(const Polygon& poly);
/// True when no two non-adjacent edges touch or cross and no edge has zero length.
bool is_simple(const Polygon& poly);
/// Index pair of the first two edges found crossing, if any (edges i..i+1).
std::optional<std::pair<int, int>> first_crossing(const Polygon& poly);
/// True when every interior angle is at most 180 degrees (CCW polygon).
bool is_convex(const Polygon& poly);
/// Point-in-polygon by crossing number; points on the boundary count as inside.
bool contains(const Polygon& poly, Vec2 q);
/// Distance from q to the nearest point of the boundary (m).
double boundary_distance(const Polygon& poly, Vec2 q);
/// The point of the segment a-b nearest to q (m). Inline, with the squared distance below: the
/// planner's validity checks call them in their inner loops.
inline Vec2 nearest_on_segment(Vec2 a, Vec2 b, Vec2 q) {
  const Vec2 ab = b - a;
  const double len2 = dot(ab, ab);
  const double t = len2 > 0.0 ? std::clamp(dot(q - a, ab) / len2, 0.0, 1.0) : 0.0;
  return a + ab * t;
}
/// Squared distance from q to the segment a-b (m^2): no square root (std::hypot is dear).
inline double segment_distance2(Vec2 a, Vec2 b, Vec2 q) {
  const Vec2 d = q - nearest_on_segment(a, b, q);
  return dot(d, d);
}
/// The point of the boundary nearest to q (m).
Vec2 nearest_boundary_point(const Polygon& poly, Vec2 q);
/// Largest distance from `centre` to a vertex (m): the radius of a bounding circle.
double bounding_radius(const Polygon& poly, Vec2 centre);
/// The largest distance between two vertices (m): how far across the polygon is.
double extent(const Polygon& poly);
/// Polygon moved by a pose (vertices X * v).
Polygon transformed(const Polygon& poly, const Pose2& X);

}  // namespace pushbench
