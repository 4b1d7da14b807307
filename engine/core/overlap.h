// Placement judged as learned-pushing benchmarks judge it: the share of the object's outline at
// its goal pose that the object, where it lies, covers. Exact polygon intersection (Boost.Geometry,
// kept inside overlap.cpp), not a raster count.
#pragma once

#include "engine/core/polygon.h"

namespace pushbench {

/// Area of `a` and `b` in common (m^2); both simple, either orientation.
double intersection_area(const Polygon& a, const Polygon& b);

/// The coverage of a placement, in [0, 1]: the outline `footprint` (in the marker frame O) at
/// the marker pose `X_WO`, intersected with the same outline at `goal_WO`, over its area.
double coverage(const Polygon& footprint, const Pose2& X_WO, const Pose2& goal_WO);

}  // namespace pushbench
