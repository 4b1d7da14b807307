#include "engine/plan/planner.h"

#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/objectives/StateCostIntegralObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/base/terminationconditions/IterationTerminationCondition.h>
#include <ompl/geometric/PathSimplifier.h>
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

/// 0 when the polygons overlap (or touch), else the least distance between their outlines.
/// Two segments that do not cross are as far apart as the nearest of their ends to the other
/// segment, so each polygon's vertices against the other's edges cover every pair. Squared
/// distances and one square root at the end: the validity check runs this per state.
double polygon_distance(const Polygon& p, const Polygon& q) {
  if (contains(q, p[0]) || contains(p, q[0])) return 0.0;
  double best2 = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < p.size(); ++i) {
    const Vec2 a = p[i], b = p[(i + 1) % p.size()];
    for (size_t j = 0; j < q.size(); ++j) {
      const Vec2 c = q[j], d = q[(j + 1) % q.size()];
      const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
      const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
      if (((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0 && d3 != 0 &&
          d4 != 0)
        return 0.0;  // a proper crossing
      best2 = std::min({best2, segment_distance2(c, d, a), segment_distance2(a, b, c)});
    }
  }
  return std::sqrt(best2);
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

void quiet_once() {
  static std::once_flag once;
  std::call_once(once, [] { ompl::msg::setLogLevel(ompl::msg::LOG_WARN); });
}

// Determinism: OMPL seeds every generator it makes from one process-wide sequence, so a query's
// draws would depend on how many queries (in any thread) came before it. Each query here seeds
// the planner's, the simplifier's and the sampler's generators from its own seed instead.

/// Uniform and near samples of (x, y) in the bounds and, for SE(2), of the heading.
class SeededSampler : public ob::StateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, uint32_t seed, bool se2)
      : ob::StateSampler(space), se2_(se2) {
    rng_.setLocalSeed(seed);
  }
  void sampleUniform(ob::State* s) override {
    const ob::RealVectorBounds& b = bounds();
    set(s, rng_.uniformReal(b.low[0], b.high[0]), rng_.uniformReal(b.low[1], b.high[1]),
        se2_ ? rng_.uniformReal(-kPi, kPi) : 0.0);
  }
  void sampleUniformNear(ob::State* s, const ob::State* near, double d) override {
    const Pose2 n = get(near);
    set(s, n.p.x + rng_.uniformReal(-d, d), n.p.y + rng_.uniformReal(-d, d),
        se2_ ? n.theta + rng_.uniformReal(-d, d) : 0.0);
    space_->enforceBounds(s);
  }
  void sampleGaussian(ob::State* s, const ob::State* mean, double sd) override {
    const Pose2 m = get(mean);
    set(s, rng_.gaussian(m.p.x, sd), rng_.gaussian(m.p.y, sd),
        se2_ ? rng_.gaussian(m.theta, sd) : 0.0);
    space_->enforceBounds(s);
  }

 private:
  const ob::RealVectorBounds& bounds() const {
    return se2_ ? space_->as<ob::SE2StateSpace>()->getBounds()
                : space_->as<ob::RealVectorStateSpace>()->getBounds();
  }
  Pose2 get(const ob::State* s) const {
    if (se2_) return pose_of(s);
    const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
    return {{v->values[0], v->values[1]}, 0.0};
  }
  void set(ob::State* s, double x, double y, double yaw) const {
    if (se2_) {
      auto* q = s->as<ob::SE2StateSpace::StateType>();
      q->setXY(x, y);
      q->setYaw(wrap_angle(yaw));
    } else {
      auto* v = s->as<ob::RealVectorStateSpace::StateType>();
      v->values[0] = x;
      v->values[1] = y;
    }
  }
  bool se2_;
};

class SeededRRTConnect : public og::RRTConnect {
 public:
  SeededRRTConnect(const ob::SpaceInformationPtr& si, uint32_t seed) : og::RRTConnect(si) {
    rng_.setLocalSeed(seed);
  }
};

class SeededSimplifier : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, const ob::GoalPtr& goal,
                   const ob::OptimizationObjectivePtr& obj, uint32_t seed)
      : og::PathSimplifier(si, goal, obj) {
    rng_.setLocalSeed(seed);
  }
};

/// Seeds of one query's three generators, from its seed (never 0: OMPL takes 0 as "unset").
uint32_t sub_seed(uint32_t seed, uint32_t k) {
  uint64_t z = (static_cast<uint64_t>(seed) << 2 | k) + 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return static_cast<uint32_t>((z ^ (z >> 31)) | 1u);
}

/// The table's bounds on a space's (x, y), and the query's seeded sampler.
template <class Space>
void bound_to_table(Space& space, Vec2 table, uint32_t seed, bool se2) {
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, -0.5 * table.x);
  bounds.setHigh(0, 0.5 * table.x);
  bounds.setLow(1, -0.5 * table.y);
  bounds.setHigh(1, 0.5 * table.y);
  space.setBounds(bounds);
  space.setStateSamplerAllocator([s = sub_seed(seed, 0), se2](const ob::StateSpace* sp) {
    return std::make_shared<SeededSampler>(sp, s, se2);
  });
}

}  // namespace

namespace {
struct Box {
  Vec2 lo, hi;  // m
};
Box box_of(const Polygon& p) {
  Box b{p[0], p[0]};
  for (Vec2 v : p) {
    b.lo = {std::min(b.lo.x, v.x), std::min(b.lo.y, v.y)};
    b.hi = {std::max(b.hi.x, v.x), std::max(b.hi.y, v.y)};
  }
  return b;
}
/// A lower bound of the distance between two polygons: that of their bounding boxes (m).
double box_distance(const Box& a, const Box& b) {
  const double dx = std::max({0.0, a.lo.x - b.hi.x, b.lo.x - a.hi.x});
  const double dy = std::max({0.0, a.lo.y - b.hi.y, b.lo.y - a.hi.y});
  return std::hypot(dx, dy);
}

/// Least distance from a posed footprint to the obstacles, up to `cap` (an obstacle whose
/// bounding box is `cap` away is not measured), stopping early once it is below `enough` (the
/// validity check needs only to know that).
double clearance_of(const PlanRequest& r, const Polygon& f, double enough,
                    double cap = std::numeric_limits<double>::infinity()) {
  double best = cap;
  const Box fb = box_of(f);
  for (const Polygon& o : r.obstacles) {
    if (box_distance(fb, box_of(o)) >= best) continue;
    best = std::min(best, polygon_distance(f, o));
    if (best < enough) break;
  }
  return best;
}

}  // namespace

double footprint_clearance(const PlanRequest& r, const Pose2& X_WO) {
  return clearance_of(r, transformed(r.footprint, X_WO), 0.0);
}

double point_edge_margin(const PlanRequest& r, Vec2 p) {
  return std::min(0.5 * r.table_size.x - std::abs(p.x), 0.5 * r.table_size.y - std::abs(p.y));
}

namespace {
/// Least distance from the posed footprint to the table's edge (m), negative where it overhangs.
double edge_margin(const PlanRequest& r, const Polygon& f) {
  double m = std::numeric_limits<double>::infinity();
  for (Vec2 v : f) m = std::min(m, point_edge_margin(r, v));
  return m;
}
/// Distance from `p` to the nearest obstacle (m; 0 inside one).
double point_clearance(const PlanRequest& r, Vec2 p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Polygon& o : r.obstacles)
    best = std::min(best, contains(o, p) ? 0.0 : boundary_distance(o, p));
  return best;
}
bool valid_at(const PlanRequest& r, const Pose2& X_WO, double clearance, double edge) {
  const Polygon f = transformed(r.footprint, X_WO);
  if (edge_margin(r, f) < edge) return false;
  return clearance_of(r, f, clearance, clearance) >= clearance;
}
}  // namespace

double footprint_edge_margin(const PlanRequest& r, const Pose2& X_WO) {
  return edge_margin(r, transformed(r.footprint, X_WO));
}

bool footprint_valid(const PlanRequest& r, const Pose2& X_WO) {
  return valid_at(r, X_WO, r.clearance, r.edge_clearance);
}

namespace {
/// Path length weighted up near obstacles: cost per metre 1 + w (1 - c / (clearance + prefer))
/// for a footprint clearance c below clearance + prefer. A state cost integral, so that OMPL's
/// simplifier weighs a shortcut by it.
class ClearanceCost : public ob::StateCostIntegralObjective {
 public:
  ClearanceCost(const ob::SpaceInformationPtr& si, const PlanRequest& r)
      : ob::StateCostIntegralObjective(si, true), r_(r) {}
  ob::Cost stateCost(const ob::State* s) const override {
    const Polygon f = transformed(r_.footprint, pose_of(s));
    const double soft = r_.clearance + r_.prefer, soft_edge = r_.edge_clearance + r_.prefer;
    const double near = std::max(std::max(0.0, 1.0 - clearance_of(r_, f, 0.0, soft) / soft),
                                 std::max(0.0, 1.0 - edge_margin(r_, f) / soft_edge));
    return ob::Cost(1.0 + r_.clearance_weight * near);
  }

 private:
  const PlanRequest& r_;
};
}  // namespace

PlanResult plan_object_path(const PlanRequest& r) {
  quiet_once();
  PlanResult res;
  // The motion check's step: below the thinnest obstacle, the clearance and the object itself,
  // so that no wall is stepped over (OMPL's default of 1 % of the space is 2 cm here).
  double step = std::min(r.clearance, thickness(r.footprint));
  for (const Polygon& o : r.obstacles) step = std::min(step, thickness(o));
  step = std::max(0.5 * step, 0.002);
  res.resolution = step;
  // With a ramp, the start needs only to be off the obstacles, and may overhang the table's
  // edge as far as it does (the marker on the table is what counts as on the table).
  const double start_clearance = footprint_clearance(r, r.start);
  const double start_edge = edge_margin(r, transformed(r.footprint, r.start));
  const bool ramp =
      r.start_ramp > 0.0 && (start_clearance < r.clearance || start_edge < r.edge_clearance);
  if (!valid_at(r, r.start, ramp ? 0.0 : r.clearance,
                ramp ? std::min(start_edge, r.edge_clearance) : r.edge_clearance)) {
    res.status = PlanStatus::kStartBlocked;
    res.why = "the object's start pose is within the clearance of an obstacle or the table's edge";
    return res;
  }
  auto space = std::make_shared<ob::SE2StateSpace>();
  bound_to_table(*space, r.table_size, r.seed, true);
  og::SimpleSetup ss(space);
  const ob::SpaceInformationPtr si = ss.getSpaceInformation();
  // The spin disk: the footprint's bounding circle about the marker (the bound-all circle's),
  // kept spin_clearance from obstacles and edge_clearance from the table's edge (a way squeezed
  // between the two leaves the learned pushes' lateral error no room). About the marker, where
  // the pushes turn the object, not its centroid (docs/RESULTS.md, "what was tried").
  const double bound = bounding_radius(r.footprint, {0.0, 0.0});  // m
  const bool spin = r.spin_clearance > 0.0 && !r.obstacles.empty();
  // Near the start and the goal, where the disk may not be clear, what is asked grows from what
  // they have.
  const double spin_rate = r.start_ramp > 0.0 ? r.start_ramp : 0.5;  // m per m
  const auto ramped = [&r, spin_rate](double full, double at_start, double at_goal, Vec2 p) {
    return std::min(
        {full, at_start + spin_rate * norm(p - r.start.p), at_goal + spin_rate * norm(p - r.goal)});
  };
  const double obstacle_start = point_clearance(r, r.start.p),
               obstacle_goal = point_clearance(r, r.goal);
  const double edge_start = point_edge_margin(r, r.start.p),
               edge_goal = point_edge_margin(r, r.goal);
  ss.setStateValidityChecker([&, ramp, start_clearance, start_edge](const ob::State* s) {
    const Pose2 X = pose_of(s);
    if (spin) {
      if (point_clearance(r, X.p) <
          ramped(bound + r.spin_clearance, obstacle_start, obstacle_goal, X.p))
        return false;
      if (point_edge_margin(r, X.p) < ramped(bound + r.edge_clearance, edge_start, edge_goal, X.p))
        return false;
    }
    if (!ramp) return valid_at(r, X, r.clearance, r.edge_clearance);
    // The clearances asked for grow with the distance from the start.
    const double grown = r.start_ramp * norm(X.p - r.start.p);
    return valid_at(r, X, std::min(r.clearance, start_clearance + grown),
                    std::min(r.edge_clearance, start_edge + grown));
  });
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
  if (r.clearance_weight > 0.0 && !r.obstacles.empty())
    ss.setOptimizationObjective(std::make_shared<ClearanceCost>(si, r));
  ss.setPlanner(std::make_shared<SeededRRTConnect>(si, sub_seed(r.seed, 1)));
  const ob::PlannerStatus st = ss.solve(ob::IterationTerminationCondition(r.iterations));
  if (st != ob::PlannerStatus::EXACT_SOLUTION) {
    res.status = PlanStatus::kNoPath;
    res.why = "no way found in " + std::to_string(r.iterations) + " planner iterations";
    return res;
  }
  // Simplified with the clearance-aware objective: a shortcut is taken only where it costs less.
  og::PathGeometric path = ss.getSolutionPath();
  {
    SeededSimplifier ps(si, goals, ss.getProblemDefinition()->getOptimizationObjective(),
                        sub_seed(r.seed, 2));
    if (ss.getProblemDefinition()->hasOptimizationObjective()) {
      // One pass of each, not simplifyMax: the objective's cost integrals are dear, and the
      // path's shape is settled after the first shortcuts.
      ps.reduceVertices(path);
      ps.shortcutPath(path);
    } else {
      ps.simplifyMax(path);
    }
  }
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
  double sum = 0.0;
  for (size_t i = 0; i < dense.getStateCount(); ++i) {
    const double c = footprint_clearance(r, pose_of(dense.getState(i)));
    res.min_clearance = std::min(res.min_clearance, c);
    sum += std::min(c, 0.5);
  }
  res.mean_clearance = sum / static_cast<double>(dense.getStateCount());
  return res;
}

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
  if (std::abs(p.x) > 0.5 * r.table_size.x - r.radius ||
      std::abs(p.y) > 0.5 * r.table_size.y - r.radius)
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
