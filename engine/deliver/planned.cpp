#include "engine/deliver/planned.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <variant>

namespace pushbench {

namespace {
constexpr int kGoalHeadings = 16;  // headings tried at the goal
}  // namespace

PlanRequest way_request(Vec2 table_size, const std::vector<Polygon>& obstacles,
                        const Polygon& footprint, const Pose2& start, Vec2 goal) {
  PlanRequest r;
  r.start = start;
  r.goal = goal;
  r.footprint = footprint;
  r.table_size = table_size;
  r.obstacles = obstacles;
  r.goal_headings = kGoalHeadings;
  // An object already nearer an obstacle than the clearance (pushed there, or started there)
  // is planned for with a clearance that grows as it leaves.
  r.clearance = kPlanClearance;
  r.start_ramp = kStartRamp;
  r.goal_clearance = kGoalClearance;
  return r;
}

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

namespace {

constexpr int kMaxPlans = 40;             // plans in one delivery before it gives up as stuck
constexpr unsigned kIterations = 20000;   // planner iterations per query (PlanRequest)
constexpr double kSpacing = 0.10;         // m between sub-goals along the path
constexpr double kCoarseRadius = 0.04;    // m: an intermediate sub-goal counts as reached
constexpr double kCorridor = 0.10;        // m: the object has strayed farther off the path
constexpr double kKeepInside = 0.6;       // the corridor's part the candidate pushes aim within
constexpr double kKeepClear = 0.5;        // and the clearance's part they aim to keep
constexpr long kObstacleCheckTicks = 15;  // twice a second is often enough for a change
// An intermediate sub-goal asks for the way's heading where the next kHeadingWindow of
// sub-goals hold a tight place (one where some of 8 headings leaves less than kTightClear of
// the clearance), as a soft goal: the queries ask for the rotation, the leg is judged on
// position. Elsewhere the way's heading is the planner's random choice, and steering it
// everywhere slowed the long objects (scissors) to timeouts.
constexpr double kHeadingWindow = 0.3;  // m
constexpr double kTightClear = 0.5;

enum class Leave { kNo, kReached, kStrayed, kObstacles, kClosing };

/// One planned delivery as it runs: ways planned, legs pushed along them, plans again.
class PlannedDelivery {
 public:
  PlannedDelivery(Rig& rig, KernelRegression& reg, const DeliveryRequest& request,
                  const PlannedInputs& in, const std::function<void(const PushSample&)>& on_push)
      : rig_(rig),
        reg_(reg),
        rq_(request),
        in_(in),
        on_push_(on_push),
        scene_(rig.scene()),
        goal_(request.goal.position),
        t0_(rig.time()),
        touch0_(rig.obstacle_contact_time()),
        obstacles_(current_obstacles()) {}

  DeliveryResult run();

 private:
  std::vector<Polygon> current_obstacles() const {
    return in_.obstacles ? in_.obstacles() : scene_.obstacles;
  }
  DeliveryResult finish(Outcome o);
  void absorb(const DeliveryResult& leg);
  PlanResult plan(const SettledPoses& s, int plans);
  /// Pushes along the way leg by leg; true when the way is to be planned again, an outcome
  /// when the delivery has ended.
  std::variant<bool, Outcome> follow(const PlanResult& plan);
  std::optional<double> leg_heading(const std::vector<Vec2>& goals,
                                    const std::vector<double>& goal_along, size_t i,
                                    const PlanResult& plan) const;

  Rig& rig_;
  KernelRegression& reg_;
  const DeliveryRequest& rq_;
  const PlannedInputs& in_;
  const std::function<void(const PushSample&)>& on_push_;
  const SceneDef& scene_;
  const Vec2 goal_;                 // W (m)
  const double t0_, touch0_;        // s
  std::vector<Polygon> obstacles_;  // as the delivery knows them
  DeliveryResult res_;
  PlanRequest req_;
  bool closing_before_ = false;  // the last leg ended with the object closing on an obstacle
  UnreachedStances unreached_;   // the legs' stances out of reach, kept across legs and plans
  PlanResult last_way_;          // the way the object was last on
};

DeliveryResult PlannedDelivery::finish(Outcome o) {
  res_.outcome = o;
  res_.time = rig_.time() - t0_;
  res_.touch_time = rig_.obstacle_contact_time() - touch0_;
  record_end(rq_.goal, rig_.state().X_WO, res_);
  return res_;
}

void PlannedDelivery::absorb(const DeliveryResult& leg) {
  res_.pushes += leg.pushes;
  res_.repositions += leg.repositions;
  res_.robot_plans += leg.robot_plans;
  res_.robot_path += leg.robot_path;
  res_.object_path += leg.object_path;
  for (Vec2 q : leg.object_track) res_.closest = std::min(res_.closest, norm(goal_ - q));
  if (rq_.record_track) {
    res_.robot_track.insert(res_.robot_track.end(), leg.robot_track.begin(), leg.robot_track.end());
    res_.object_track.insert(res_.object_track.end(), leg.object_track.begin(),
                             leg.object_track.end());
  }
}

/// A way from the settled pose: first one on which the object may turn freely with room round
/// it, in a quarter of the budget; where there is none, one on which it may still turn without
/// touching, in another quarter; where there is none of either (a gap the object passes only at
/// some headings), the plain way, once more with four times the budget when not found. Near the
/// goal, where no way is found, the straight way when it touches nothing.
PlanResult PlannedDelivery::plan(const SettledPoses& s, int plans) {
  req_ = way_request(scene_.table_size, obstacles_, in_.footprint, s.X_WO, goal_);
  PlanResult plan;
  const auto ask = [&](double spin, unsigned iterations, uint32_t seed) {
    req_.spin_clearance = spin;
    req_.iterations = iterations;
    req_.seed = seed;
    plan = in_.planner ? in_.planner(req_) : plan_object_path(req_);
  };
  const double spins[] = {kSpinClearance, kSpinClearanceTight};  // m
  for (uint32_t k = 0; k < 2 && !plan.found() && !obstacles_.empty(); ++k)
    ask(spins[k], std::max(1u, kIterations / 4),
        in_.seed + static_cast<uint32_t>(2 * plans) + 0x5000u + 0x1000u * k);
  for (int attempt = 0; attempt < 2 && !plan.found(); ++attempt) {
    ask(0.0, kIterations * (attempt == 0 ? 1 : 4),
        in_.seed + static_cast<uint32_t>(2 * plans + attempt));
    if (plan.status != PlanStatus::kNoPath) break;
  }
  // Pushed where the clearances leave no way (into the goal's pocket by the table's edge), the
  // goal is in reach, not beyond a way.
  if (!plan.found() && plan.status == PlanStatus::kNoPath &&
      norm(goal_ - s.X_WO.p) < kDirectRadius && straight_way_free(req_, s.X_WO, goal_)) {
    plan.status = PlanStatus::kFound;
    plan.path = {s.X_WO, Pose2{goal_, s.X_WO.theta}};
  }
  return plan;
}

/// The heading an intermediate leg asks for, softly: the way's, where it matters.
std::optional<double> PlannedDelivery::leg_heading(const std::vector<Vec2>& goals,
                                                   const std::vector<double>& goal_along, size_t i,
                                                   const PlanResult& plan) const {
  auto tight = [&](Vec2 g) {
    if (obstacles_.empty()) return false;
    for (int h = 0; h < 8; ++h)
      if (footprint_clearance(req_, Pose2{g, kPi * h / 4.0}) < kTightClear * kPlanClearance)
        return true;
    return false;
  };
  // At a tight place, the heading that fits there nearest to the object's own: the way's is
  // the planner's random choice, and turning the object far to reach it in a tight place sweeps
  // it over the table's edge or into a wall.
  const double now = rig_.state().X_WO.theta;  // rad
  // Within the guard of an obstacle (stopped there), no heading: the pushes that would turn the
  // object there press it against the obstacle, and the longest objects stayed so for minutes.
  if (!obstacles_.empty() && footprint_clearance(req_, rig_.state().X_WO) < kGuard)
    return std::nullopt;
  for (size_t j = i; j < goals.size() && goal_along[j] <= goal_along[i] + kHeadingWindow; ++j) {
    if (!tight(goals[j])) continue;
    for (int k = 0; k <= 16; ++k)
      for (double sign : {1.0, -1.0}) {
        const double h = wrap_angle(now + sign * kPi * k / 16.0);
        if (footprint_valid(req_, {goals[j], h})) return h;
        if (k == 0 || k == 16) break;
      }
    return heading_along(plan.path, goal_along[j]);
  }
  return std::nullopt;
}

std::variant<bool, Outcome> PlannedDelivery::follow(const PlanResult& plan) {
  std::vector<Vec2> path;
  for (const Pose2& X : plan.path) path.push_back(X.p);
  rig_.activity().path = path;
  const std::vector<Vec2> goals = sub_goals(path, kSpacing);
  std::vector<double> goal_along;  // arc length of each sub-goal (m)
  for (Vec2 g : goals) goal_along.push_back(project_on_path(path, g).along);
  bool replan = false;
  for (size_t i = 0; i < goals.size() && !replan; ++i) {
    const bool last = i + 1 == goals.size();
    Leave why = Leave::kNo;
    long checked = rig_.ticks();
    DeliveryLeg leg;
    leg.footprint = in_.footprint;
    // Stopped short of an obstacle, the robot stood where its pushes drove the object there:
    // the next leg starts from a stance chosen for it.
    leg.start_special = closing_before_;
    leg.unreached = &unreached_;
    closing_before_ = false;
    const double clear0 = obstacles_.empty() ? 0.0 : footprint_clearance(req_, rig_.state().X_WO);
    const double edge0 = point_edge_margin(req_, rig_.state().X_WO.p);
    const double guard = last && goal_relaxed(req_) ? kGuardGoal : kGuard;        // m
    const double outline_edge0 = footprint_edge_margin(req_, rig_.state().X_WO);  // m
    if (!obstacles_.empty())
      leg.guard = [&, guard, outline_edge0](const TrackedState& st) {
        const double outline_edge = footprint_edge_margin(req_, st.X_WO);
        if (!closing_in(footprint_clearance(req_, st.X_WO), clear0,
                        point_edge_margin(req_, st.X_WO.p), edge0, guard) &&
            !(outline_edge < kGuard && outline_edge < outline_edge0 - kGuardDrop))
          return false;
        why = Leave::kClosing;
        return true;
      };
    leg.leave = [&](const TrackedState& st) {
      const PathProjection pr = project_on_path(path, st.X_WO.p);
      if (pr.distance > kCorridor)
        why = Leave::kStrayed;
      else if (!last && pr.along >= goal_along[i] - kCoarseRadius)
        why = Leave::kReached;
      else if (in_.obstacles && rig_.ticks() - checked >= kObstacleCheckTicks) {
        checked = rig_.ticks();
        if (current_obstacles() != obstacles_) why = Leave::kObstacles;
      }
      return why != Leave::kNo;
    };
    leg.inside = [&](const Pose2& X) {
      return project_on_path(path, X.p).distance < kKeepInside * kCorridor &&
             footprint_edge_margin(req_, X) >= kKeepClear * req_.edge_clearance &&
             (obstacles_.empty() || footprint_clearance(req_, X) >= kKeepClear * kPlanClearance);
    };
    DeliveryRequest lr = rq_;
    lr.goal.position = goals[i];
    lr.options.time_limit = rq_.options.time_limit - (rig_.time() - t0_);
    lr.record_track = true;
    if (!last) {
      // The goal's heading is the last leg's; on the way, the way's own where it matters.
      lr.goal.heading = leg_heading(goals, goal_along, i, plan);
      leg.heading_judged = false;
      lr.goal.tolerance = kCoarseRadius;
      leg.coarse = true;  // full speed up to an intermediate sub-goal
    }
    const double leg_t0 = rig_.time() - t0_;  // s into the delivery
    const DeliveryResult r = deliver_learned(rig_, reg_, lr, on_push_, &leg);
    absorb(r);
    if (last) {
      // The last leg's goal is the delivery's: when it first came within each tolerance, and
      // how much of the goal's outline it covered at best (the ways before it lead elsewhere).
      if (res_.time_to_paper < 0.0 && r.time_to_paper >= 0.0)
        res_.time_to_paper = leg_t0 + r.time_to_paper;
      if (res_.time_to_tolerance < 0.0 && r.time_to_tolerance >= 0.0)
        res_.time_to_tolerance = leg_t0 + r.time_to_tolerance;
      res_.best_coverage = std::max(res_.best_coverage, r.best_coverage);
    }
    if (r.outcome == Outcome::kSuccess) {
      if (last) return Outcome::kSuccess;
      continue;
    }
    if (r.outcome == Outcome::kLeft) {
      if (why == Leave::kReached) continue;
      closing_before_ = why == Leave::kClosing;
      if (why == Leave::kObstacles) obstacles_ = current_obstacles();
      replan = true;
      continue;
    }
    if (r.outcome == Outcome::kStuck) {
      replan = true;  // a stuck leg may have its way from where the object is now
      continue;
    }
    return r.outcome;
  }
  if (!replan) return Outcome::kStuck;  // every sub-goal passed, not at the goal
  return true;
}

DeliveryResult PlannedDelivery::run() {
  JobActivity& N = rig_.activity();
  N.start("planned");
  const TimeLimitScope limit(rig_, t0_ + rq_.options.time_limit);
  try {
    for (int plans = 0;; ++plans) {
      if (plans >= kMaxPlans) return finish(Outcome::kStuck);
      const SettledPoses s = rig_.settle();
      res_.closest = std::min(res_.closest, norm(goal_ - s.X_WO.p));
      if (rig_.tracking_lost()) return finish(Outcome::kTrackingLost);
      if (const auto end = judge(scene_, goal_, s.X_WO.p, s.X_WR.p, rig_.time() - t0_,
                                 rq_.goal.tolerance, rq_.options.time_limit))
        return finish(*end);
      PlanResult way = plan(s, plans);
      // Stopped beside the table's edge or an obstacle, the object may lie where the clearances
      // leave no way from it: the way it was on still leads on, from where it projects onto it.
      if (!way.found() && way.status == PlanStatus::kNoPath && last_way_.found())
        way = way_ahead(last_way_, s.X_WO);
      // With nowhere to go from here, the delivery ends: no way (or no room at the goal) is an
      // answer, not something to retry.
      if (!way.found())
        return finish(way.status == PlanStatus::kStartBlocked ? Outcome::kStuck : Outcome::kNoPath);
      last_way_ = way;
      if (plans == 0)
        for (const Pose2& X : way.path) res_.planned_path.push_back(X.p);
      else
        ++res_.replans;
      const auto next = follow(way);
      if (const Outcome* end = std::get_if<Outcome>(&next)) return finish(*end);
    }
  } catch (const TimeLimitReached&) {
    return finish(Outcome::kTimeout);
  }
}

}  // namespace

DeliveryResult deliver_planned(Rig& rig, KernelRegression& regression,
                               const DeliveryRequest& request, const PlannedInputs& inputs,
                               const std::function<void(const PushSample&)>& on_push) {
  return PlannedDelivery(rig, regression, request, inputs, on_push).run();
}

}  // namespace pushbench
