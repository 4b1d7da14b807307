#include "engine/core/way_round.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pushbench {

namespace {
// A point this far (m) inside every edge's line counts as inside: segments along the boundary
// and through a vertex keep out of the interior.
constexpr double kInside = 1e-7;

Vec2 outward(Vec2 edge) { return normalized(Vec2{edge.y, -edge.x}); }  // counter-clockwise

bool strictly_inside(const Polygon& poly, Vec2 x) {
  const size_t n = poly.size();
  if (n < 3) return false;
  for (size_t i = 0; i < n; ++i)
    if (dot(outward(poly[(i + 1) % n] - poly[i]), x - poly[i]) >= -kInside) return false;
  return true;
}
}  // namespace

Polygon convex_hull(std::vector<Vec2> p) {
  std::sort(p.begin(), p.end(),
            [](Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  p.erase(std::unique(p.begin(), p.end(), [](Vec2 a, Vec2 b) { return a.x == b.x && a.y == b.y; }),
          p.end());
  if (p.size() < 3) return p;
  // Andrew's monotone chain: the lower hull left to right, then the upper right to left.
  Polygon h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 1] - h[k - 2], p[i] - h[k - 2]) <= 0.0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross(h[k - 1] - h[k - 2], p[i] - h[k - 2]) <= 0.0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

Polygon grown(const Polygon& hull, double by, double step) {
  const size_t n = hull.size();
  if (n < 3) return hull;
  Polygon out;
  for (size_t i = 0; i < n; ++i) {
    const Vec2 prev = hull[(i + n - 1) % n], v = hull[i], next = hull[(i + 1) % n];
    // The outward normals of the edges in and out of this corner, counter-clockwise from one
    // to the other through the corner's arc.
    const Vec2 in = normalized(v - prev), leave = normalized(next - v);
    const double from = std::atan2(in.y, in.x) - kPi / 2.0;
    const double span = wrap_angle(std::atan2(leave.y, leave.x) - std::atan2(in.y, in.x));
    const int k = std::max(1, static_cast<int>(std::ceil(std::max(span, 0.0) / step)));
    const double d = std::max(span, 0.0) / k;
    const double r = by / std::cos(0.5 * d);  // the chords between the points touch the arc
    for (int j = 0; j <= k; ++j) out.push_back(v + unit(from + j * d) * r);
  }
  return out;
}

bool crosses_interior(const Polygon& poly, Vec2 a, Vec2 b) {
  double t0 = 0.0, t1 = 1.0;
  const size_t n = poly.size();
  if (n < 3) return false;
  for (size_t i = 0; i < n; ++i) {
    const Vec2 p = poly[i], e = poly[(i + 1) % n] - p;
    const Vec2 out = outward(e);
    // Inside this edge's line where dot(out, x - p) < -kInside.
    const double f = dot(out, a - p) + kInside, df = dot(out, b - a);
    if (df == 0.0) {
      if (f >= 0.0) return false;
      continue;
    }
    const double t = -f / df;
    if (df > 0.0)
      t1 = std::min(t1, t);
    else
      t0 = std::max(t0, t);
    if (t0 >= t1) return false;
  }
  return t1 - t0 > 1e-9;
}

std::vector<Vec2> shortest_way_round(const Polygon& poly, Vec2 from, Vec2 to) {
  if (strictly_inside(poly, from) || strictly_inside(poly, to)) return {};
  // Dijkstra over the two ends and the polygon's vertices: a shortest way round a convex
  // polygon turns only at its vertices and, between them, runs along its edges (the straight
  // way between two vertices that are not neighbours crosses the interior). So from `from` an
  // edge to every vertex in sight, from a vertex to its two neighbours and to `to` if in sight.
  std::vector<Vec2> node{from, to};
  node.insert(node.end(), poly.begin(), poly.end());
  const size_t n = node.size();
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  std::vector<size_t> prev(n, n);
  std::vector<bool> done(n, false);
  dist[0] = 0.0;
  for (;;) {
    size_t u = n;
    for (size_t i = 0; i < n; ++i)
      if (!done[i] && (u == n || dist[i] < dist[u])) u = i;
    if (u == n || !std::isfinite(dist[u]) || u == 1) break;
    done[u] = true;
    const size_t m = poly.size();
    std::vector<size_t> next;
    if (u == 0) {
      for (size_t v = 1; v < n; ++v) next.push_back(v);
    } else {
      next = {1, 2 + (u - 2 + 1) % m, 2 + (u - 2 + m - 1) % m};
    }
    for (size_t v : next) {
      if (done[v] || crosses_interior(poly, node[u], node[v])) continue;
      const double d = dist[u] + norm(node[v] - node[u]);
      if (d < dist[v]) {
        dist[v] = d;
        prev[v] = u;
      }
    }
  }
  if (!std::isfinite(dist[1])) return {};
  std::vector<Vec2> way{to};
  for (size_t i = prev[1]; i != n; i = prev[i]) way.push_back(node[i]);
  std::reverse(way.begin(), way.end());
  return way;
}

}  // namespace pushbench
