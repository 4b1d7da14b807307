// The learned delivery's rounds: judging the settled poses, the continuous general case, and
// the run that goes from mode to mode (learned_delivery.h).
#include <algorithm>
#include <cmath>

#include "engine/control/reposition.h"
#include "engine/deliver/learned_delivery.h"

namespace pushbench {
namespace learned {

bool LearnedDelivery::judged_here(const Pose2& X_WO, Vec2 robot) const {
  return judge(scene_, goal_, X_WO, robot, rig_.time() - t0_, rq_.options.time_limit,
               !leg_ || leg_->heading_judged)
      .has_value();
}

bool LearnedDelivery::wants_turn(const Pose2& X_WO) const {
  const bool judged = !leg_ || leg_->heading_judged;
  return goal_.heading && judged && norm(goal_.position - X_WO.p) < goal_.tolerance &&
         std::abs(heading_error(goal_, X_WO.theta)) >= goal_.heading_tolerance;
}

bool LearnedDelivery::wants_place(const Pose2& X_WO) const {
  // Only a goal tighter than the paper's rule, once within that rule (the coarse delivery's
  // end), and not yet judged there.
  return goal_.tight() && (!leg_ || leg_->heading_judged) &&
         norm(goal_.position - X_WO.p) < kSuccessRadius &&
         std::abs(heading_error(goal_, X_WO.theta)) < kHeadingTolerance;
}

bool LearnedDelivery::towards_edge(Vec2 from, Vec2 to) const {
  const double edge = scene_.inside_table(to);
  return edge < kEdgeMargin && edge < scene_.inside_table(from) &&
         edge < scene_.inside_table(goal_.position);
}

Vec2 LearnedDelivery::away_from_edge(Vec2 p) const {
  const Vec2 half = scene_.table_size * 0.5;
  return half.x - std::abs(p.x) < half.y - std::abs(p.y) ? Vec2{p.x > 0.0 ? -1.0 : 1.0, 0.0}
                                                         : Vec2{0.0, p.y > 0.0 ? -1.0 : 1.0};
}

double LearnedDelivery::wanted_turn(double theta, double dist) const {
  if (!goal_.heading) return 0.0;
  const double e = heading_error(goal_, theta) * std::min(1.0, offset_ / std::max(dist, 1e-6));
  return std::clamp(e, -kMaxQueryTurn, kMaxQueryTurn);
}

GeneralResult LearnedDelivery::query_general(Vec2 p_O, Vec2 s_O, double turn) const {
  return goal_.heading ? reg_.general_turn(p_O, s_O, turn) : reg_.general(p_O, s_O);
}

SpecialResult LearnedDelivery::query_special(Vec2 s_O, double turn,
                                             const std::vector<Vec2>& avoid) const {
  return goal_.heading ? reg_.special_turn(s_O, turn, avoid) : reg_.special(s_O, avoid);
}

Vec2 LearnedDelivery::general_push(Vec2 p_O, Vec2 to_goal_W, const Pose2& X_WO) const {
  const Vec2 q = rotate(normalized(to_goal_W), -X_WO.theta) * offset_;
  const double turn = wanted_turn(X_WO.theta, norm(to_goal_W));
  const GeneralResult g = query_general(p_O, q, turn);
  if (!leg_ || !leg_->inside) return g.r;
  auto keeps_inside = [&](const GeneralResult& c) {
    const double scale = kLookahead / std::max(norm(c.s), 1e-3);
    return leg_->inside(
        {X_WO.p + rotate(c.s, X_WO.theta) * scale, wrap_angle(X_WO.theta + c.dtheta * scale)});
  };
  if (keeps_inside(g)) return g.r;
  for (int k = 1; k <= 3; ++k)
    for (double sign : {1.0, -1.0}) {
      const GeneralResult c = query_general(p_O, rotate(q, sign * kCorridorTurn * k / 3.0), turn);
      if (keeps_inside(c)) return c.r;
    }
  return g.r;
}

/// The continuous general case: every frame, query the push direction for where the robot is and
/// steer along it; every kSegment of travel, judge the object's motion. Returns kCheck when the
/// goal, the boundary or the time limit needs the caller's judgement, kSpecial when a segment
/// moved the object away from the goal (or not at all).
LearnedDelivery::SteerEnd LearnedDelivery::steer() {
  const auto& robot = scene_.robot;
  TrackedState seg0 = rig_.state();
  double seg_t0 = rig_.time();
  int strikes = 0;
  while (true) {
    const TrackedState s = rig_.state();
    const Vec2 to_goal = goal_.position - s.X_WO.p;
    const double dist = norm(to_goal);
    if (rig_.tracking_lost()) return SteerEnd::kCheck;
    if (leg_ && leg_->ends(s)) return SteerEnd::kLeave;
    if (judged_here(s.X_WO, s.X_WR.p)) {
      // One late, noisy frame is not enough: stop and let the caller judge settled poses,
      // unless they disagree, in which case keep steering.
      const SettledPoses& st = rig_.settle();
      if (judged_here(st.X_WO, st.X_WR.p)) return SteerEnd::kCheck;
    }
    if (wants_turn(s.X_WO) && wants_turn(rig_.settle().X_WO)) return SteerEnd::kTurn;
    if (wants_place(s.X_WO) && wants_place(rig_.settle().X_WO)) return SteerEnd::kTurn;
    const Vec2 r_W =
        rotate(general_push(s.X_WO.inverse_transform(s.X_WR.p), to_goal, s.X_WO), s.X_WO.theta);
    const double err = wrap_angle(std::atan2(r_W.y, r_W.x) - s.X_WR.theta);
    JobActivity& N = rig_.activity();
    N.phase = "general";
    N.has_push = true;
    N.push_from = s.X_WR.p;
    N.push_to = s.X_WR.p + r_W;
    const Steering st = steer_toward(robot, err, dist, slow_radius_);
    // Steering that would carry the robot over the table's edge (or onto a box) hands over to
    // the special case, as a discrete push stops short.
    if (st.forward && !stance_free(rig_, s.X_WR.p + unit(s.X_WR.theta) * kSegment))
      return SteerEnd::kSpecial;
    rig_.command(st.v, st.omega);
    rig_.tick();
    const TrackedState& n = rig_.state();
    if (norm(n.X_WR.p - seg0.X_WR.p) < kSegment) {
      if (rig_.time() - seg_t0 > kSegmentTimeout) return SteerEnd::kSpecial;
      continue;
    }
    const Vec2 moved = n.X_WO.p - seg0.X_WO.p;
    N.pushes = ++res_.pushes;
    // A steered segment is a curve: as a sample it would mislead later queries, so none is kept.
    if (norm(moved) <= kEpsilon) return SteerEnd::kSpecial;
    if (towards_edge(seg0.X_WO.p, n.X_WO.p)) return SteerEnd::kSpecial;
    const Vec2 to_goal0 = goal_.position - seg0.X_WO.p;
    if (norm(to_goal0) > 2.0 * goal_.tolerance) {
      // Strikes: a segment off by more than the away angle may be noise or a turn that corrects
      // itself; kStrikes in a row, or one that loses ground, call for re-positioning.
      const double c = dot(normalized(moved), normalized(to_goal0));
      strikes = c < std::cos(kAwayAngle) ? strikes + 1 : 0;
      if (strikes >= kStrikes || c < 0.0) return SteerEnd::kSpecial;
    }
    seg0 = n;
    seg_t0 = rig_.time();
  }
}

/// The round's settled poses and whether the delivery has ended on them. A leg of a planned
/// delivery goes on from the last without stopping to settle (unless it may have arrived
/// already: that is judged on settled poses).
LearnedDelivery::Verdict LearnedDelivery::judge_round(bool first) {
  const TrackedState& now = rig_.state();
  const bool rolling = first && leg_ && norm(goal_.position - now.X_WO.p) > 2.0 * goal_.tolerance &&
                       !rig_.tracking_lost();
  s_ = rolling ? SettledPoses{now.X_WR, now.X_WO, now.p_WG} : rig_.settle();
  // The state before the first tick, when no tick has come yet; the rig's tick measure samples
  // every tick after.
  rec_.sample(rig_, res_);
  to_goal_ = goal_.position - s_.X_WO.p;
  res_.final_error = norm(to_goal_);
  res_.time = rig_.time() - t0_;
  if (rig_.tracking_lost()) return Outcome::kTrackingLost;
  res_.final_heading_error = heading_error(goal_, s_.X_WO.theta);
  if (const auto end = judge(scene_, goal_, s_.X_WO, s_.X_WR.p, res_.time, rq_.options.time_limit,
                             !leg_ || leg_->heading_judged))
    return end;
  if (leg_ && leg_->ends(rig_.state())) return Outcome::kLeft;
  return std::nullopt;
}

LearnedDelivery::Verdict LearnedDelivery::general() {
  const long ticks = rig_.ticks();
  const SteerEnd end = steer();
  if (end == SteerEnd::kLeave) return Outcome::kLeft;
  mode_ = end == SteerEnd::kSpecial ? Mode::kSpecial : Mode::kGeneral;  // kTurn: the next round
  if (rig_.ticks() == ticks) rig_.tick();  // every round must advance time: no livelock
  return std::nullopt;
}

DeliveryResult LearnedDelivery::run() {
  JobActivity& N = rig_.activity();
  if (!leg_) N.start("learned");  // a leg goes on in its planned delivery's activity
  N.has_goal = true;
  N.goal = goal_.position;
  N.goal_heading = goal_.heading;
  N.success_radius = goal_.tolerance;
  N.samples = static_cast<int>(reg_.samples().size());
  // Every manoeuvre below stops at the limit, however far a strategy sends the robot.
  const TimeLimitScope limit(rig_, t0_ + rq_.options.time_limit);
  std::optional<StallWatch> stall;
  if (obstacles_) stall.emplace(leg_ ? kLegStallTime : kStallTime, kStallProgress);
  try {
    for (bool first = true;; first = false) {
      Verdict end = judge_round(first);
      if (!end && stall && stall->stalled(res_.time, res_.final_error)) end = Outcome::kStuck;
      if (!end) {
        if (wants_turn(s_.X_WO)) mode_ = Mode::kTurn;
        if (wants_place(s_.X_WO)) mode_ = Mode::kPlace;
        switch (mode_) {
          case Mode::kPlace:
            place();
            break;
          case Mode::kTurn:
            turn();
            break;
          case Mode::kGeneral:
            end = general();
            break;
          case Mode::kSpecial:
            end = special();
            break;
          case Mode::kFollow:
            end = follow();
            break;
        }
      }
      if (end) {
        res_.outcome = *end;
        break;
      }
    }
  } catch (const TimeLimitReached&) {
    res_.outcome = Outcome::kTimeout;
    s_.X_WO = rig_.state().X_WO;
  }
  record_end(goal_, s_.X_WO, res_);
  res_.time = rig_.time() - t0_;
  return res_;
}

}  // namespace learned

DeliveryResult deliver_learned(Rig& rig, KernelRegression& reg, const DeliveryRequest& request,
                               const std::function<void(const PushSample&)>& on_push,
                               const DeliveryLeg* leg) {
  return learned::LearnedDelivery(rig, reg, request, on_push, leg).run();
}

}  // namespace pushbench
