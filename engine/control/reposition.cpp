#include "engine/control/reposition.h"

#include <cmath>
#include <optional>

#include "engine/core/way_round.h"
#include "engine/plan/planner.h"

namespace pushbench {

namespace {

constexpr double kMargin = 0.01;   // m kept between the robot and an obstacle
constexpr double kArcStep = 0.02;  // m between checked points of an arc

RobotPlanRequest request_for(const Rig& rig, const BoundAllCircle& c, double circle_margin) {
  const SceneDef& scene = rig.scene();
  RobotPlanRequest r;
  r.radius = scene.robot.radius;
  r.margin = kMargin;
  r.object_centre = c.centre;
  r.object_radius = c.radius - circle_margin;
  r.table_size = scene.table_size;
  r.obstacles = scene.obstacles;
  r.table_keep = kOnTable;
  return r;
}

/// True when the robot can go along the circle from angle `from` by `arc` (rad, signed).
bool arc_free(const RobotPlanRequest& r, const BoundAllCircle& c, double from, double arc) {
  const int n = std::max(1, static_cast<int>(std::ceil(std::abs(arc) * c.radius / kArcStep)));
  for (int i = 0; i <= n; ++i)
    if (!robot_point_free(r, c.centre + unit(from + arc * i / n) * c.radius)) return false;
  return true;
}

/// The end of a straight way from `p` (m) out of the grown `hull` that keeps as clear of the
/// `outline` as `p` is (up to the robot's keep) and free of the obstacles and the table's edge:
/// of 16 directions, the nearest to straight away from the outline first.
std::optional<Vec2> way_out(const RobotPlanRequest& base, const Polygon& outline,
                            const Polygon& hull, Vec2 p) {
  constexpr int kDirections = 16;
  constexpr double kStep = 0.005;   // m between checked points
  constexpr double kLongest = 0.3;  // m
  if (!contains(hull, p)) return p;
  const double keep = std::min(base.radius + base.margin, boundary_distance(outline, p)) - 1e-3;
  const Vec2 away = p - nearest_boundary_point(outline, p);
  const double a0 = std::atan2(away.y, away.x);
  for (int k = 0; k < kDirections; ++k) {
    // 0, +1, -1, +2, -2, ... steps of 2 pi / 16 from straight away.
    const double turn = ((k + 1) / 2) * (k % 2 ? 1.0 : -1.0) * 2.0 * kPi / kDirections;
    const Vec2 dir = unit(a0 + turn);
    for (double t = kStep; t <= kLongest; t += kStep) {
      const Vec2 x = p + dir * t;
      if (!robot_point_free(base, x) || contains(outline, x) ||
          boundary_distance(outline, x) < keep)
        break;
      if (!contains(hull, x)) return x;
    }
  }
  return std::nullopt;
}

/// The robot's way from `at` to `stance` (m) round the object's `outline_W`: out of the hull
/// grown by the robot's radius and margin, the shortest way round it, and in to the stance;
/// each straight part free of the obstacles and the table's edge. Empty where there is none.
std::vector<Vec2> way_round_outline(const RobotPlanRequest& base, const Polygon& outline_W, Vec2 at,
                                    Vec2 stance) {
  const Polygon hull = grown(convex_hull(outline_W), base.radius + base.margin);
  const std::optional<Vec2> out = way_out(base, outline_W, hull, at);
  const std::optional<Vec2> in = way_out(base, outline_W, hull, stance);
  if (!out || !in) return {};
  const std::vector<Vec2> round = shortest_way_round(hull, *out, *in);
  if (round.empty()) return {};
  std::vector<Vec2> way{at};
  for (Vec2 p : round)
    if (norm(p - way.back()) > 1e-4) way.push_back(p);
  if (norm(stance - way.back()) > 1e-4) way.push_back(stance);
  for (size_t i = 1; i < way.size(); ++i)
    if (!robot_segment_free(base, way[i - 1], way[i])) return {};
  return way;
}

/// The walk round the circle to its point at `target` (rad) and the move in to the stance (m).
bool walk_round_circle(Rig& rig, const BoundAllCircle& c, double target, const WalkOptions& walk,
                       Vec2 stance) {
  if (!walk_bound_all_circle(rig, c, target, walk)) return false;
  move_to(rig, stance);
  return true;
}

bool follow(Rig& rig, const std::vector<Vec2>& path) {
  for (size_t i = 1; i < path.size(); ++i)
    if (!move_to(rig, path[i]).reached) return false;
  return true;
}

}  // namespace

bool stance_free(const Rig& rig, Vec2 stance) {
  return robot_point_free(request_for(rig, {stance, 0.0}, 0.0), stance);
}

bool reposition(Rig& rig, const BoundAllCircle& c, Vec2 stance, double circle_margin,
                const WalkOptions& walk, RepositionStats* stats, const Polygon& outline_W) {
  const SceneDef& scene = rig.scene();
  const Vec2 rel_stance = stance - c.centre;
  const double target = std::atan2(rel_stance.y, rel_stance.x);
  if (scene.obstacles.empty() && outline_W.empty())
    return walk_round_circle(rig, c, target, walk, stance);
  RobotPlanRequest base = request_for(rig, c, circle_margin);
  base.object_outline = outline_W;
  // Back away from the object first, if the way back is free (as the walk itself does); and
  // from an obstacle the robot was pressed against (no way is planned from there).
  const Pose2 X = rig.settle().X_WR;
  if (norm(X.p - c.centre) < c.radius - 0.005 &&
      robot_segment_free(base, X.p, X.p - unit(X.theta) * 0.02)) {
    move_forward(rig, -0.02);
  } else if (!robot_point_free(base, X.p)) {
    for (double back : {0.02, 0.04})
      if (robot_point_free(base, X.p - unit(X.theta) * back)) {
        move_forward(rig, -back);
        break;
      }
  }
  const Vec2 at = rig.settle().X_WR.p;
  // Where the outline is known, round it rather than round the circle, which bounds the
  // object at every heading and so lies well clear of most of it.
  if (!outline_W.empty()) {
    if (const std::vector<Vec2> way = way_round_outline(base, outline_W, at, stance);
        !way.empty()) {
      rig.activity().has_circle = false;  // the view draws no circle the robot does not walk
      return drive_through(rig, way);
    }
  }
  if (scene.obstacles.empty()) return walk_round_circle(rig, c, target, walk, stance);
  const Vec2 rel = at - c.centre;
  const double phi = std::atan2(rel.y, rel.x);
  // Where the circle's point at the stance is blocked, or the straight way in from it to the
  // stance is (a wall between them), approach from the farthest point of the ray from the
  // marker through the stance from which it is not (the circle shrunk there).
  const double inner = norm(rel_stance);
  auto approach_free = [&](double r) {
    const Vec2 a = c.centre + unit(target) * r;
    return robot_point_free(base, a) && robot_segment_free(base, a, stance);
  };
  double reach = c.radius;
  while (reach > inner && !approach_free(reach)) reach -= 0.005;
  const Vec2 approach = c.centre + unit(target) * std::max(reach, inner);
  const bool shrunk = reach < c.radius;
  // The arc the walk would take, the shorter way first, then the longer.
  const double arc = wrap_angle(target - phi);
  const Vec2 out = c.centre + unit(phi) * c.radius;
  const bool out_free = robot_segment_free(base, at, out);
  for (double way : {arc, arc > 0.0 ? arc - 2.0 * kPi : arc + 2.0 * kPi}) {
    if (shrunk || !out_free || !arc_free(base, c, phi, way)) continue;
    WalkOptions w = walk;
    w.direction = way > 0.0 ? 1 : -1;
    w.keep_to_table = false;  // the arc is on the table (arc_free)
    if (!walk_bound_all_circle(rig, c, target, w)) return false;
    move_to(rig, stance);
    return true;
  }
  // Blocked both ways round, or the circle's point is: plan the robot's own way to the
  // approach point. Known only as a disk, the object is left first where the way straight out
  // is free (a way planned from inside the disk, which then shrinks, could cut across the
  // object); its outline, where given, is kept out of all the way.
  Vec2 from = at;
  if (outline_W.empty() && norm(at - c.centre) < base.object_radius && out_free) {
    if (!move_to(rig, out).reached) return false;
    from = rig.settle().X_WR.p;
  }
  RobotPlanRequest r = base;
  r.start = from;
  r.goal = approach;
  const RobotPlanResult plan = plan_robot_path(r);
  if (!plan.found) return false;
  if (stats) ++stats->planned;
  if (!follow(rig, plan.path)) return false;
  move_to(rig, stance);
  return true;
}

}  // namespace pushbench
