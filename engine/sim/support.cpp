#include "engine/sim/support.h"

#include <algorithm>
#include <cmath>

namespace pushbench {

Footprint make_footprint(const ObjectDef& def, int target_points, int subsamples) {
  const Polygon& poly = def.outline;
  Vec2 lo = poly.front(), hi = poly.front();
  for (Vec2 v : poly) {
    lo = {std::min(lo.x, v.x), std::min(lo.y, v.y)};
    hi = {std::max(hi.x, v.x), std::max(hi.y, v.y)};
  }
  const double area = signed_area(poly);
  const double h = std::sqrt(area / std::max(1, target_points));
  const int nx = std::max(1, static_cast<int>(std::ceil((hi.x - lo.x) / h)));
  const int ny = std::max(1, static_cast<int>(std::ceil((hi.y - lo.y) / h)));
  // Centre the grid on the bounding box so that symmetric shapes get symmetric points.
  const Vec2 origin = {0.5 * (lo.x + hi.x) - 0.5 * nx * h, 0.5 * (lo.y + hi.y) - 0.5 * ny * h};
  const double hs = h / subsamples;
  const double dA = hs * hs;

  struct Cell {
    Vec2 r;  // density-weighted centroid accumulator
    double w = 0;
  };
  std::vector<Cell> cells(static_cast<size_t>(nx) * ny);
  std::vector<std::pair<Vec2, double>> fine;  // sub-points inside, with relative density
  fine.reserve(cells.size() * subsamples * subsamples);
  double quad_area = 0.0;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int a = 0; a < subsamples; ++a)
        for (int b = 0; b < subsamples; ++b) {
          const Vec2 q =
              origin + Vec2{(i * subsamples + a + 0.5) * hs, (j * subsamples + b + 0.5) * hs};
          if (!contains(poly, q)) continue;
          const double rho = def.density_factor(q);
          Cell& c = cells[static_cast<size_t>(i) * ny + j];
          c.r += q * rho;
          c.w += rho;
          fine.emplace_back(q, rho);
          quad_area += dA;
        }
  double wsum = 0.0;
  Vec2 com;
  for (const auto& [q, rho] : fine) {
    com += q * rho;
    wsum += rho;
  }
  Footprint fp;
  fp.mass = def.mass;
  fp.area = quad_area;
  if (wsum <= 0.0) return fp;
  com = com / wsum;
  fp.com_B = com;
  const double unit_mass = def.mass / wsum;  // kg per (sub-point x relative density)
  double inertia = 0.0;
  for (const auto& [q, rho] : fine) {
    const Vec2 d = q - com;
    // Each sub-point is a small square of side hs: add its own polar moment too.
    inertia += rho * unit_mass * (dot(d, d) + hs * hs / 6.0);
  }
  fp.inertia = inertia;
  for (const Cell& c : cells)
    if (c.w > 0.0) fp.points.push_back({c.r / c.w, c.w * unit_mass});
  return fp;
}

}  // namespace pushbench
