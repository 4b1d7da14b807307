// Convex decomposition of simple polygons into Box2D-sized pieces (CGAL inside the .cpp).
#pragma once

#include <vector>

#include "engine/core/polygon.h"

namespace pushbench {

/// Splits a simple CCW polygon into convex CCW pieces with at most `max_vertices` each, using
/// CGAL's optimal convex partition and a fan split of any piece that is still too large.
/// The pieces tile the polygon exactly (same vertices, no new points).
std::vector<Polygon> convex_decompose(const Polygon& outline, int max_vertices = 8);

}  // namespace pushbench
