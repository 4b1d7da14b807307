// The way a planned delivery follows, as geometry: where the marker projects onto it, its
// heading along it, its sub-goals, the part ahead, the guard's test, the straight way's test.
#include "engine/deliver/way.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pushbench {

PathProjection project_on_path(const std::vector<Vec2>& path, Vec2 p) {
  PathProjection best{std::numeric_limits<double>::infinity(), 0.0};
  if (path.size() == 1) return {norm(p - path[0]), 0.0};
  double start = 0.0;
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const Vec2 e = path[i + 1] - path[i];
    const double len = norm(e);
    const double t = len > 0.0 ? std::clamp(dot(p - path[i], e) / (len * len), 0.0, 1.0) : 0.0;
    const double d = norm(p - (path[i] + e * t));
    if (d < best.distance) best = {d, start + t * len};
    start += len;
  }
  return best;
}

double heading_along(const std::vector<Pose2>& way, double along) {
  if (way.empty()) return 0.0;
  double start = 0.0;
  for (size_t i = 0; i + 1 < way.size(); ++i) {
    const double len = norm(way[i + 1].p - way[i].p);
    // A turn on the spot (no length) belongs to the position it is made at.
    if (start + len > along || i + 2 == way.size()) {
      const double f = len > 1e-9 ? std::clamp((along - start) / len, 0.0, 1.0) : 1.0;
      return wrap_angle(way[i].theta + f * wrap_angle(way[i + 1].theta - way[i].theta));
    }
    start += len;
  }
  return way.back().theta;
}

std::vector<Vec2> sub_goals(const std::vector<Vec2>& path, double spacing) {
  std::vector<Vec2> out;
  double since = 0.0;  // m travelled since the last sub-goal
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const Vec2 a = path[i], e = path[i + 1] - path[i];
    const double len = norm(e);
    double at = spacing - since;  // m along this segment to the next sub-goal
    while (at < len - 1e-9) {
      out.push_back(a + e * (at / len));
      at += spacing;
    }
    since = len - (at - spacing);
  }
  if (!path.empty()) {
    // The last sub-goal is the goal itself; one just before it would only slow the approach.
    if (!out.empty() && norm(out.back() - path.back()) < 0.5 * spacing) out.pop_back();
    out.push_back(path.back());
  }
  return out;
}

PlanResult way_ahead(const PlanResult& way, const Pose2& X_WO) {
  std::vector<Vec2> positions;
  for (const Pose2& X : way.path) positions.push_back(X.p);
  const double along = project_on_path(positions, X_WO.p).along;  // m
  PlanResult rest = way;
  rest.path = {X_WO};
  double s = 0.0;  // m along the way to the end of segment i
  for (size_t i = 0; i + 1 < way.path.size(); ++i) {
    s += norm(way.path[i + 1].p - way.path[i].p);
    if (s > along + 1e-9) rest.path.push_back(way.path[i + 1]);
  }
  if (rest.path.size() < 2) rest.path.push_back(way.path.back());
  rest.length = 0.0;
  for (size_t i = 0; i + 1 < rest.path.size(); ++i)
    rest.length += norm(rest.path[i + 1].p - rest.path[i].p);
  return rest;
}

bool closing_in(double clearance, double clearance0, double edge, double edge0, double guard) {
  const bool obstacle = clearance < guard && clearance < clearance0 - kGuardDrop;
  const bool at_edge = edge < kGuardEdge && edge < edge0 - kGuardDrop;
  return obstacle || at_edge;
}

bool straight_way_free(const PlanRequest& request, const Pose2& X_WO, Vec2 goal) {
  for (int k = 0; k <= 20; ++k)
    if (footprint_clearance(request, Pose2{X_WO.p + (goal - X_WO.p) * (k / 20.0), X_WO.theta}) <=
        0.0)
      return false;
  return true;
}

}  // namespace pushbench
