#include "engine/plan/planner.h"

#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/objectives/StateCostIntegralObjective.h>
#include <ompl/base/terminationconditions/IterationTerminationCondition.h>
#include <ompl/geometric/SimpleSetup.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/plan/clearance.h"
#include "engine/plan/seeded_ompl.h"

namespace pushbench {

using namespace plan_detail;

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

namespace {

/// The motion check's step (m): below the thinnest obstacle, the clearance and the object itself,
/// so that no wall is stepped over (OMPL's default of 1 % of the space is 2 cm here).
double motion_step(const PlanRequest& r) {
  double step = std::min(r.clearance, thickness(r.footprint));
  for (const Polygon& o : r.obstacles) step = std::min(step, thickness(o));
  for (const Polygon& b : r.barriers) step = std::min(step, thickness(b));
  return std::max(0.5 * step, 0.002);
}

/// What the start has and, with a ramp, may keep: with a ramp the start needs only to be off the
/// obstacles, and may overhang the table's edge as far as it does (the marker on the table is
/// what counts as on the table).
struct StartMargins {
  double clearance = 0.0;  // m, the footprint's from the obstacles at the start
  double edge = 0.0;       // m, from the table's edge
  bool ramp = false;       // the start lacks the full clearances and a ramp is asked for
  explicit StartMargins(const PlanRequest& r)
      : clearance(footprint_clearance(r, r.start)),
        edge(edge_margin(r, transformed(r.footprint, r.start))),
        ramp(r.start_ramp > 0.0 && (clearance < r.clearance || edge < r.edge_clearance)) {}
  bool blocked(const PlanRequest& r) const {
    return !valid_at(r, r.start, ramp ? 0.0 : r.clearance,
                     ramp ? std::min(edge, r.edge_clearance) : r.edge_clearance);
  }
};

}  // namespace

std::vector<double> goal_yaws(const PlanRequest& r) {
  if (r.goal_heading) return {wrap_angle(*r.goal_heading)};
  const int n = std::max(1, r.goal_headings);
  std::vector<double> out;
  for (int k = 0; k < n; ++k) out.push_back(wrap_angle(2.0 * kPi * k / n));
  return out;
}

bool goal_relaxed(const PlanRequest& r) {
  if (r.goal_clearance < 0.0) return false;
  for (double yaw : goal_yaws(r))
    if (footprint_valid(r, {r.goal, yaw})) return false;
  return true;
}

namespace {
std::string millimetres(double m) {
  return std::to_string(static_cast<int>(std::lround(m * 1000.0))) + " mm";
}
}  // namespace

std::string goal_fit_problem(const PlanRequest& r) {
  const bool relaxed = goal_relaxed(r);
  for (double yaw : goal_yaws(r))
    if (relaxed ? valid_at(r, {r.goal, yaw}, r.goal_clearance, r.goal_clearance)
                : footprint_valid(r, {r.goal, yaw}))
      return "";
  const std::string headings =
      r.goal_heading ? "at the goal's heading"
                     : "at any of " + std::to_string(std::max(1, r.goal_headings)) + " headings";
  const std::string clear =
      r.goal_clearance >= 0.0
          ? millimetres(r.goal_clearance) + " clear of the walls, boxes and the table's edge"
          : millimetres(r.clearance) + " clear of the walls and boxes and " +
                millimetres(r.edge_clearance) + " of the table's edge";
  return "the object does not fit at the goal " + headings + " with " + clear;
}

namespace {

/// The planner's validity check of a marker pose: the footprint keeps its clearances (grown
/// from the start's and, where relaxed, the goal's along a ramp) and, with a spin clearance, the
/// marker keeps the spin disk clear.
class ObjectValidity {
 public:
  ObjectValidity(const PlanRequest& r, const StartMargins& start, bool goal_relaxed)
      : r_(r),
        start_(start),
        goal_relaxed_(goal_relaxed),
        // The spin disk: the footprint's bounding circle about the marker (the bound-all
        // circle's), kept spin_clearance from obstacles and edge_clearance from the table's
        // edge (a way squeezed between the two leaves the learned pushes' lateral error no
        // room). About the marker, where the pushes turn the object, not its centroid
        // (docs/RESULTS.md, "what was tried").
        bound_(bounding_radius(r.footprint, {0.0, 0.0})),
        spin_(r.spin_clearance > 0.0 && !r.obstacles.empty()),
        // Near the start and the goal, where the disk may not be clear, what is asked grows
        // from what they have.
        spin_rate_(r.start_ramp > 0.0 ? r.start_ramp : 0.5),
        obstacle_start_(point_clearance(r, r.start.p)),
        obstacle_goal_(point_clearance(r, r.goal)),
        edge_start_(point_edge_margin(r, r.start.p)),
        edge_goal_(point_edge_margin(r, r.goal)) {}

  bool operator()(const Pose2& X) const {
    for (const Polygon& b : r_.barriers)
      if (contains(b, X.p)) return false;
    if (spin_) {
      if (point_clearance(r_, X.p) <
          ramped(bound_ + r_.spin_clearance, obstacle_start_, obstacle_goal_, X.p))
        return false;
      if (point_edge_margin(r_, X.p) <
          ramped(bound_ + r_.edge_clearance, edge_start_, edge_goal_, X.p))
        return false;
    }
    double clearance = r_.clearance, edge = r_.edge_clearance;  // m
    if (start_.ramp) {  // the clearances asked for grow with the distance from the start
      const double grown = r_.start_ramp * norm(X.p - r_.start.p);
      clearance = std::min(clearance, start_.clearance + grown);
      edge = std::min(edge, start_.edge + grown);
    }
    if (goal_relaxed_) {  // and towards a goal beside a wall, from the goal's
      const double grown = r_.goal_clearance + spin_rate_ * norm(X.p - r_.goal);
      clearance = std::min(clearance, grown);
      edge = std::min(edge, grown);
    }
    return valid_at(r_, X, clearance, edge);
  }

 private:
  double ramped(double full, double at_start, double at_goal, Vec2 p) const {
    return std::min({full, at_start + spin_rate_ * norm(p - r_.start.p),
                     at_goal + spin_rate_ * norm(p - r_.goal)});
  }
  const PlanRequest& r_;
  const StartMargins start_;
  const bool goal_relaxed_;  // the goal is approached with PlanRequest::goal_clearance
  const double bound_;       // m, the footprint's radius about the marker
  const bool spin_;          // the spin disk is checked
  const double spin_rate_;   // m per m
  const double obstacle_start_, obstacle_goal_;  // m, the marker's clearance there
  const double edge_start_, edge_goal_;          // m, the marker's edge margin there
};

/// The goal is a position: every heading there that the footprint fits is a goal state.
std::shared_ptr<ob::GoalStates> goal_states(const PlanRequest& r, bool relaxed,
                                            const std::shared_ptr<ob::SE2StateSpace>& space,
                                            const ob::SpaceInformationPtr& si) {
  auto goals = std::make_shared<ob::GoalStates>(si);
  for (double yaw : goal_yaws(r)) {
    if (relaxed ? !valid_at(r, {r.goal, yaw}, r.goal_clearance, r.goal_clearance)
                : !footprint_valid(r, {r.goal, yaw}))
      continue;
    ob::ScopedState<ob::SE2StateSpace> g(space);
    g->setXY(r.goal.x, r.goal.y);
    g->setYaw(yaw);
    space->enforceBounds(g.get());  // OMPL's SO(2) takes pi itself as out of bounds
    goals->addState(g);
  }
  return goals;
}

/// Simplified with the clearance-aware objective: a shortcut is taken only where it costs less.
void simplify(og::SimpleSetup& ss, const ob::GoalPtr& goals, uint32_t seed,
              og::PathGeometric& path) {
  SeededSimplifier ps(ss.getSpaceInformation(), goals,
                      ss.getProblemDefinition()->getOptimizationObjective(), seed);
  if (ss.getProblemDefinition()->hasOptimizationObjective()) {
    // One pass of each, not simplifyMax: the objective's cost integrals are dear, and the path's
    // shape is settled after the first shortcuts.
    ps.reduceVertices(path);
    ps.shortcutPath(path);
  } else {
    ps.simplifyMax(path);
  }
}

/// The path's poses, its length and its clearance along the whole way, at the motion check's step.
void measure(const PlanRequest& r, const og::PathGeometric& path, PlanResult& res) {
  res.min_clearance = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < path.getStateCount(); ++i) {
    const Pose2 X = pose_of(path.getState(i));
    if (!res.path.empty()) res.length += norm(X.p - res.path.back().p);
    res.path.push_back(X);
  }
  og::PathGeometric dense = path;
  dense.interpolate(std::max<unsigned>(2, static_cast<unsigned>(res.length / res.resolution) + 2));
  double sum = 0.0;
  for (size_t i = 0; i < dense.getStateCount(); ++i) {
    const double c = footprint_clearance(r, pose_of(dense.getState(i)));
    res.min_clearance = std::min(res.min_clearance, c);
    sum += std::min(c, 0.5);
  }
  res.mean_clearance = sum / static_cast<double>(dense.getStateCount());
}

}  // namespace

PlanResult plan_object_path(const PlanRequest& r) {
  quiet_once();
  PlanResult res;
  res.resolution = motion_step(r);
  const StartMargins start_margins(r);
  if (start_margins.blocked(r)) {
    res.status = PlanStatus::kStartBlocked;
    res.why = start_margins.ramp
                  ? "the object where it lies overlaps an obstacle or overhangs the table's edge"
                  : "the object where it lies is nearer than " + millimetres(r.clearance) +
                        " to an obstacle or " + millimetres(r.edge_clearance) +
                        " to the table's edge";
    return res;
  }
  auto space = std::make_shared<ob::SE2StateSpace>();
  bound_to_table(*space, r.table_size, r.seed, true);
  og::SimpleSetup ss(space);
  const ob::SpaceInformationPtr si = ss.getSpaceInformation();
  const bool relaxed = goal_relaxed(r);
  ss.setStateValidityChecker([valid = ObjectValidity(r, start_margins, relaxed)](
                                 const ob::State* s) { return valid(pose_of(s)); });
  si->setStateValidityCheckingResolution(res.resolution / si->getMaximumExtent());
  const std::shared_ptr<ob::GoalStates> goals = goal_states(r, relaxed, space, si);
  if (goals->getStateCount() == 0) {
    res.status = PlanStatus::kGoalBlocked;
    res.why = goal_fit_problem(r);
    return res;
  }
  ob::ScopedState<ob::SE2StateSpace> start(space);
  start->setXY(r.start.p.x, r.start.p.y);
  start->setYaw(r.start.theta);
  space->enforceBounds(start.get());
  ss.setStartState(start);
  ss.setGoal(goals);
  if (r.clearance_weight > 0.0 && !r.obstacles.empty())
    ss.setOptimizationObjective(std::make_shared<ClearanceCost>(si, r));
  ss.setPlanner(std::make_shared<SeededRRTConnect>(si, sub_seed(r.seed, 1)));
  if (ss.solve(ob::IterationTerminationCondition(r.iterations)) !=
      ob::PlannerStatus::EXACT_SOLUTION) {
    res.status = PlanStatus::kNoPath;
    res.why = "no way found in " + std::to_string(r.iterations) + " planner iterations";
    return res;
  }
  og::PathGeometric path = ss.getSolutionPath();
  simplify(ss, goals, sub_seed(r.seed, 2), path);
  res.status = PlanStatus::kFound;
  measure(r, path, res);
  return res;
}

}  // namespace pushbench
