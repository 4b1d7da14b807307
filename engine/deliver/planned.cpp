#include "engine/deliver/planned.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "engine/plan/planner.h"

namespace pushbench {

std::string fit_problem(const SceneDef& scene, const ObjectDef& object, const StartPose& start,
                        Vec2 goal, double clearance) {
  if (scene.obstacles.empty()) return "";
  PlanRequest r;
  r.footprint = object.marker_footprint();
  r.table_size = scene.table_size;
  r.obstacles = scene.obstacles;
  r.clearance = clearance;
  auto at = [](Vec2 p) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "(%.3f, %.3f)", p.x, p.y);
    return std::string(buf);
  };
  const Pose2 X_WO = start.object * object.X_BO();
  if (footprint_clearance(r, X_WO) <= 0.0)
    return "scene " + scene.name + ": '" + object.name + "' at its start " + at(X_WO.p) +
           " overlaps an obstacle";
  if (clearance <= 0.0) return "";
  for (int k = 0; k < 16; ++k)
    if (footprint_valid(r, {goal, k * kPi / 8.0})) return "";
  char c[32];
  std::snprintf(c, sizeof c, "%.2f", clearance);
  return "scene " + scene.name + ": the goal " + at(goal) + " leaves no room for '" + object.name +
         "' at any heading with the robot's clearance of " + c + " m";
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

namespace {

enum class Leave { kNo, kReached, kStrayed, kObstacles, kClosing };

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

DeliveryResult deliver_planned(Rig& rig, KernelRegression& reg, Vec2 goal, const PlannedParams& P,
                               const Polygon& footprint,
                               const std::function<std::vector<Polygon>()>& obstacles_now,
                               const std::function<void(const PushSample&)>& on_push) {
  DeliveryResult res;
  const SceneDef& scene = rig.scene();
  const double t0 = rig.time();
  const double touch0 = rig.obstacle_contact_time();
  auto current_obstacles = [&] { return obstacles_now ? obstacles_now() : scene.obstacles; };
  std::vector<Polygon> obstacles = current_obstacles();
  const TimeLimitScope limit(rig, t0 + P.delivery.time_limit);
  auto finish = [&](Outcome o) {
    res.outcome = o;
    res.time = rig.time() - t0;
    res.touch_time = rig.obstacle_contact_time() - touch0;
    res.final_error = norm(goal - rig.state().X_WO.p);
    return res;
  };
  auto absorb = [&](DeliveryResult& leg) {
    res.pushes += leg.pushes;
    res.repositions += leg.repositions;
    res.robot_plans += leg.robot_plans;
    res.robot_path += leg.robot_path;
    res.object_path += leg.object_path;
    for (Vec2 q : leg.object_track) res.closest = std::min(res.closest, norm(goal - q));
    if (P.delivery.record_track) {
      res.robot_track.insert(res.robot_track.end(), leg.robot_track.begin(), leg.robot_track.end());
      res.object_track.insert(res.object_track.end(), leg.object_track.begin(),
                              leg.object_track.end());
    }
  };
  bool closing_before = false;  // the last leg ended with the object closing on an obstacle
  UnreachedStances unreached;   // the legs' stances out of reach, kept across legs and plans
  try {
    for (int plans = 0;; ++plans) {
      if (plans >= P.max_plans) return finish(Outcome::kStuck);
      const SettledPoses s = rig.settle();
      res.closest = std::min(res.closest, norm(goal - s.X_WO.p));
      if (rig.tracking_lost()) return finish(Outcome::kTrackingLost);
      if (const auto end = judge(scene, goal, s.X_WO.p, s.X_WR.p, rig.time() - t0,
                                 P.delivery.success_radius, P.delivery.time_limit))
        return finish(*end);
      PlanRequest req;
      req.start = s.X_WO;
      req.goal = goal;
      req.footprint = footprint;
      req.table_size = scene.table_size;
      req.obstacles = obstacles;
      req.goal_headings = P.goal_headings;
      // An object already nearer an obstacle than the clearance (pushed there, or started
      // there) is planned for with a clearance that grows as it leaves.
      req.clearance = P.clearance;
      req.start_ramp = P.start_ramp;
      PlanResult plan;
      const auto ask = [&](double spin, unsigned iterations, uint32_t seed) {
        req.spin_clearance = spin;
        req.iterations = iterations;
        req.seed = seed;
        const auto w0 = std::chrono::steady_clock::now();
        plan = plan_object_path(req);
        res.plan_ms.push_back(ms_since(w0));
      };
      // First a way on which the object may turn freely with room round it, in a quarter of
      // the budget; where there is none, one on which it may still turn without touching, in
      // another quarter; where there is none of either (a gap the object passes only at some
      // headings), the plain way.
      const double spins[] = {P.spin_clearance, P.spin_clearance_tight};  // m
      for (uint32_t k = 0; k < 2 && !plan.found() && !obstacles.empty(); ++k)
        if (spins[k] > 0.0)
          ask(spins[k], std::max(1u, P.iterations / 4),
              P.seed + static_cast<uint32_t>(2 * plans) + 0x5000u + 0x1000u * k);
      // A plain way not found in the budget is looked for once more with four times the budget
      // and other random draws.
      for (int attempt = 0; attempt < 2 && !plan.found(); ++attempt) {
        ask(0.0, P.iterations * (attempt == 0 ? 1 : 4),
            P.seed + static_cast<uint32_t>(2 * plans + attempt));
        if (plan.status != PlanStatus::kNoPath) break;
      }
      if (!plan.found() && plan.status == PlanStatus::kNoPath &&
          norm(goal - s.X_WO.p) < P.direct_radius) {
        // Near the goal, pushed where the clearances leave no way (into the goal's pocket by
        // the table's edge), the straight way is taken if the object, moved along it as it
        // lies, would touch nothing: the goal is in reach, not beyond a way.
        bool free = true;
        for (int k = 0; k <= 20 && free; ++k)
          free = footprint_clearance(
                     req, Pose2{s.X_WO.p + (goal - s.X_WO.p) * (k / 20.0), s.X_WO.theta}) > 0.0;
        if (free) {
          plan.status = PlanStatus::kFound;
          plan.path = {s.X_WO, Pose2{goal, s.X_WO.theta}};
        }
      }
      if (!plan.found()) {
        // With nowhere to go from here, the delivery ends: no way (or no room at the goal) is an
        // answer, not something to retry.
        return finish(plan.status == PlanStatus::kStartBlocked ? Outcome::kStuck
                                                               : Outcome::kNoPath);
      }
      std::vector<Vec2> path;
      for (const Pose2& X : plan.path) path.push_back(X.p);
      if (plans == 0)
        res.planned_path = path;
      else
        ++res.replans;
      ViewNotes& N = rig.notes();
      const std::vector<Vec2> goals = sub_goals(path, P.spacing);
      std::vector<double> goal_along;  // arc length of each sub-goal (m)
      for (Vec2 g : goals) goal_along.push_back(project_on_path(path, g).along);
      bool replan = false;
      for (size_t i = 0; i < goals.size() && !replan; ++i) {
        const bool last = i + 1 == goals.size();
        Leave why = Leave::kNo;
        long checked = rig.ticks();
        DeliveryLeg leg;
        leg.footprint = footprint;
        // Stopped short of an obstacle, the robot stood where its pushes drove the object
        // there: the next leg starts from a stance chosen for it.
        leg.start_special = closing_before;
        leg.unreached = &unreached;
        closing_before = false;
        const double clear0 = obstacles.empty() ? 0.0 : footprint_clearance(req, rig.state().X_WO);
        const double edge0 = point_edge_margin(req, rig.state().X_WO.p);
        if (!obstacles.empty() && P.guard > 0.0)
          leg.guard = [&](const TrackedState& st) {
            const double c = footprint_clearance(req, st.X_WO);
            const double e = point_edge_margin(req, st.X_WO.p);
            const bool obstacle = c < P.guard && c < clear0 - P.guard_drop;
            const bool edge = e < P.guard_edge && e < edge0 - P.guard_drop;
            if (!obstacle && !edge) return false;
            why = Leave::kClosing;
            return true;
          };
        leg.leave = [&](const TrackedState& st) {
          const PathProjection pr = project_on_path(path, st.X_WO.p);
          if (pr.distance > P.corridor)
            why = Leave::kStrayed;
          else if (!last && pr.along >= goal_along[i] - P.coarse_radius)
            why = Leave::kReached;
          else if (obstacles_now && rig.ticks() - checked >= 15) {
            checked = rig.ticks();  // twice a second is often enough for a change of obstacles
            if (current_obstacles() != obstacles) why = Leave::kObstacles;
          }
          return why != Leave::kNo;
        };
        leg.inside = [&](const Pose2& X) {
          return project_on_path(path, X.p).distance < P.keep_inside * P.corridor &&
                 footprint_edge_margin(req, X) >= P.keep_clear * req.edge_clearance &&
                 (obstacles.empty() || footprint_clearance(req, X) >= P.keep_clear * P.clearance);
        };
        DeliveryParams dp = P.delivery;
        dp.time_limit = P.delivery.time_limit - (rig.time() - t0);
        dp.record_track = true;
        if (!last) {
          // The goal's heading is the last leg's; on the way, the way's own.
          dp.heading.reset();
          if (P.heading_lookahead >= 0.0) {
            // Only where the heading matters: a sub-goal within the window where some heading
            // would not fit. Elsewhere the way's heading is the planner's random choice, and
            // steering it everywhere slowed the long objects (scissors) to timeouts.
            auto tight = [&](Vec2 g) {
              if (obstacles.empty()) return false;
              for (int h = 0; h < 8; ++h)
                if (footprint_clearance(req, Pose2{g, kPi * h / 4.0}) < P.tight_clear * P.clearance)
                  return true;
              return false;
            };
            for (size_t j = i;
                 j < goals.size() && goal_along[j] <= goal_along[i] + P.heading_window; ++j)
              if (tight(goals[j])) {
                dp.heading = heading_along(plan.path, goal_along[j] + P.heading_lookahead);
                dp.heading_required = false;
                break;
              }
          }
          dp.success_radius = P.coarse_radius;
          dp.slow_radius = 1e-3;  // coarse: full speed up to an intermediate sub-goal
        }
        N.path = path;
        DeliveryResult r = deliver_learned(rig, reg, goals[i], dp, on_push, &leg);
        absorb(r);
        if (r.outcome == Outcome::kSuccess) {
          if (last) return finish(Outcome::kSuccess);
          continue;
        }
        if (r.outcome == Outcome::kLeft) {
          if (why == Leave::kReached) continue;
          closing_before = why == Leave::kClosing;
          if (why == Leave::kObstacles) obstacles = current_obstacles();
          replan = true;
          continue;
        }
        if (r.outcome == Outcome::kStuck) {
          replan = true;  // a stuck leg may have its way from where the object is now
          continue;
        }
        return finish(r.outcome);
      }
      if (!replan) return finish(Outcome::kStuck);  // every sub-goal passed, not at the goal
    }
  } catch (const TimeLimitReached&) {
    return finish(Outcome::kTimeout);
  }
}

}  // namespace pushbench
