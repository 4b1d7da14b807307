#include "engine/plan/planner.h"

#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/base/terminationconditions/IterationTerminationCondition.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>

namespace pushbench {

namespace ob = ompl::base;
namespace og = ompl::geometric;

const char* plan_status_name(PlanStatus s) {
  switch (s) {
    case PlanStatus::kFound:
      return "found";
    case PlanStatus::kNoPath:
      return "no_path";
    case PlanStatus::kStartBlocked:
      return "start_blocked";
    case PlanStatus::kGoalBlocked:
      return "goal_blocked";
  }
  return "?";
}

namespace {

double segment_distance(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  auto point_segment = [](Vec2 p, Vec2 s0, Vec2 s1) {
    const Vec2 e = s1 - s0;
    const double len2 = dot(e, e);
    const double t = len2 > 0.0 ? std::clamp(dot(p - s0, e) / len2, 0.0, 1.0) : 0.0;
    return norm(p - (s0 + e * t));
  };
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  if (((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0 && d3 != 0 && d4 != 0)
    return 0.0;  // proper crossing
  return std::min({point_segment(a, c, d), point_segment(b, c, d), point_segment(c, a, b),
                   point_segment(d, a, b)});
}

/// 0 when the polygons overlap (or touch), else the least distance between their outlines.
double polygon_distance(const Polygon& p, const Polygon& q) {
  if (contains(q, p[0]) || contains(p, q[0])) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < p.size(); ++i)
    for (size_t j = 0; j < q.size(); ++j)
      best = std::min(best,
                      segment_distance(p[i], p[(i + 1) % p.size()], q[j], q[(j + 1) % q.size()]));
  return best;
}

/// About the thickness of a polygon (m): twice its area over its perimeter (a w x h rectangle
/// gives wh/(w+h), near w for a thin wall).
double thickness(const Polygon& p) {
  double perimeter = 0.0;
  for (size_t i = 0; i < p.size(); ++i) perimeter += norm(p[(i + 1) % p.size()] - p[i]);
  return perimeter > 0.0 ? 2.0 * std::abs(signed_area(p)) / perimeter : 0.0;
}

Pose2 pose_of(const ob::State* s) {
  const auto* se2 = s->as<ob::SE2StateSpace::StateType>();
  return {{se2->getX(), se2->getY()}, se2->getYaw()};
}

void seed_once(uint32_t seed) {
  // OMPL's seed is global and takes effect only before its first random number generator.
  static std::once_flag once;
  std::call_once(once, [seed] {
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    ompl::RNG::setSeed(seed);
  });
}

}  // namespace

namespace {
/// Least distance from a posed footprint to the obstacles, stopping early once it is below
/// `enough` (the validity check needs only to know that).
double clearance_of(const PlanRequest& r, const Polygon& f, double enough) {
  double best = std::numeric_limits<double>::infinity();
  for (const Polygon& o : r.obstacles) {
    best = std::min(best, polygon_distance(f, o));
    if (best < enough) break;
  }
  return best;
}
}  // namespace

double footprint_clearance(const PlanRequest& r, const Pose2& X_WO) {
  return clearance_of(r, transformed(r.footprint, X_WO), 0.0);
}

bool footprint_valid(const PlanRequest& r, const Pose2& X_WO) {
  const Polygon f = transformed(r.footprint, X_WO);
  for (Vec2 v : f)
    if (std::abs(v.x) > 0.5 * r.table_size.x || std::abs(v.y) > 0.5 * r.table_size.y) return false;
  return clearance_of(r, f, r.clearance) >= r.clearance;
}

PlanResult plan_object_path(const PlanRequest& r) {
  seed_once(r.seed);
  PlanResult res;
  // The motion check's step: below the thinnest obstacle, the clearance and the object itself,
  // so that no wall is stepped over (OMPL's default of 1 % of the space is 2 cm here).
  double step = std::min(r.clearance, thickness(r.footprint));
  for (const Polygon& o : r.obstacles) step = std::min(step, thickness(o));
  step = std::max(0.5 * step, 0.002);
  res.resolution = step;
  if (!footprint_valid(r, r.start)) {
    res.status = PlanStatus::kStartBlocked;
    res.why = "the object's start pose is within the clearance of an obstacle or off the table";
    return res;
  }
  auto space = std::make_shared<ob::SE2StateSpace>();
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, -0.5 * r.table_size.x);
  bounds.setHigh(0, 0.5 * r.table_size.x);
  bounds.setLow(1, -0.5 * r.table_size.y);
  bounds.setHigh(1, 0.5 * r.table_size.y);
  space->setBounds(bounds);
  og::SimpleSetup ss(space);
  const ob::SpaceInformationPtr si = ss.getSpaceInformation();
  ss.setStateValidityChecker([&r](const ob::State* s) { return footprint_valid(r, pose_of(s)); });
  si->setStateValidityCheckingResolution(step / si->getMaximumExtent());
  ob::ScopedState<ob::SE2StateSpace> start(space);
  start->setXY(r.start.p.x, r.start.p.y);
  start->setYaw(r.start.theta);
  // The goal is a position: every heading there that the footprint fits is a goal state.
  auto goals = std::make_shared<ob::GoalStates>(si);
  for (int k = 0; k < std::max(1, r.goal_headings); ++k) {
    const double yaw = wrap_angle(r.start.theta + 2.0 * kPi * k / std::max(1, r.goal_headings));
    if (!footprint_valid(r, {r.goal, yaw})) continue;
    ob::ScopedState<ob::SE2StateSpace> g(space);
    g->setXY(r.goal.x, r.goal.y);
    g->setYaw(yaw);
    space->enforceBounds(g.get());  // OMPL's SO(2) takes pi itself as out of bounds
    goals->addState(g);
  }
  if (goals->getStateCount() == 0) {
    res.status = PlanStatus::kGoalBlocked;
    res.why = "the object does not fit at the goal, at any of " + std::to_string(r.goal_headings) +
              " headings, with the clearance";
    return res;
  }
  space->enforceBounds(start.get());
  ss.setStartState(start);
  ss.setGoal(goals);
  ss.setPlanner(std::make_shared<og::RRTConnect>(si));
  const ob::PlannerStatus st = ss.solve(ob::IterationTerminationCondition(r.iterations));
  if (st != ob::PlannerStatus::EXACT_SOLUTION) {
    res.status = PlanStatus::kNoPath;
    res.why = "no way found in " + std::to_string(r.iterations) + " planner iterations";
    return res;
  }
  ss.simplifySolution();
  og::PathGeometric path = ss.getSolutionPath();
  res.status = PlanStatus::kFound;
  res.min_clearance = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < path.getStateCount(); ++i) {
    const Pose2 X = pose_of(path.getState(i));
    if (!res.path.empty()) res.length += norm(X.p - res.path.back().p);
    res.path.push_back(X);
  }
  // The clearance along the whole path, at the motion check's step.
  og::PathGeometric dense = path;
  dense.interpolate(std::max<unsigned>(2, static_cast<unsigned>(res.length / step) + 2));
  for (size_t i = 0; i < dense.getStateCount(); ++i)
    res.min_clearance =
        std::min(res.min_clearance, footprint_clearance(r, pose_of(dense.getState(i))));
  return res;
}

}  // namespace pushbench
