// What decides whether a goal admits a planned delivery at all: room for the object there, a
// way from where it lies, every start of a layout; the words that say why not; and where on the
// table goals have room. The delivery itself is planned.cpp.
#include <cmath>
#include <cstdio>

#include "engine/deliver/planned.h"

namespace pushbench {

namespace {
/// A request for the footprint's room in `scene` with `clearance` (m) from the obstacles.
PlanRequest room_request(const SceneDef& scene, const ObjectDef& object, double clearance) {
  PlanRequest r;
  r.footprint = object.marker_footprint();
  r.table_size = scene.table_size;
  r.obstacles = scene.obstacles;
  r.clearance = clearance;
  return r;
}
}  // namespace

std::string fit_problem(const SceneDef& scene, const ObjectDef& object, const StartPose& start,
                        Vec2 goal, double clearance) {
  if (scene.obstacles.empty()) return "";
  const PlanRequest r = room_request(scene, object, clearance);
  auto at = [](Vec2 p) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "(%.3f, %.3f)", p.x, p.y);
    return std::string(buf);
  };
  const Pose2 X_WO = start.object * object.X_BO();
  if (footprint_clearance(r, X_WO) <= 0.0)
    return "scene " + scene.name + ": '" + object.name + "' at its start " + at(X_WO.p) +
           " overlaps an obstacle";
  return goal_room_problem(scene, object, goal, clearance);
}

std::string goal_room_problem(const SceneDef& scene, const ObjectDef& object, Vec2 goal,
                              double clearance) {
  if (scene.obstacles.empty() || clearance <= 0.0) return "";
  PlanRequest r = room_request(scene, object, clearance);
  r.edge_clearance = std::min(r.edge_clearance, clearance);
  for (int k = 0; k < 16; ++k)
    if (footprint_valid(r, {goal, k * kPi / 8.0})) return "";
  char c[128];
  std::snprintf(
      c, sizeof c,
      "(%.3f, %.3f) leaves no room for '%s' at any heading, %.0f mm clear of the walls, boxes "
      "and the table's edge",
      goal.x, goal.y, object.name.c_str(), clearance * 1000.0);
  return "scene " + scene.name + ": the goal " + c;
}

GoalRoom goal_room(const SceneDef& scene, const ObjectDef& object, double step) {
  GoalRoom g;
  if (scene.obstacles.empty() || step <= 0.0) return g;
  g.step = step;
  g.columns = static_cast<int>(std::floor(scene.table_size.x / step));
  g.rows = static_cast<int>(std::floor(scene.table_size.y / step));
  const Vec2 lo = scene.table_size * -0.5;
  g.cells.reserve(static_cast<size_t>(g.rows * g.columns));
  for (int j = 0; j < g.rows; ++j)
    for (int i = 0; i < g.columns; ++i) {
      const Vec2 c = lo + Vec2{(i + 0.5) * step, (j + 0.5) * step};
      g.cells.push_back(goal_room_problem(scene, object, c, kGoalClearance).empty() ? '1' : '0');
    }
  return g;
}

PlanResult admissible_way(const SceneDef& scene, const ObjectDef& object, const StartPose& start,
                          Vec2 goal, unsigned iterations, uint32_t seed) {
  return admissible_way(scene, object, start.object * object.X_BO(), goal, iterations, seed);
}

PlanResult admissible_way(const SceneDef& scene, const ObjectDef& object, const Pose2& X_WO,
                          Vec2 goal, unsigned iterations, uint32_t seed) {
  PlanRequest r =
      way_request(scene.table_size, scene.obstacles, object.marker_footprint(), X_WO, goal);
  r.iterations = iterations;
  r.seed = seed;
  return plan_object_path(r);
}

std::string no_way_words(const PlanResult& way, const std::string& object, Vec2 from, Vec2 goal) {
  char where[128];
  std::snprintf(where, sizeof where, "from (%.3f, %.3f) to the goal (%.3f, %.3f)", from.x, from.y,
                goal.x, goal.y);
  switch (way.status) {
    case PlanStatus::kGoalBlocked:
      return "'" + object + "' cannot lie at the goal: " + way.why +
             "; choose a goal with more room";
    case PlanStatus::kStartBlocked:
      return "'" + object + "' lies where no way can start " + where + ": " + way.why +
             "; reset the table first";
    default: {
      char c[96];
      std::snprintf(c, sizeof c, "%.2f m", kPlanClearance);
      return "no way for '" + object + "' " + where + " keeps the robot's room beside it (" + c +
             " from the walls and boxes): the goal is closed off from where the object lies, or "
             "reached only through a gap too narrow for it (" +
             way.why + "); choose a goal on the object's side";
    }
  }
}

namespace {
/// True when the robot at `p` comes within `margin` (m) of the polygon.
bool near(const Polygon& poly, Vec2 p, double margin) {
  return contains(poly, p) || boundary_distance(poly, p) < margin;
}
}  // namespace

std::string layout_problem(const SceneDef& scene, const std::vector<ObjectDef>& objects,
                           unsigned iterations) {
  const double margin = scene.robot.radius + 0.02;  // the start's perturbation is +-1 cm (m)
  for (const auto& [name, st] : scene.starts)
    for (const Polygon& o : scene.obstacles)
      if (near(o, st.robot, margin)) return "start " + name + ": the robot touches an obstacle";
  uint32_t query = 0;
  for (const ObjectDef& obj : objects)
    for (const auto& [name, st] : scene.starts) {
      if (near(transformed(obj.outline, st.object), st.robot, margin))
        return "start " + name + ": the robot touches " + obj.name;
      const std::string fit = fit_problem(scene, obj, st, scene.goal, kPlanClearance);
      if (!fit.empty()) return "start " + name + ": " + fit;
      const PlanResult p = admissible_way(scene, obj, st, scene.goal, iterations, ++query);
      if (!p.found())
        return "start " + name + ", " + obj.name + ": " + plan_status_name(p.status) + " (" +
               p.why + ")";
    }
  return "";
}

}  // namespace pushbench
