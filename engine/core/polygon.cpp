#include "engine/core/polygon.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace pushbench {

double signed_area(const Polygon& poly) {
  double a = 0.0;
  const size_t n = poly.size();
  for (size_t i = 0; i < n; ++i) a += cross(poly[i], poly[(i + 1) % n]);
  return 0.5 * a;
}

Vec2 centroid(const Polygon& poly) {
  // Relative to the first vertex to keep precision for polygons far from the origin.
  const Vec2 o = poly.front();
  double a = 0.0;
  Vec2 c;
  const size_t n = poly.size();
  for (size_t i = 0; i < n; ++i) {
    const Vec2 p = poly[i] - o, q = poly[(i + 1) % n] - o;
    const double w = cross(p, q);
    a += w;
    c += (p + q) * w;
  }
  assert(a != 0.0);
  return o + c / (3.0 * a);
}

namespace {
int orient(Vec2 a, Vec2 b, Vec2 c) {
  const double v = cross(b - a, c - a);
  return (v > 0.0) - (v < 0.0);
}
bool on_segment(Vec2 a, Vec2 b, Vec2 q) {
  return std::min(a.x, b.x) <= q.x && q.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= q.y &&
         q.y <= std::max(a.y, b.y);
}
bool segments_touch(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const int o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (o1 != o2 && o3 != o4) return true;
  return (o1 == 0 && on_segment(a, b, c)) || (o2 == 0 && on_segment(a, b, d)) ||
         (o3 == 0 && on_segment(c, d, a)) || (o4 == 0 && on_segment(c, d, b));
}
}  // namespace

std::optional<std::pair<int, int>> first_crossing(const Polygon& poly) {
  const int n = static_cast<int>(poly.size());
  for (int i = 0; i < n; ++i) {
    const Vec2 a = poly[i], b = poly[(i + 1) % n];
    for (int j = i + 1; j < n; ++j) {
      const bool adjacent = j == i + 1 || (i == 0 && j == n - 1);
      if (adjacent) continue;
      if (segments_touch(a, b, poly[j], poly[(j + 1) % n])) return std::make_pair(i, j);
    }
  }
  return std::nullopt;
}

bool is_simple(const Polygon& poly) {
  if (poly.size() < 3) return false;
  for (size_t i = 0; i < poly.size(); ++i)
    if (poly[i] == poly[(i + 1) % poly.size()]) return false;
  return !first_crossing(poly).has_value();
}

bool is_convex(const Polygon& poly) {
  const size_t n = poly.size();
  if (n < 3) return false;
  for (size_t i = 0; i < n; ++i) {
    const Vec2 a = poly[i], b = poly[(i + 1) % n], c = poly[(i + 2) % n];
    if (cross(b - a, c - b) < -1e-12) return false;
  }
  return true;
}

bool contains(const Polygon& poly, Vec2 q) {
  const size_t n = poly.size();
  bool inside = false;
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2 a = poly[i], b = poly[j];
    if (segment_distance2(a, b, q) < 1e-24) return true;
    if ((a.y > q.y) != (b.y > q.y) && q.x < (b.x - a.x) * (q.y - a.y) / (b.y - a.y) + a.x)
      inside = !inside;
  }
  return inside;
}

double boundary_distance(const Polygon& poly, Vec2 q) {
  double d2 = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < poly.size(); ++i)
    d2 = std::min(d2, segment_distance2(poly[i], poly[(i + 1) % poly.size()], q));
  return std::sqrt(d2);
}

Vec2 nearest_boundary_point(const Polygon& poly, Vec2 q) {
  Vec2 best = poly.empty() ? q : poly[0];
  double d2 = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < poly.size(); ++i) {
    const Vec2 c = nearest_on_segment(poly[i], poly[(i + 1) % poly.size()], q);
    if (dot(q - c, q - c) < d2) d2 = dot(q - c, q - c), best = c;
  }
  return best;
}

double bounding_radius(const Polygon& poly, Vec2 centre) {
  double r = 0.0;
  for (Vec2 v : poly) r = std::max(r, norm(v - centre));
  return r;
}

Polygon transformed(const Polygon& poly, const Pose2& X) {
  Polygon out;
  out.reserve(poly.size());
  for (Vec2 v : poly) out.push_back(X.transform(v));
  return out;
}

double extent(const Polygon& poly) {
  double e = 0.0;
  for (Vec2 a : poly)
    for (Vec2 b : poly) e = std::max(e, norm(a - b));
  return e;
}

}  // namespace pushbench
