// CGAL is slow to compile; it stays in this one file.
#include "engine/sim/decompose.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Partition_traits_2.h>
#include <CGAL/partition_2.h>

#include <cassert>
#include <iterator>
#include <list>

namespace pushbench {

namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Traits = CGAL::Partition_traits_2<Kernel>;

/// Fan split of a convex polygon into pieces of at most `max_vertices` vertices.
void split_convex(const Polygon& piece, int max_vertices, std::vector<Polygon>& out) {
  const int n = static_cast<int>(piece.size());
  if (n <= max_vertices) {
    out.push_back(piece);
    return;
  }
  // Pieces share vertex 0: [0, i, i+1, ..., i+max-2], consecutive pieces share an edge.
  for (int i = 1; i < n - 1; i += max_vertices - 2) {
    Polygon p{piece[0]};
    for (int k = i; k < std::min(n, i + max_vertices - 1); ++k) p.push_back(piece[k]);
    if (p.size() >= 3) out.push_back(std::move(p));
  }
}
}  // namespace

std::vector<Polygon> convex_decompose(const Polygon& outline, int max_vertices) {
  assert(max_vertices >= 3);
  std::vector<Polygon> out;
  if (is_convex(outline)) {
    split_convex(outline, max_vertices, out);
    return out;
  }
  std::vector<Traits::Point_2> pts;
  pts.reserve(outline.size());
  for (Vec2 v : outline) pts.emplace_back(v.x, v.y);
  std::list<Traits::Polygon_2> parts;
  CGAL::optimal_convex_partition_2(pts.begin(), pts.end(), std::back_inserter(parts));
  for (const auto& part : parts) {
    Polygon p;
    for (auto it = part.vertices_begin(); it != part.vertices_end(); ++it)
      p.push_back({CGAL::to_double(it->x()), CGAL::to_double(it->y())});
    if (signed_area(p) < 0.0) std::reverse(p.begin(), p.end());
    split_convex(p, max_vertices, out);
  }
  return out;
}

}  // namespace pushbench
