#include "engine/deliver/deliver.h"

#include <algorithm>
#include <cmath>

#include "engine/control/push.h"

namespace pushbench {

const char* outcome_name(Outcome o) {
  switch (o) {
    case Outcome::kSuccess:
      return "success";
    case Outcome::kOutOfBounds:
      return "out_of_bounds";
    case Outcome::kTimeout:
      return "timeout";
    case Outcome::kStuck:
      return "stuck";
    case Outcome::kTrackingLost:
      return "tracking_lost";
  }
  return "?";
}

std::optional<Outcome> judge(const SceneDef& scene, Vec2 goal, Vec2 object, Vec2 robot,
                             double elapsed, double success_radius, double time_limit) {
  if (norm(goal - object) < success_radius) return Outcome::kSuccess;
  if (!scene.on_table(object) || !scene.on_table(robot)) return Outcome::kOutOfBounds;
  if (elapsed > time_limit) return Outcome::kTimeout;
  return std::nullopt;
}

BoundAllCircle bound_all(const Rig& rig, Vec2 marker_W, const DeliveryParams& p) {
  return {marker_W, rig.scene().robot.radius + p.object_radius + p.circle_margin};
}

void TrackRecorder::sample(const Rig& rig, DeliveryResult& r) {
  if (rig.ticks() == last_tick_) return;
  const TrackedState& s = rig.state();
  // Path lengths always; the tracks themselves only when asked for (they are large).
  if (last_tick_ >= 0) {
    r.robot_path += norm(s.X_WR.p - last_robot_);
    r.object_path += norm(s.X_WO.p - last_object_);
  }
  r.closest = std::min(r.closest, norm(goal_ - s.X_WO.p));
  last_tick_ = rig.ticks();
  last_robot_ = s.X_WR.p;
  last_object_ = s.X_WO.p;
  if (on_) {
    r.robot_track.push_back(s.X_WR.p);
    r.object_track.push_back(s.X_WO.p);
  }
}

namespace {

/// Spin toward a direction given in W and push forward `length`; returns the sample.
PushResult push_along(Rig& rig, Vec2 dir_W, double length, double epsilon) {
  const double heading = rig.settle().X_WR.theta;
  return execute_push(rig, wrap_angle(std::atan2(dir_W.y, dir_W.x) - heading), length, epsilon);
}

enum class SteerEnd { kCheck, kSpecial };

/// The continuous general case: every frame, query the push direction for where the robot is and
/// steer along it; every `segment` of travel, record a sample and judge the object's motion.
/// Returns kCheck when the goal, the boundary or the time limit needs the caller's judgement,
/// kSpecial when a segment moved the object away from the goal (or not at all).
SteerEnd steer_general(Rig& rig, const KernelRegression& reg, Vec2 goal, const DeliveryParams& P,
                       double offset, double t0, DeliveryResult& res, TrackRecorder& rec,
                       const std::function<void(const PushSample&)>& on_push) {
  const SceneDef& scene = rig.scene();
  const auto& robot = scene.robot;
  TrackedState seg0 = rig.state();
  double seg_t0 = rig.time();
  int strikes = 0;
  while (true) {
    const TrackedState s = rig.state();
    rec.sample(rig, res);
    const Vec2 to_goal = goal - s.X_WO.p;
    const double dist = norm(to_goal);
    const double elapsed = rig.time() - t0;
    if (rig.tracking_lost()) return SteerEnd::kCheck;
    if (judge(scene, goal, s.X_WO.p, s.X_WR.p, elapsed, P.success_radius, P.time_limit)) {
      // One late, noisy frame is not enough: stop and let the caller judge settled poses,
      // unless they disagree, in which case keep steering.
      const SettledPoses& st = rig.settle();
      if (judge(scene, goal, st.X_WO.p, st.X_WR.p, elapsed, P.success_radius, P.time_limit))
        return SteerEnd::kCheck;
    }
    const Vec2 q = rotate(normalized(to_goal), -s.X_WO.theta) * offset;
    const Vec2 r_W = rotate(reg.general(s.X_WO.inverse_transform(s.X_WR.p), q).r, s.X_WO.theta);
    const double err = wrap_angle(std::atan2(r_W.y, r_W.x) - s.X_WR.theta);
    ViewNotes& N = rig.notes();
    N.phase = "general";
    N.has_push = true;
    N.push_from = s.X_WR.p;
    N.push_to = s.X_WR.p + r_W;
    if (std::abs(err) > P.turn_in_place) {
      rig.command(0.0, std::copysign(robot.max_turn_rate, err));
    } else {
      const double slow = std::clamp(dist / P.slow_radius, robot.fine_speed / P.speed, 1.0);
      rig.command(P.speed * slow,
                  std::clamp(P.heading_gain * err, -robot.max_turn_rate, robot.max_turn_rate));
    }
    rig.tick();
    const TrackedState& n = rig.state();
    if (norm(n.X_WR.p - seg0.X_WR.p) < P.segment) {
      if (rig.time() - seg_t0 > P.segment_timeout) return SteerEnd::kSpecial;
      continue;
    }
    PushSample smp = make_sample(seg0.X_WR, seg0.X_WO, n.X_WR, n.X_WO);
    smp.source = SampleSource::kSupplemental;
    const Vec2 moved = n.X_WO.p - seg0.X_WO.p;
    const bool object_moved = norm(moved) > P.epsilon;
    rig.notes().pushes = ++res.pushes;
    // Only straight segments are forward pushes like the strategy's own samples; a segment
    // that steered is a curve, and as a sample it would mislead later queries.
    const bool straight =
        std::abs(wrap_angle(n.X_WR.theta - seg0.X_WR.theta)) < P.straight_tolerance;
    if (object_moved && straight && P.sample_segments && on_push) on_push(smp);
    if (!object_moved) return SteerEnd::kSpecial;
    const Vec2 to_goal0 = goal - seg0.X_WO.p;
    if (norm(to_goal0) > 2.0 * P.success_radius) {
      // Strikes: a segment off by more than the away angle may be noise or a turn that corrects
      // itself; `strikes` in a row, or one that loses ground, call for re-positioning.
      const double c = dot(normalized(moved), normalized(to_goal0));
      strikes = c < std::cos(P.away_angle) ? strikes + 1 : 0;
      if (strikes >= P.strikes || c < 0.0) return SteerEnd::kSpecial;
    }
    seg0 = n;
    seg_t0 = rig.time();
  }
}

}  // namespace

DeliveryResult deliver_learned(Rig& rig, KernelRegression& reg, Vec2 goal, const DeliveryParams& P,
                               const std::function<void(const PushSample&)>& on_push) {
  DeliveryResult res;
  TrackRecorder rec(P.record_track, goal);
  const double t0 = rig.time();
  const SceneDef& scene = rig.scene();
  const double offset =
      P.offset > 0.0 ? P.offset : std::max(0.01, reg.quantile_s(P.offset_quantile));
  bool special = false;
  std::vector<Vec2> avoid;          // special-case stances that led nowhere (object frame)
  std::optional<Vec2> last_stance;  // the last special-case stance (object frame)
  double last_stance_error = 0.0;   // distance to the goal when it was chosen (m)
  bool follow = false;              // repeating a working special-case push
  Vec2 follow_r;                    // that push (object frame, m)
  ViewNotes& N = rig.notes();
  N = ViewNotes{};
  N.job = "learned";
  N.has_goal = true;
  N.goal = goal;
  N.success_radius = P.success_radius;
  N.samples = static_cast<int>(reg.samples().size());
  // Every manoeuvre below stops at the limit, however far a strategy sends the robot.
  const TimeLimitScope limit(rig, t0 + P.time_limit);
  try {
    while (true) {
      const SettledPoses s = rig.settle();
      rec.sample(rig, res);
      const Vec2 to_goal = goal - s.X_WO.p;
      res.final_error = norm(to_goal);
      res.time = rig.time() - t0;
      if (rig.tracking_lost()) {
        res.outcome = Outcome::kTrackingLost;
        break;
      }
      if (const auto end =
              judge(scene, goal, s.X_WO.p, s.X_WR.p, res.time, P.success_radius, P.time_limit)) {
        res.outcome = *end;
        break;
      }
      // The wanted object displacement, in the object frame.
      const Vec2 s_query = rotate(normalized(to_goal), -s.X_WO.theta) * offset;
      // Near the goal, shorten the push in proportion to the distance left (coarse/fine levels).
      const double shrink = std::min(1.0, res.final_error / offset);
      if (!special && !follow && P.continuous) {
        const long ticks = rig.ticks();
        special =
            steer_general(rig, reg, goal, P, offset, t0, res, rec, on_push) == SteerEnd::kSpecial;
        if (rig.ticks() == ticks) rig.tick();  // every round must advance time: no livelock
        continue;
      }
      Vec2 r_O;
      const bool came_from_special = special;
      const bool following = follow && !special;  // this push repeats a working special-case push
      if (special) {
        // A stance whose push and the pushing after it did not bring the object nearer is not
        // chosen again for a while (a departure from the paper: it breaks re-positioning loops).
        if (last_stance && res.final_error > last_stance_error - P.stance_progress) {
          avoid.push_back(*last_stance);
          if (avoid.size() > 4) avoid.erase(avoid.begin());
        }
        // Special case: choose where to stand as well, and walk the bound-all circle there.
        const SpecialResult sp =
            reg.special(s_query, P.avoid_failed_stances ? avoid : std::vector<Vec2>{});
        last_stance = sp.p;
        last_stance_error = res.final_error;
        const Vec2 p_W = s.X_WO.transform(sp.p);
        const BoundAllCircle circle = bound_all(rig, s.X_WO.p, P);
        const Vec2 rel = p_W - circle.centre;
        N.repositions = ++res.repositions;
        N.phase = "re-positioning";
        N.has_push = false;
        N.has_circle = true;
        N.circle_centre = circle.centre;
        N.circle_radius = circle.radius;
        WalkOptions walk;
        walk.separate_step_out = walk.exact_end = !P.smooth_walk;
        if (!walk_bound_all_circle(rig, circle, std::atan2(rel.y, rel.x), walk)) {
          res.outcome = Outcome::kStuck;
          break;
        }
        move_to(rig, p_W);
        N.has_circle = false;
        N.phase = "special case";
        rec.sample(rig, res);
        r_O = sp.r;
        special = false;
      } else if (following) {
        N.phase = "follow-through";
        r_O = follow_r;  // the stance worked: push the same way again, from where the robot is
      } else {
        const Vec2 p_O = s.X_WO.inverse_transform(s.X_WR.p);
        r_O = reg.general(p_O, s_query).r;
      }
      const Vec2 r_W = rotate(r_O, rig.settle().X_WO.theta);
      const double length = std::clamp(norm(r_O) * shrink, P.min_push, P.max_push);
      N.has_push = true;
      N.push_from = rig.settle().X_WR.p;
      N.push_to = N.push_from + normalized(r_W) * length;
      const PushResult pr = push_along(rig, r_W, length, P.epsilon);
      rec.sample(rig, res);
      N.pushes = ++res.pushes;
      PushSample smp = pr.sample;
      smp.source = SampleSource::kSupplemental;
      // A follow-through push repeats one the strategy already holds; as a sample it would only
      // pile copies of it into the strategy.
      if (pr.object_moved && on_push && !following) on_push(smp);
      // Judge the push by the angle between the object's motion and the goal direction, not by
      // the distance alone (which lets the object orbit the goal for ever).
      const Vec2 moved = pr.after.X_WO.p - pr.before.X_WO.p;
      const bool near_goal = res.final_error < 2.0 * P.success_radius;
      bool good = pr.object_moved;
      if (!pr.object_moved) {
        special = true;
      } else if (!near_goal) {
        const double c = dot(normalized(moved), normalized(to_goal));
        good = c >= std::cos(P.away_angle);
        special = !good;
      }
      // Follow through a stance that works with the same push; when it stops working, hand back
      // to the general case (a departure from the paper, which returns to the general case at
      // once).
      if (P.follow_through && (came_from_special || following) && good && !near_goal) {
        follow = true;
        follow_r = r_O;
        special = false;
      } else {
        if (following && !good)
          special = false;  // a failed follow-through goes back to the general case
        follow = false;
      }
    }
  } catch (const TimeLimitReached&) {
    res.outcome = Outcome::kTimeout;
    res.final_error = norm(goal - rig.state().X_WO.p);
  }
  res.time = rig.time() - t0;
  return res;
}

}  // namespace pushbench
