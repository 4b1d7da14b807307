// The shortest way round a convex outline: its hull, grown by a disk's radius, and the way
// round it from one point outside to another (the robot walking round the object to a stance).
#pragma once

#include <vector>

#include "engine/core/polygon.h"

namespace pushbench {

/// The convex hull of `points` (m), counter-clockwise, without collinear vertices; fewer than
/// three points when they are all on one line.
Polygon convex_hull(std::vector<Vec2> points);

/// The convex counter-clockwise `hull` grown by `by` (m): each corner's arc is set out as points
/// at most `step` (rad) apart, far enough out that every chord between them touches the arc, so
/// that the polygon contains every point within `by` of the hull.
Polygon grown(const Polygon& hull, double by, double step = 0.5);

/// True when the segment a-b (m) passes through the interior of the convex counter-clockwise
/// `poly`; running along its boundary or touching a vertex does not count.
bool crosses_interior(const Polygon& convex, Vec2 a, Vec2 b);

/// The shortest way from `from` to `to` (m), both outside the convex counter-clockwise `poly`
/// or on its boundary, that keeps out of its interior: the points where it turns, `from` first
/// and `to` last; empty when either point lies inside.
std::vector<Vec2> shortest_way_round(const Polygon& convex, Vec2 from, Vec2 to);

}  // namespace pushbench
