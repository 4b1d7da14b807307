// The object's footprint as weighted support points for ground friction (docs/DESIGN.md section 4).
#pragma once

#include <vector>

#include "engine/scene/object_def.h"

namespace pushbench {

/// One support point: where it is and how much of the weight it carries.
struct SupportPoint {
  Vec2 r_B;     // position in the body frame (m)
  double mass;  // share of the object's mass (kg)
};

/// Support points plus the mass properties integrated from the same fine quadrature.
struct Footprint {
  std::vector<SupportPoint> points;
  double mass = 0.0;     // kg (equals the asset's mass)
  Vec2 com_B;            // centre of mass, body frame (m)
  double inertia = 0.0;  // about the centre of mass (kg m^2)
  double area = 0.0;     // m^2, of the quadrature
};

/// Grid of about `target_points` cells over the outline; each cell inside (wholly or partly)
/// becomes one point at the density-weighted centroid of its inside part, carrying that part's
/// mass, found with `subsamples` x `subsamples` sub-points per cell. Boundary cells thus weigh
/// what they cover, so sums over the points approximate the footprint integrals closely.
Footprint make_footprint(const ObjectDef& def, int target_points = 128, int subsamples = 16);

}  // namespace pushbench
