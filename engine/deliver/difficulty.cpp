#include "engine/deliver/difficulty.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace pushbench {

namespace {
constexpr double kStep = 0.02;  // m between the way's measured points

/// The way's positions every kStep along it, its last point included.
std::vector<Vec2> resampled(const std::vector<Vec2>& way) {
  std::vector<Vec2> out;
  if (way.empty()) return out;
  out.push_back(way.front());
  double carry = 0.0;  // m of the step already walked before the segment
  for (size_t i = 0; i + 1 < way.size(); ++i) {
    const Vec2 a = way[i], e = way[i + 1] - way[i];
    const double len = norm(e);
    double at = kStep - carry;
    for (; at <= len; at += kStep) out.push_back(a + e * (at / len));
    carry = len - (at - kStep);
  }
  if (norm(out.back() - way.back()) > 1e-9) out.push_back(way.back());
  return out;
}

/// Distance from `p` along the unit `dir` to the first obstacle edge or the table's edge (m).
double ray_free(Vec2 p, Vec2 dir, const std::vector<Polygon>& obstacles, Vec2 table_size) {
  double best = std::numeric_limits<double>::infinity();
  const Vec2 half = table_size * 0.5;
  if (dir.x > 1e-12) best = std::min(best, (half.x - p.x) / dir.x);
  if (dir.x < -1e-12) best = std::min(best, (-half.x - p.x) / dir.x);
  if (dir.y > 1e-12) best = std::min(best, (half.y - p.y) / dir.y);
  if (dir.y < -1e-12) best = std::min(best, (-half.y - p.y) / dir.y);
  for (const Polygon& o : obstacles)
    for (size_t i = 0; i < o.size(); ++i) {
      const Vec2 a = o[i], b = o[(i + 1) % o.size()], e = b - a;
      const double den = cross(dir, e);
      if (std::abs(den) < 1e-12) continue;
      const double t = cross(a - p, e) / den;    // along the ray
      const double u = cross(a - p, dir) / den;  // along the edge
      if (t > 0.0 && u >= 0.0 && u <= 1.0) best = std::min(best, t);
    }
  return std::max(0.0, best);
}
}  // namespace

WayDifficulty way_difficulty(const std::vector<Vec2>& way, const std::vector<Polygon>& obstacles,
                             Vec2 table_size) {
  WayDifficulty d;
  for (size_t i = 0; i + 1 < way.size(); ++i) d.length += norm(way[i + 1] - way[i]);
  const std::vector<Vec2> pts = resampled(way);
  if (pts.size() < 2) return d;
  d.narrowest = std::numeric_limits<double>::infinity();
  // The heading of each chord, unwrapped, and the arc length at its start.
  std::vector<double> heading, arc;
  double s = 0.0;
  for (size_t i = 0; i + 1 < pts.size(); ++i) {
    const Vec2 e = pts[i + 1] - pts[i];
    const double h = std::atan2(e.y, e.x);
    heading.push_back(heading.empty() ? h : heading.back() + wrap_angle(h - heading.back()));
    arc.push_back(s);
    s += norm(e);
    const Vec2 u = normalized(e), n{-u.y, u.x};
    d.narrowest = std::min(d.narrowest, ray_free(pts[i], n, obstacles, table_size) +
                                            ray_free(pts[i], n * -1.0, obstacles, table_size));
  }
  // A turn: the heading changed by more than kSharpTurn since a point at most kTurnWithin back;
  // the next turn is counted from there on.
  size_t from = 0;
  for (size_t i = 1; i < heading.size(); ++i) {
    while (arc[i] - arc[from] > kTurnWithin) ++from;
    for (size_t j = from; j < i; ++j)
      if (std::abs(heading[i] - heading[j]) > kSharpTurn) {
        ++d.turns;
        from = i;
        break;
      }
  }
  return d;
}

std::string layout_difficulty(const SceneDef& scene, const std::vector<ObjectDef>& objects,
                              double pocket_depth, unsigned iterations) {
  if (objects.empty() || !scene.starts.count("A")) return "";
  const ObjectDef* widest = &objects.front();
  for (const ObjectDef& o : objects)
    if (extent(o.outline) > extent(widest->outline)) widest = &o;
  Goal g;
  g.position = scene.goal;
  const Admission a =
      admit(scene, *widest, scene.starts.at("A").object * widest->X_BO(), g, {iterations, 1});
  if (!a.admitted() || !a.way.found()) return "";
  std::vector<Vec2> way;
  for (const Pose2& X : a.way.path) way.push_back(X.p);
  const WayDifficulty d = way_difficulty(way, scene.obstacles, scene.table_size);
  char b[256];
  std::snprintf(b, sizeof b,
                "difficulty (%s from A): way %.2f m, %d turns over 60 deg, narrowest gap %.2f m "
                "(%.2f x its %.2f m), the goal %.2f m deep in a pocket",
                widest->name.c_str(), d.length, d.turns, d.narrowest,
                d.narrowest / extent(widest->outline), extent(widest->outline), pocket_depth);
  return b;
}

}  // namespace pushbench
