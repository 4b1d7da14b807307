#include "engine/deliver/way_side.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/deliver/way.h"

namespace pushbench {

namespace {
/// Least distance between the segment p-q and the polyline (m); 0 where they cross.
double segment_to_polyline(Vec2 p, Vec2 q, const std::vector<Vec2>& line) {
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i + 1 < line.size(); ++i) {
    const Vec2 a = line[i], b = line[i + 1];
    const double d1 = cross(q - p, a - p), d2 = cross(q - p, b - p);
    const double d3 = cross(b - a, p - a), d4 = cross(b - a, q - a);
    if (((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0))) return 0.0;
    best = std::min({best, segment_distance2(p, q, a), segment_distance2(p, q, b),
                     segment_distance2(a, b, p), segment_distance2(a, b, q)});
  }
  if (line.size() == 1) best = segment_distance2(p, q, line[0]);
  return std::sqrt(best);
}

/// How far from `c` along the unit `dir` the table's edge is (m), `c` on the table.
double to_edge(Vec2 c, Vec2 dir, Vec2 table_size) {
  const Vec2 half = table_size * 0.5;
  double t = std::numeric_limits<double>::infinity();
  if (dir.x > 1e-12) t = std::min(t, (half.x - c.x) / dir.x);
  if (dir.x < -1e-12) t = std::min(t, (-half.x - c.x) / dir.x);
  if (dir.y > 1e-12) t = std::min(t, (half.y - c.y) / dir.y);
  if (dir.y < -1e-12) t = std::min(t, (-half.y - c.y) / dir.y);
  return std::max(0.0, t);
}

/// Winding number of the closed loop `loop` about `q`.
int winding(const std::vector<Vec2>& loop, Vec2 q) {
  double total = 0.0;
  for (size_t i = 0; i < loop.size(); ++i) {
    const Vec2 a = loop[i] - q, b = loop[(i + 1) % loop.size()] - q;
    total += std::atan2(cross(a, b), dot(a, b));
  }
  return static_cast<int>(std::lround(total / (2.0 * kPi)));
}
}  // namespace

Vec2 interior_point(const Polygon& o) {
  if (std::abs(signed_area(o)) > 1e-12) {
    const Vec2 c = centroid(o);
    if (contains(o, c)) return c;
  }
  for (size_t i = 0; i + 2 < o.size(); ++i) {
    const Vec2 m = (o[i] + o[i + 2]) * 0.5;
    if (contains(o, m)) return m;
  }
  return o.front();
}

std::vector<int> sides_changed(const std::vector<Vec2>& a, const std::vector<Vec2>& b,
                               const std::vector<Polygon>& obstacles) {
  std::vector<int> out;
  if (a.size() < 2 || b.size() < 2) return out;
  std::vector<Vec2> loop = a;
  loop.insert(loop.end(), b.rbegin(), b.rend());
  for (size_t i = 0; i < obstacles.size(); ++i)
    if (winding(loop, interior_point(obstacles[i])) != 0) out.push_back(static_cast<int>(i));
  return out;
}

std::vector<Polygon> side_barriers(const std::vector<Vec2>& way,
                                   const std::vector<Polygon>& obstacles, Vec2 table_size,
                                   double margin, double width) {
  std::vector<Polygon> out;
  if (way.size() < 2) return out;
  for (const Polygon& o : obstacles) {
    const Vec2 c = interior_point(o);
    double best = std::numeric_limits<double>::infinity();
    Vec2 end;
    for (int k = 0; k < 16; ++k) {
      const Vec2 dir{std::cos(kPi * k / 8.0), std::sin(kPi * k / 8.0)};
      const Vec2 e = c + dir * to_edge(c, dir, table_size);
      const double len = norm(e - c);
      if (len < best && segment_to_polyline(c, e, way) >= margin) best = len, end = e;
    }
    if (!std::isfinite(best) || best < 1e-6) continue;
    const Vec2 u = normalized(end - c), n = Vec2{-u.y, u.x} * (0.5 * width);
    out.push_back({c - n, end - n, end + n, c + n});
  }
  return out;
}

std::string side_of(const std::vector<Vec2>& way, Vec2 p) {
  double best = std::numeric_limits<double>::infinity();
  double side = 0.0;
  for (size_t i = 0; i + 1 < way.size(); ++i) {
    const double d = segment_distance2(way[i], way[i + 1], p);
    if (d < best) best = d, side = cross(way[i + 1] - way[i], p - way[i]);
  }
  return side >= 0.0 ? "left" : "right";
}

void WayProgress::follow(const std::vector<Vec2>& way, bool fresh, double time) {
  way_ = way;
  length_ = 0.0;
  for (size_t i = 0; i + 1 < way.size(); ++i) length_ += norm(way[i + 1] - way[i]);
  if (fresh || !started_) {
    started_ = true;
    least_ = std::numeric_limits<double>::infinity();
    since_ = time;
  }
}

bool WayProgress::stalled(double time, Vec2 p) {
  if (way_.empty()) return false;
  // Along the way from where the marker projects onto it, and back onto it from off it.
  const PathProjection at = project_on_path(way_, p);
  to_go_ = length_ - at.along + at.distance;
  if (!std::isfinite(least_)) {
    least_ = to_go_;
    since_ = time;
  } else if (to_go_ < least_ - gain_) {
    least_ = to_go_;
    since_ = time;
  }
  longest_ = std::max(longest_, time - since_);
  return time - since_ > window_;
}

}  // namespace pushbench
