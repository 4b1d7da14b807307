#include "engine/deliver/planned.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <variant>

#include "engine/deliver/way_side.h"

namespace pushbench {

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
// A delivery that gains no kWayGain along its way (the arc length still to go, and back onto it
// from off it) in kWayStall ends as stuck, saying where and why, instead of running to its limit.
constexpr double kWayStall = 900.0;  // s
constexpr double kWayGain = 0.05;    // m

enum class Leave { kNo, kReached, kStrayed, kObstacles, kClosing, kStalled };

std::vector<Vec2> positions(const PlanResult& way) {
  std::vector<Vec2> out;
  for (const Pose2& X : way.path) out.push_back(X.p);
  return out;
}

std::string at(Vec2 p) {
  char b[64];
  std::snprintf(b, sizeof b, "(%.2f, %.2f)", p.x, p.y);
  return b;
}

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
        obstacles_(current_obstacles()),
        last_way_(in.admitted_way) {}

  DeliveryResult run();

 private:
  std::vector<Polygon> current_obstacles() const {
    return in_.obstacles ? in_.obstacles() : scene_.obstacles;
  }
  DeliveryResult finish(Outcome o, const std::string& why = "");
  void absorb(const DeliveryResult& leg);
  PlanResult plan(const SettledPoses& s, int plans);
  PlanResult plan_staged(const SettledPoses& s, int plans);
  /// A new way from where the object lies: the side changes it makes are counted and said, and
  /// the progress is measured along it.
  void take(const PlanResult& way, int plans, const Pose2& X_WO);
  std::string stall_words() const;
  /// The guard of a leg that starts now (the object closing on an obstacle or the table's edge:
  /// `why` is set to kClosing), and what the delivery keeps of its last leg.
  std::function<bool(const TrackedState&)> guard_for(bool last, Leave& why) const;
  void last_leg(const DeliveryResult& r, double leg_t0);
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
  PlanResult last_way_;          // the way the object was last on (at first, the admitted one)
  std::vector<Vec2> kept_;       // the rest of it, whose sides the next way keeps where it can
  std::vector<int> sides_;       // the obstacles the last plan passes on other sides than it
  WayProgress progress_{kWayStall, kWayGain};
  bool stalled_ = false;  // the delivery gained nothing along its way for kWayStall
};

DeliveryResult PlannedDelivery::finish(Outcome o, const std::string& why) {
  res_.outcome = o;
  res_.why = why;
  res_.longest_no_gain = progress_.longest();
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
PlanResult PlannedDelivery::plan_staged(const SettledPoses& s, int plans) {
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

/// A way on the sides of the obstacles the rest of the last way passes (its homotopy class: the
/// planner's marker kept out of strips from each obstacle to the table's edge that the rest does
/// not cross), and only where there is none, a way on any side. A re-plan that chose a side at
/// random took the object round one side of a U and then the other, for ever.
PlanResult PlannedDelivery::plan(const SettledPoses& s, int plans) {
  req_ = way_request(scene_.table_size, obstacles_, in_.footprint, s.X_WO, goal_, rq_.goal.heading);
  kept_.clear();
  sides_.clear();
  if (last_way_.found() && !obstacles_.empty()) {
    kept_ = positions(way_ahead(last_way_, s.X_WO));
    req_.barriers = side_barriers(kept_, obstacles_, scene_.table_size);
  }
  PlanResult way = plan_staged(s, plans);
  if (!way.found() && !req_.barriers.empty()) {
    req_.barriers.clear();
    way = plan_staged(s, plans);
  }
  req_.barriers.clear();
  if (way.found() && !kept_.empty()) sides_ = sides_changed(kept_, positions(way), obstacles_);
  return way;
}

void PlannedDelivery::take(const PlanResult& way, int plans, const Pose2& X_WO) {
  const double t = rig_.time() - t0_;  // s into the delivery
  if (!sides_.empty()) {
    ++res_.side_changes;
    const Polygon& o = obstacles_[static_cast<size_t>(sides_.front())];
    const Vec2 c = interior_point(o);
    char b[256];
    std::snprintf(b, sizeof b,
                  "changes sides at %.0f s: the way with the obstacle at %s on its %s is blocked "
                  "from %s; the new way (%.2f m) passes %zu obstacle%s on the other side",
                  t, at(c).c_str(), side_of(kept_, c).c_str(), at(X_WO.p).c_str(), way.length,
                  sides_.size(), sides_.size() == 1 ? "" : "s");
    rig_.activity().notes.push_back(b);
  }
  progress_.follow(positions(way), plans == 0 || !sides_.empty(), t);
}

std::string PlannedDelivery::stall_words() const {
  char b[256];
  std::snprintf(b, sizeof b,
                "no %.0f cm gained along the way in %.0f s: the object at %s with %.2f m of the "
                "way to go (%.2f m at best, at %.0f s), %d side change%s",
                kWayGain * 100.0, kWayStall, at(rig_.state().X_WO.p).c_str(), progress_.to_go(),
                progress_.least(), progress_.since(), res_.side_changes,
                res_.side_changes == 1 ? "" : "s");
  return b;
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

std::function<bool(const TrackedState&)> PlannedDelivery::guard_for(bool last, Leave& why) const {
  const Pose2 X0 = rig_.state().X_WO;
  const double clear0 = footprint_clearance(req_, X0);                    // m
  const double edge0 = point_edge_margin(req_, X0.p);                     // m
  const double guard = last && goal_relaxed(req_) ? kGuardGoal : kGuard;  // m
  const double outline_edge0 = footprint_edge_margin(req_, X0);           // m
  return [this, &why, clear0, edge0, guard, outline_edge0](const TrackedState& st) {
    const double outline_edge = footprint_edge_margin(req_, st.X_WO);
    if (!closing_in(footprint_clearance(req_, st.X_WO), clear0, point_edge_margin(req_, st.X_WO.p),
                    edge0, guard) &&
        !(outline_edge < kGuardOutlineEdge && outline_edge < outline_edge0 - kGuardDrop))
      return false;
    why = Leave::kClosing;
    return true;
  };
}

void PlannedDelivery::last_leg(const DeliveryResult& r, double leg_t0) {
  // The last leg's goal is the delivery's: when it first came within each tolerance, and how
  // much of the goal's outline it covered at best (the ways before it lead elsewhere).
  if (res_.time_to_paper < 0.0 && r.time_to_paper >= 0.0)
    res_.time_to_paper = leg_t0 + r.time_to_paper;
  if (res_.time_to_tolerance < 0.0 && r.time_to_tolerance >= 0.0)
    res_.time_to_tolerance = leg_t0 + r.time_to_tolerance;
  res_.best_coverage = std::max(res_.best_coverage, r.best_coverage);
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
    if (!obstacles_.empty()) leg.guard = guard_for(last, why);
    leg.leave = [&](const TrackedState& st) {
      const PathProjection pr = project_on_path(path, st.X_WO.p);
      if (progress_.stalled(rig_.time() - t0_, st.X_WO.p))
        why = Leave::kStalled;
      else if (pr.distance > kCorridor)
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
    if (last) last_leg(r, leg_t0);
    if (r.outcome == Outcome::kSuccess) {
      if (last) return Outcome::kSuccess;
      continue;
    }
    if (r.outcome == Outcome::kLeft) {
      if (why == Leave::kReached) continue;
      if (why == Leave::kStalled) {
        stalled_ = true;
        return Outcome::kStuck;
      }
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
      if (plans >= kMaxPlans)
        return finish(Outcome::kStuck, std::to_string(kMaxPlans) +
                                           " ways planned without "
                                           "arriving: " +
                                           stall_words());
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
        return way.status == PlanStatus::kStartBlocked
                   ? finish(Outcome::kStuck, "no way can start where the object lies " +
                                                 at(s.X_WO.p) + ": " + way.why)
                   : finish(Outcome::kNoPath, "no way from " + at(s.X_WO.p) + ": " + way.why);
      take(way, plans, s.X_WO);
      last_way_ = way;
      if (plans == 0)
        for (const Pose2& X : way.path) res_.planned_path.push_back(X.p);
      else
        ++res_.replans;
      const auto next = follow(way);
      if (const Outcome* end = std::get_if<Outcome>(&next))
        return finish(*end, stalled_ ? stall_words() : std::string());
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
