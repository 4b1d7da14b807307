#include "engine/deliver/deliver.h"

#include <algorithm>
#include <cmath>

#include "engine/control/push.h"
#include "engine/control/reposition.h"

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
    case Outcome::kNoPath:
      return "no_path";
    case Outcome::kLeft:
      return "left";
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

std::optional<Outcome> judge(const SceneDef& scene, Vec2 goal, const Pose2& object, Vec2 robot,
                             double elapsed, const DeliveryParams& P) {
  const bool turned = !P.heading || !P.heading_required ||
                      std::abs(heading_error(P, object.theta)) < P.heading_tolerance;
  // Not yet turned: everything but success is judged as before.
  return judge(scene, goal, object.p, robot, elapsed, turned ? P.success_radius : -1.0,
               P.time_limit);
}

double heading_error(const DeliveryParams& P, double theta) {
  return P.heading ? wrap_angle(*P.heading - theta) : 0.0;
}

bool StallWatch::stalled(double time, double distance) {
  if (window_ <= 0.0) return false;
  if (!started_ || distance < best_ - progress_) {
    started_ = true;
    best_ = distance;
    since_ = time;
  }
  return time - since_ > window_;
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
  if (heading_ && rig.time() >= next_heading_) {
    r.heading_errors.push_back(std::abs(wrap_angle(*heading_ - s.X_WO.theta)));
    next_heading_ = (next_heading_ < 0.0 ? rig.time() : next_heading_) + 1.0;
  }
  last_tick_ = rig.ticks();
  last_robot_ = s.X_WR.p;
  last_object_ = s.X_WO.p;
  if (on_) {
    r.robot_track.push_back(s.X_WR.p);
    r.object_track.push_back(s.X_WO.p);
  }
}

namespace {

/// Spin toward a direction given in W and push forward `length` (stopped early when the leg's
/// guard says so); returns the sample.
PushResult push_along(Rig& rig, Vec2 dir_W, double length, double epsilon, const DeliveryLeg* leg) {
  const double heading = rig.settle().X_WR.theta;
  std::function<bool()> stop_if;
  if (leg && leg->guard) stop_if = [&rig, leg] { return leg->guard(rig.state()); };
  return execute_push(rig, wrap_angle(std::atan2(dir_W.y, dir_W.x) - heading), length, epsilon,
                      stop_if);
}

enum class SteerEnd { kCheck, kSpecial, kLeave, kTurn };

/// Adds a stance to be passed over for a while: the last four are kept.
void pass_over(std::vector<Vec2>& stances, Vec2 p) {
  stances.push_back(p);
  if (stances.size() > 4) stances.erase(stances.begin());
}

/// The rotation a query asks for (rad): with a goal heading, the whole error within `offset` of
/// the goal, in proportion to the push before that; 0 without one.
double wanted_turn(const DeliveryParams& P, double theta, double dist, double offset) {
  if (!P.heading) return 0.0;
  const double e = heading_error(P, theta) * std::min(1.0, offset / std::max(dist, 1e-6));
  return std::clamp(e, -P.max_query_turn, P.max_query_turn);
}

/// The general case's query, with the rotation term when the goal has a heading.
GeneralResult query_general(const KernelRegression& reg, const DeliveryParams& P, Vec2 p_O,
                            Vec2 s_O, double turn) {
  return P.heading ? reg.general_turn(p_O, s_O, turn) : reg.general(p_O, s_O);
}
SpecialResult query_special(const KernelRegression& reg, const DeliveryParams& P, Vec2 s_O,
                            double turn, const std::vector<Vec2>& avoid) {
  return P.heading ? reg.special_turn(s_O, turn, avoid) : reg.special(s_O, avoid);
}

/// Near the goal with the heading still off: turn the object there.
bool wants_turn(const DeliveryParams& P, const Pose2& X_WO, Vec2 goal) {
  return P.heading && P.heading_required && norm(goal - X_WO.p) < P.success_radius &&
         std::abs(heading_error(P, X_WO.theta)) >= P.heading_tolerance;
}

/// The general case's push (object frame) for the robot at `p_O` and the wanted motion toward
/// `to_goal_W`. With a corridor, the goal direction turned a little either way is tried, nearest
/// first, until the predicted object motion stays inside it.
Vec2 general_push(const KernelRegression& reg, const DeliveryParams& P, Vec2 p_O, Vec2 to_goal_W,
                  const Pose2& X_WO, double offset, const DeliveryLeg* leg) {
  const Vec2 q = rotate(normalized(to_goal_W), -X_WO.theta) * offset;
  const double turn = wanted_turn(P, X_WO.theta, norm(to_goal_W), offset);
  const GeneralResult g = query_general(reg, P, p_O, q, turn);
  if (!leg || !leg->inside) return g.r;
  auto keeps_inside = [&](const GeneralResult& c) {
    const double scale = leg->lookahead / std::max(norm(c.s), 1e-3);
    return leg->inside(
        {X_WO.p + rotate(c.s, X_WO.theta) * scale, wrap_angle(X_WO.theta + c.dtheta * scale)});
  };
  if (keeps_inside(g)) return g.r;
  for (int k = 1; k <= 3; ++k)
    for (double sign : {1.0, -1.0}) {
      const GeneralResult c =
          query_general(reg, P, p_O, rotate(q, sign * leg->turn * k / 3.0), turn);
      if (keeps_inside(c)) return c.r;
    }
  return g.r;
}

/// The continuous general case: every frame, query the push direction for where the robot is and
/// steer along it; every `segment` of travel, record a sample and judge the object's motion.
/// Returns kCheck when the goal, the boundary or the time limit needs the caller's judgement,
/// kSpecial when a segment moved the object away from the goal (or not at all).
SteerEnd steer_general(Rig& rig, const KernelRegression& reg, Vec2 goal, const DeliveryParams& P,
                       double offset, double t0, DeliveryResult& res, TrackRecorder& rec,
                       const std::function<void(const PushSample&)>& on_push,
                       const DeliveryLeg* leg) {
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
    if (leg && leg->ends(s)) return SteerEnd::kLeave;
    if (judge(scene, goal, s.X_WO, s.X_WR.p, elapsed, P)) {
      // One late, noisy frame is not enough: stop and let the caller judge settled poses,
      // unless they disagree, in which case keep steering.
      const SettledPoses& st = rig.settle();
      if (judge(scene, goal, st.X_WO, st.X_WR.p, elapsed, P)) return SteerEnd::kCheck;
    }
    if (wants_turn(P, s.X_WO, goal) && wants_turn(P, rig.settle().X_WO, goal))
      return SteerEnd::kTurn;
    const Vec2 r_W = rotate(
        general_push(reg, P, s.X_WO.inverse_transform(s.X_WR.p), to_goal, s.X_WO, offset, leg),
        s.X_WO.theta);
    const double err = wrap_angle(std::atan2(r_W.y, r_W.x) - s.X_WR.theta);
    ViewNotes& N = rig.notes();
    N.phase = "general";
    N.has_push = true;
    N.push_from = s.X_WR.p;
    N.push_to = s.X_WR.p + r_W;
    if (std::abs(err) > P.turn_in_place) {
      rig.command(0.0, std::copysign(robot.max_turn_rate, err));
    } else {
      // Among obstacles the ways run nearer the table's edge and the boxes: steering that
      // would carry the robot onto them hands over to the special case, as a discrete push
      // stops short of them.
      if (!scene.obstacles.empty() && !stance_free(rig, s.X_WR.p + unit(s.X_WR.theta) * P.segment))
        return SteerEnd::kSpecial;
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
                               const std::function<void(const PushSample&)>& on_push,
                               const DeliveryLeg* leg) {
  DeliveryResult res;
  TrackRecorder rec(P.record_track, goal, P.heading);
  const double t0 = rig.time();
  const SceneDef& scene = rig.scene();
  const double offset =
      P.offset > 0.0 ? P.offset : std::max(0.01, reg.quantile_s(P.offset_quantile));
  bool special = leg && leg->start_special;
  std::vector<Vec2> avoid;          // special-case stances that led nowhere (object frame)
  std::optional<Vec2> last_stance;  // the last special-case stance (object frame)
  double last_stance_error = 0.0;   // distance to the goal when it was chosen (m)
  int unreachable = 0;              // stances in a row the robot could not get to
  UnreachedStances own_unreached;   // stances it could not get to (a leg's are its delivery's)
  UnreachedStances& U = leg && leg->unreached ? *leg->unreached : own_unreached;
  double along_side = 0.0;  // the way the last stance off the goal direction turned (+-1)
  bool follow = false;      // repeating a working special-case push
  Vec2 follow_r;            // that push (object frame, m)
  ViewNotes& N = rig.notes();
  std::vector<Vec2> path = leg ? std::move(N.path) : std::vector<Vec2>{};  // a leg's planned way
  N = ViewNotes{};
  N.path = std::move(path);
  N.job = leg ? "planned" : "learned";
  N.has_goal = true;
  N.goal = goal;
  N.goal_heading = P.heading;
  N.success_radius = P.success_radius;
  N.samples = static_cast<int>(reg.samples().size());
  // Every manoeuvre below stops at the limit, however far a strategy sends the robot.
  const TimeLimitScope limit(rig, t0 + P.time_limit);
  StallWatch stall(scene.obstacles.empty() ? 0.0
                   : leg                   ? P.leg_stall_time
                                           : P.stall_time,
                   P.stall_progress);
  // Re-positioning: out to the bound-all circle, along it and in to the stance `p_O` (object
  // frame), kept off the obstacles (the same moves on a free table). False: not reached.
  auto walk_to = [&](const Pose2& X_WO, Vec2 p_O) {
    const BoundAllCircle circle = bound_all(rig, X_WO.p, P);
    N.repositions = ++res.repositions;
    N.phase = "re-positioning";
    N.has_push = false;
    N.has_circle = true;
    N.circle_centre = circle.centre;
    N.circle_radius = circle.radius;
    WalkOptions walk;
    walk.separate_step_out = walk.exact_end = !P.smooth_walk;
    RepositionStats stats;
    const Polygon outline_W = leg ? transformed(leg->footprint, X_WO) : Polygon{};
    const bool reached =
        reposition(rig, circle, X_WO.transform(p_O), P.circle_margin, walk, &stats, outline_W);
    res.robot_plans += stats.planned;
    return reached;
  };
  // At the goal with the heading off: one push chosen for the rotation still wanted and for a
  // displacement back to the goal's centre; from where the robot stands when its neighbours
  // there turn the object the right way, else from a stance of the special case. A stance whose
  // push did not turn the object nearer the heading is passed over for a while.
  std::vector<Vec2> turn_avoid;     // such stances (object frame, m)
  std::optional<Vec2> turn_stance;  // the last turning stance walked to (object frame, m)
  double turn_stance_error = 0.0;   // |heading error| when it was chosen (rad)
  // One discrete push of `length` along `r_W` from where the robot stands, shown and counted;
  // what it did is recorded as a supplemental sample when `keep` and the object moved.
  auto discrete_push = [&](Vec2 r_W, double length, bool keep) {
    N.has_push = true;
    N.push_from = rig.settle().X_WR.p;
    N.push_to = N.push_from + normalized(r_W) * length;
    const PushResult pr = push_along(rig, r_W, length, P.epsilon, leg);
    rec.sample(rig, res);
    N.pushes = ++res.pushes;
    PushSample smp = pr.sample;
    smp.source = SampleSource::kSupplemental;
    if (pr.object_moved && on_push && keep) on_push(smp);
    return pr;
  };
  auto turn_at_goal = [&](const SettledPoses& s) {
    const double e = heading_error(P, s.X_WO.theta);
    if (turn_stance && std::abs(e) > turn_stance_error - 0.5 * P.heading_tolerance) {
      pass_over(turn_avoid, *turn_stance);
    }
    turn_stance.reset();
    const Vec2 back_O = rotate(goal - s.X_WO.p, -s.X_WO.theta);
    const Vec2 p_O = s.X_WO.inverse_transform(s.X_WR.p);
    const GeneralResult g = reg.general_turn(p_O, back_O, e);
    Vec2 r_O = g.r;
    double predicted = g.dtheta;  // rad
    N.phase = "turning";
    if (g.nearest > P.turn_here || g.dtheta * e <= 0.0) {
      const SpecialResult sp = reg.special_turn(back_O, e, turn_avoid);
      if (!walk_to(s.X_WO, sp.p)) {
        pass_over(turn_avoid, sp.p);
        return;  // another stance next round (the time limit bounds the rounds)
      }
      N.has_circle = false;
      N.phase = "turning";
      turn_stance = sp.p;
      turn_stance_error = std::abs(e);
      r_O = sp.r;
      predicted = sp.dtheta;
    }
    // As long as the neighbours' pushes would turn the object by the error left, no longer.
    const double length =
        std::clamp(norm(r_O) * std::min(1.0, std::abs(e) / std::max(std::abs(predicted), 0.02)),
                   P.min_push, P.turn_push);
    const Vec2 r_W = rotate(r_O, rig.settle().X_WO.theta);
    discrete_push(r_W, length, true);
    ++res.turns;
  };
  try {
    for (bool first = true;; first = false) {
      // A leg of a planned delivery goes on from the last without stopping to settle (unless
      // it may have arrived already: that is judged on settled poses).
      const TrackedState& now = rig.state();
      const bool rolling =
          first && leg && norm(goal - now.X_WO.p) > 2.0 * P.success_radius && !rig.tracking_lost();
      const SettledPoses s = rolling ? SettledPoses{now.X_WR, now.X_WO, now.p_WG} : rig.settle();
      rec.sample(rig, res);
      const Vec2 to_goal = goal - s.X_WO.p;
      res.final_error = norm(to_goal);
      res.time = rig.time() - t0;
      if (rig.tracking_lost()) {
        res.outcome = Outcome::kTrackingLost;
        break;
      }
      res.final_heading_error = heading_error(P, s.X_WO.theta);
      if (const auto end = judge(scene, goal, s.X_WO, s.X_WR.p, res.time, P)) {
        res.outcome = *end;
        break;
      }
      if (leg && leg->ends(rig.state())) {
        res.outcome = Outcome::kLeft;
        break;
      }
      if (stall.stalled(res.time, res.final_error)) {
        res.outcome = Outcome::kStuck;
        break;
      }
      // The wanted object displacement, in the object frame, and the rotation with it.
      const Vec2 s_query = rotate(normalized(to_goal), -s.X_WO.theta) * offset;
      const double turn = wanted_turn(P, s.X_WO.theta, res.final_error, offset);
      // Near the goal, shorten the push in proportion to the distance left (coarse/fine levels).
      const double shrink = std::min(1.0, res.final_error / offset);
      if (wants_turn(P, s.X_WO, goal)) {
        const long ticks = rig.ticks();
        turn_at_goal(s);
        if (rig.ticks() == ticks) rig.tick();  // every round must advance time: no livelock
        special = follow = false;
        continue;
      }
      if (!special && !follow && P.continuous) {
        const long ticks = rig.ticks();
        const SteerEnd end = steer_general(rig, reg, goal, P, offset, t0, res, rec, on_push, leg);
        if (end == SteerEnd::kLeave) {
          res.outcome = Outcome::kLeft;
          break;
        }
        special = end == SteerEnd::kSpecial;   // kTurn: the loop's next round turns the object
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
          pass_over(avoid, *last_stance);
        }
        // Special case: choose where to stand as well, and walk the bound-all circle there.
        const std::vector<Vec2> no_avoid;
        const std::vector<Vec2>& avoiding = P.avoid_failed_stances ? avoid : no_avoid;
        SpecialResult sp = query_special(reg, P, s_query, turn, avoiding);
        // Stances the robot could not get to stay out of reach while the object lies where it
        // was then (a slot between the object and a box is free as a point but closed).
        if (norm(s.X_WO.p - U.object.p) > P.unreached_move ||
            std::abs(wrap_angle(s.X_WO.theta - U.object.theta)) > P.unreached_turn)
          U.stances.clear();
        auto usable = [&](Vec2 p_O) {
          const Vec2 W = s.X_WO.transform(p_O);
          if (!stance_free(rig, W)) return false;
          for (Vec2 u : U.stances)
            if (norm(W - u) < P.unreached_radius) return false;
          return true;
        };
        // Among obstacles, where the robot cannot stand for the push wanted, or could not get
        // there, a push turned off the goal direction (by 30 degrees at a time either way) whose
        // stance it can reach is taken instead: along a wall first, toward the goal later; up to
        // 90 degrees, and past that only once the stances nearer the goal were out of reach
        // (out of a pocket the object must come back before it goes on). The side taken last is
        // tried first: against a box's face, pushes along it one way and then the other undid
        // each other for ever.
        const int turns = U.stances.empty() ? 6 : 11;
        const bool straight_usable = scene.obstacles.empty() || usable(sp.p);
        if (straight_usable) along_side = 0.0;
        for (int k = 1; k <= turns && !straight_usable; ++k) {
          const double sign = (k % 2 ? 1.0 : -1.0) * (along_side < 0.0 ? -1.0 : 1.0);
          const double side = deg2rad(30.0) * ((k + 1) / 2) * sign;
          const SpecialResult alt = query_special(reg, P, rotate(s_query, side), turn, avoiding);
          if (usable(alt.p)) {
            sp = alt;
            along_side = sign;
            break;
          }
        }
        last_stance = sp.p;
        last_stance_error = res.final_error;
        const bool reached = walk_to(s.X_WO, sp.p);
        if (!reached && !scene.obstacles.empty() && unreachable < 4) {
          // Among obstacles a stance may lie where the robot cannot stand (against a wall, past
          // the table's edge) or get to: pass it over and choose another.
          ++unreachable;
          pass_over(avoid, sp.p);
          if (P.unreached_radius > 0.0) {
            if (U.stances.empty()) U.object = s.X_WO;
            U.stances.push_back(s.X_WO.transform(sp.p));
          }
          last_stance.reset();
          continue;
        }
        if (!reached) {
          res.outcome = Outcome::kStuck;
          break;
        }
        unreachable = 0;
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
        r_O = leg ? general_push(reg, P, p_O, to_goal, s.X_WO, offset, leg)
                  : query_general(reg, P, p_O, s_query, turn).r;
      }
      const Vec2 r_W = rotate(r_O, rig.settle().X_WO.theta);
      double length = std::clamp(norm(r_O) * shrink, P.min_push, P.max_push);
      if (!scene.obstacles.empty()) {
        // Among obstacles the ways run nearer the table's edge: a push that would carry the
        // robot over it stops short (or, when even that is off, is not made).
        const Vec2 from = rig.settle().X_WR.p, dir = normalized(r_W);
        while (length > 0.0 && !stance_free(rig, from + dir * length)) length -= 0.005;
        if (length <= 0.0) {
          // A special-case stance whose push cannot be made is passed over for a while, and
          // time passes: the same stance, chosen again at once, looped without end.
          if (came_from_special && last_stance) {
            pass_over(avoid, *last_stance);
          }
          special = true;
          last_stance.reset();
          rig.tick();
          continue;
        }
      }
      // A follow-through push repeats one the strategy already holds; as a sample it would only
      // pile copies of it into the strategy.
      const PushResult pr = discrete_push(r_W, length, !following);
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
