// The robot's own way among the obstacles and around the object: a disk in the plane.
#include <ompl/base/terminationconditions/IterationTerminationCondition.h>
#include <ompl/geometric/SimpleSetup.h>

#include <algorithm>
#include <cmath>

#include "engine/plan/clearance.h"
#include "engine/plan/planner.h"
#include "engine/plan/seeded_ompl.h"

namespace pushbench {

using namespace plan_detail;

namespace {
/// How far the robot's centre keeps from the object (m): the disk's radius, or the distance
/// from the outline; less where the start or the goal is nearer (the robot is often there).
double object_keep(const RobotPlanRequest& r) {
  if (!r.object_outline.empty())
    return std::max(
        0.0, std::min({r.radius + r.margin, boundary_distance(r.object_outline, r.start) - 1e-3,
                       boundary_distance(r.object_outline, r.goal) - 1e-3}));
  return std::max(0.0, std::min({r.object_radius, norm(r.start - r.object_centre) - 1e-3,
                                 norm(r.goal - r.object_centre) - 1e-3}));
}
bool point_free(const RobotPlanRequest& r, Vec2 p, double keep_object) {
  const double keep = r.radius + r.margin;
  const double edge = r.table_keep >= 0.0 ? r.table_keep : r.radius;
  if (std::abs(p.x) > 0.5 * r.table_size.x - edge || std::abs(p.y) > 0.5 * r.table_size.y - edge)
    return false;
  if (r.object_outline.empty()) {
    if (norm(p - r.object_centre) < keep_object) return false;
  } else if (keep_object > 0.0 && (contains(r.object_outline, p) ||
                                   boundary_distance(r.object_outline, p) < keep_object)) {
    return false;
  }
  for (const Polygon& o : r.obstacles)
    if (contains(o, p) || boundary_distance(o, p) < keep) return false;
  return true;
}
}  // namespace

bool robot_point_free(const RobotPlanRequest& r, Vec2 p) { return point_free(r, p, 0.0); }

bool robot_segment_free(const RobotPlanRequest& r, Vec2 a, Vec2 b) {
  const int n = std::max(1, static_cast<int>(std::ceil(norm(b - a) / 0.005)));
  for (int i = 0; i <= n; ++i)
    if (!point_free(r, a + (b - a) * (static_cast<double>(i) / n), 0.0)) return false;
  return true;
}

RobotPlanResult plan_robot_path(const RobotPlanRequest& r) {
  quiet_once();
  RobotPlanResult res;
  const double keep_object = object_keep(r);
  if (!point_free(r, r.start, keep_object)) {
    res.why = "the robot's start is within its margin of an obstacle or off the table";
    return res;
  }
  if (!point_free(r, r.goal, keep_object)) {
    res.why = "the robot's goal is within its margin of an obstacle or off the table";
    return res;
  }
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  bound_to_table(*space, r.table_size, r.seed, false);
  og::SimpleSetup ss(space);
  const ob::SpaceInformationPtr si = ss.getSpaceInformation();
  auto at = [](const ob::State* s) {
    const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
    return Vec2{v->values[0], v->values[1]};
  };
  ss.setStateValidityChecker(
      [&r, keep_object, at](const ob::State* s) { return point_free(r, at(s), keep_object); });
  // Half the thinnest obstacle, as for the object's way, but never below 2 mm.
  double step = r.radius;
  for (const Polygon& o : r.obstacles) step = std::min(step, thickness(o));
  si->setStateValidityCheckingResolution(std::max(0.5 * step, 0.002) / si->getMaximumExtent());
  ob::ScopedState<> start(space), goal(space);
  start[0] = r.start.x, start[1] = r.start.y;
  goal[0] = r.goal.x, goal[1] = r.goal.y;
  ss.setStartAndGoalStates(start, goal);
  ss.setPlanner(std::make_shared<SeededRRTConnect>(si, sub_seed(r.seed, 1)));
  if (ss.solve(ob::IterationTerminationCondition(r.iterations)) !=
      ob::PlannerStatus::EXACT_SOLUTION) {
    res.why = "no way for the robot found in " + std::to_string(r.iterations) + " iterations";
    return res;
  }
  og::PathGeometric path = ss.getSolutionPath();
  SeededSimplifier(si, ss.getProblemDefinition()->getGoal(), nullptr, sub_seed(r.seed, 2))
      .simplifyMax(path);
  for (size_t i = 0; i < path.getStateCount(); ++i) res.path.push_back(at(path.getState(i)));
  res.found = true;
  return res;
}

}  // namespace pushbench
