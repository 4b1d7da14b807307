// The one rule for a goal (admission.h): the marker's goal on the table, the object off the
// obstacles where it lies, room at the goal, a way among obstacles; the words that say why not;
// where on the table goals have room; what a layout's starts admit.
#include "engine/deliver/admission.h"

#include <cmath>
#include <cstdio>

namespace pushbench {

namespace {
std::string point(Vec2 p) {
  char b[64];
  std::snprintf(b, sizeof b, "(%.3f, %.3f)", p.x, p.y);
  return b;
}

/// A request for the footprint's room in `scene` with `clearance` (m) from the obstacles and the
/// table's edge.
PlanRequest room_request(const SceneDef& scene, const ObjectDef& object, double clearance) {
  PlanRequest r;
  r.footprint = object.marker_footprint();
  r.table_size = scene.table_size;
  r.obstacles = scene.obstacles;
  r.clearance = clearance;
  r.edge_clearance = std::min(r.edge_clearance, clearance);
  r.goal_headings = kGoalHeadings;
  return r;
}

/// Why no planned delivery can take `object` from `from` to `goal` (W, m), in an operator's
/// words, for a `way` not found: the planner's reason and what to do about it.
std::string no_way_words(const PlanResult& way, const std::string& object, Vec2 from, Vec2 goal) {
  const std::string where = "from " + point(from) + " to the goal " + point(goal);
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
}  // namespace

const char* verdict_name(Admission::Verdict v) {
  switch (v) {
    case Admission::Verdict::kAdmitted:
      return "admitted";
    case Admission::Verdict::kOffTable:
      return "off_table";
    case Admission::Verdict::kObjectBlocked:
      return "object_blocked";
    case Admission::Verdict::kNoRoom:
      return "no_room";
    case Admission::Verdict::kNoWay:
      return "no_way";
  }
  return "?";
}

PlanRequest way_request(Vec2 table_size, const std::vector<Polygon>& obstacles,
                        const Polygon& footprint, const Pose2& start, Vec2 goal,
                        std::optional<double> heading) {
  PlanRequest r;
  r.start = start;
  r.goal = goal;
  r.goal_heading = heading;
  r.goal_headings = kGoalHeadings;
  r.footprint = footprint;
  r.table_size = table_size;
  r.obstacles = obstacles;
  // An object already nearer an obstacle than the clearance (pushed there, or started there)
  // is planned for with a clearance that grows as it leaves.
  r.clearance = kPlanClearance;
  r.start_ramp = kStartRamp;
  r.goal_clearance = kGoalClearance;
  return r;
}

namespace {
/// The goal's part of the rule: on the table, and room there for the object (at its heading, or
/// at one of kGoalHeadings), kGoalClearance from the obstacles and the table's edge where it has
/// no more. Sets the verdict and the words; true when the goal passes.
bool goal_passes(const SceneDef& scene, const ObjectDef& object, const PlanRequest& r,
                 Admission& a) {
  using V = Admission::Verdict;
  const Vec2 g = r.goal;
  if (!std::isfinite(g.x) || !std::isfinite(g.y) || !scene.on_table(g)) {
    char t[96];
    std::snprintf(t, sizeof t, "x in [%.2f, %.2f] m, y in [%.2f, %.2f] m",
                  -0.5 * scene.table_size.x, 0.5 * scene.table_size.x, -0.5 * scene.table_size.y,
                  0.5 * scene.table_size.y);
    a.verdict = V::kOffTable;
    a.why = "the goal " + point(g) + " is off the table (" + t + ")";
    return false;
  }
  if (const std::string fit = goal_fit_problem(r); !fit.empty()) {
    a.verdict = V::kNoRoom;
    a.why = "scene " + scene.name + ": the goal " + point(g) + " leaves no room for '" +
            object.name + "': " + fit + "; a goal farther from them can be reached";
    return false;
  }
  return true;
}
}  // namespace

Admission admit(const SceneDef& scene, const ObjectDef& object, const Pose2& X_WO, const Goal& goal,
                const AdmitOptions& options) {
  Admission a;
  PlanRequest r = way_request(scene.table_size, scene.obstacles, object.marker_footprint(), X_WO,
                              goal.position, goal.heading);
  if (!goal_passes(scene, object, r, a)) return a;
  if (!scene.obstacles.empty() && footprint_clearance(r, X_WO) <= 0.0) {
    a.verdict = Admission::Verdict::kObjectBlocked;
    a.why = "'" + object.name + "' where it lies " + point(X_WO.p) +
            " overlaps an obstacle; reset the table first";
    return a;
  }
  if (scene.obstacles.empty()) return a;
  r.iterations = options.iterations;
  r.seed = options.seed;
  a.way = plan_object_path(r);
  if (!a.way.found()) {
    a.verdict = Admission::Verdict::kNoWay;
    a.why = no_way_words(a.way, object.name, X_WO.p, goal.position);
  }
  return a;
}

std::string room_problem(const SceneDef& scene, const ObjectDef& object, Vec2 goal) {
  Admission a;
  const PlanRequest r =
      way_request(scene.table_size, scene.obstacles, object.marker_footprint(), {}, goal);
  return goal_passes(scene, object, r, a) ? "" : a.why;
}

GoalRoom goal_room(const SceneDef& scene, const ObjectDef& object, double step) {
  GoalRoom g;
  if (step <= 0.0) return g;
  g.step = step;
  g.columns = static_cast<int>(std::floor(scene.table_size.x / step));
  g.rows = static_cast<int>(std::floor(scene.table_size.y / step));
  const Vec2 lo = scene.table_size * -0.5;
  g.cells.reserve(static_cast<size_t>(g.rows * g.columns));
  for (int j = 0; j < g.rows; ++j)
    for (int i = 0; i < g.columns; ++i) {
      const Vec2 c = lo + Vec2{(i + 0.5) * step, (j + 0.5) * step};
      g.cells.push_back(room_problem(scene, object, c).empty() ? '1' : '0');
    }
  return g;
}

std::string fit_problem(const SceneDef& scene, const ObjectDef& object, const StartPose& start,
                        Vec2 goal, double clearance) {
  if (scene.obstacles.empty()) return "";
  const PlanRequest r = room_request(scene, object, clearance);
  const Pose2 X_WO = start.object * object.X_BO();
  if (footprint_clearance(r, X_WO) <= 0.0)
    return "scene " + scene.name + ": '" + object.name + "' at its start " + point(X_WO.p) +
           " overlaps an obstacle";
  if (clearance <= 0.0) return "";
  PlanRequest at_goal = r;
  at_goal.goal = goal;
  const std::string fit = goal_fit_problem(at_goal);
  return fit.empty() ? ""
                     : "scene " + scene.name + ": the goal " + point(goal) +
                           " leaves no room for '" + object.name + "': " + fit;
}

namespace {
/// True when the robot at `p` comes within `margin` (m) of the polygon.
bool near(const Polygon& poly, Vec2 p, double margin) {
  return contains(poly, p) || boundary_distance(poly, p) < margin;
}
}  // namespace

std::string layout_problem(const SceneDef& scene, const std::vector<ObjectDef>& objects,
                           unsigned iterations, double goal_clearance) {
  const double margin = scene.robot.radius + 0.02;  // the start's perturbation is +-1 cm (m)
  for (const auto& [name, st] : scene.starts)
    for (const Polygon& o : scene.obstacles)
      if (near(o, st.robot, margin)) return "start " + name + ": the robot touches an obstacle";
  uint32_t query = 0;
  for (const ObjectDef& obj : objects)
    for (const auto& [name, st] : scene.starts) {
      if (near(transformed(obj.outline, st.object), st.robot, margin))
        return "start " + name + ": the robot touches " + obj.name;
      const std::string fit = fit_problem(scene, obj, st, scene.goal, goal_clearance);
      if (!fit.empty()) return "start " + name + ": " + fit;
      Goal g;
      g.position = scene.goal;
      const Admission a = admit(scene, obj, st.object * obj.X_BO(), g, {iterations, ++query});
      if (!a.admitted())
        return "start " + name + ", " + obj.name + ": " + verdict_name(a.verdict) + " (" +
               (a.verdict == Admission::Verdict::kNoWay
                    ? std::string(plan_status_name(a.way.status)) + ": "
                    : std::string()) +
               a.why + ")";
    }
  return "";
}

}  // namespace pushbench
