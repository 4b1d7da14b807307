// The learned delivery's discrete pushes: the special case's stances (walked to round the
// bound-all circle), following a push that worked through, and turning the object at the goal.
#include <algorithm>
#include <cmath>

#include "engine/control/reposition.h"
#include "engine/deliver/learned_delivery.h"

namespace pushbench::learned {

PushResult LearnedDelivery::push_along(Vec2 dir_W, double length) {
  const double heading = rig_.settle().X_WR.theta;
  std::function<bool()> stop_if;
  if (leg_ && leg_->guard) stop_if = [this] { return leg_->guard(rig_.state()); };
  return execute_push(rig_, wrap_angle(std::atan2(dir_W.y, dir_W.x) - heading), length, kEpsilon,
                      stop_if);
}

PushResult LearnedDelivery::discrete_push(Vec2 r_W, double length, bool keep) {
  JobActivity& N = rig_.activity();
  N.has_push = true;
  N.push_from = rig_.settle().X_WR.p;
  N.push_to = N.push_from + normalized(r_W) * length;
  const PushResult pr = push_along(r_W, length);
  N.pushes = ++res_.pushes;
  PushSample smp = pr.sample;
  smp.source = SampleSource::kSupplemental;
  if (pr.object_moved && on_push_ && keep) on_push_(smp);
  return pr;
}

double LearnedDelivery::stopped_short(Vec2 r_W, double length) {
  const Vec2 from = rig_.settle().X_WR.p, dir = normalized(r_W);
  while (length > 0.0 && !stance_free(rig_, from + dir * length)) length -= kPushStep;
  return std::max(length, 0.0);
}

bool LearnedDelivery::walk_to(const Pose2& X_WO, Vec2 p_O) {
  const BoundAllCircle circle = bound_all(rig_, X_WO.p, rq_.object_radius);
  JobActivity& N = rig_.activity();
  N.repositions = ++res_.repositions;
  N.phase = "re-positioning";
  N.has_push = false;
  N.has_circle = true;
  N.circle_centre = circle.centre;
  N.circle_radius = circle.radius;
  // Out to the circle and along it in one motion, and on to the stance without stopping on the
  // circle first (the paper: out, along, in, as separate moves).
  WalkOptions walk;
  walk.separate_step_out = walk.exact_end = false;
  RepositionStats stats;
  const Polygon outline_W = leg_ ? transformed(leg_->footprint, X_WO) : Polygon{};
  const bool reached =
      reposition(rig_, circle, X_WO.transform(p_O), kCircleMargin, walk, &stats, outline_W);
  res_.robot_plans += stats.planned;
  return reached;
}

bool LearnedDelivery::reach(const Pose2& X_WO, Vec2 p_O) {
  unreached_.forget_if_moved(X_WO);
  const Vec2 W = X_WO.transform(p_O);
  if (unreached_.rules_out(W)) return false;  // known out of reach: no walk, no plan
  if (walk_to(X_WO, p_O)) return true;
  unreached_.add(W, X_WO);
  return false;
}

/// At the goal with the heading off: one push chosen for the rotation still wanted and for a
/// displacement back to the goal's centre; from where the robot stands when its neighbours
/// there turn the object the right way, else from a stance of the special case. A stance whose
/// push did not turn the object nearer the heading is passed over for a while.
void LearnedDelivery::turn() {
  const long ticks = rig_.ticks();
  mode_ = Mode::kGeneral;
  const double e = heading_error(goal_, s_.X_WO.theta);
  if (turn_stance_ && std::abs(e) > turn_stance_error_ - 0.5 * goal_.heading_tolerance)
    pass_over(turn_avoid_, *turn_stance_);
  turn_stance_.reset();
  const Vec2 back_O = rotate(goal_.position - s_.X_WO.p, -s_.X_WO.theta);
  const Vec2 p_O = s_.X_WO.inverse_transform(s_.X_WR.p);
  const GeneralResult g = reg_.general_turn(p_O, back_O, e);
  Vec2 r_O = g.r;
  double predicted = g.dtheta;  // rad
  rig_.activity().phase = "turning";
  if (g.nearest > kTurnHere || g.dtheta * e <= 0.0) {
    SpecialResult sp = reg_.special_turn(back_O, e, turn_avoid_);
    if (!usable(s_, sp.p))
      if (const auto alt = nearest_usable_push(s_, back_O, e, turn_avoid_)) sp = *alt;
    if (!reach(s_.X_WO, sp.p)) {
      pass_over(turn_avoid_, sp.p);  // another stance next round (the time limit bounds them)
      if (rig_.ticks() == ticks) rig_.tick();
      return;
    }
    rig_.activity().has_circle = false;
    rig_.activity().phase = "turning";
    turn_stance_ = sp.p;
    turn_stance_error_ = std::abs(e);
    r_O = sp.r;
    predicted = sp.dtheta;
  }
  // As long as the neighbours' pushes would turn the object by the error left, no longer.
  const Vec2 r_W = rotate(r_O, rig_.settle().X_WO.theta);
  const double length = stopped_short(
      r_W, std::clamp(norm(r_O) * std::min(1.0, std::abs(e) / std::max(std::abs(predicted), 0.02)),
                      kMinPush, kTurnPush));
  if (length <= 0.0) {
    // Even the shortest push would carry the robot off the table or into a box: another
    // stance next round.
    if (turn_stance_) pass_over(turn_avoid_, *turn_stance_);
    turn_stance_.reset();
    if (rig_.ticks() == ticks) rig_.tick();
    return;
  }
  discrete_push(r_W, length, true);
  ++res_.turns;
  if (rig_.ticks() == ticks) rig_.tick();  // every round must advance time: no livelock
}

void LearnedDelivery::place() {
  const long ticks = rig_.ticks();
  mode_ = Mode::kGeneral;
  const double w = reg_.params().rotation_weight;  // m/rad
  const Vec2 e_O = rotate(goal_.position - s_.X_WO.p, -s_.X_WO.theta);
  const double e_theta = heading_error(goal_, s_.X_WO.theta);
  const double error = std::hypot(norm(e_O), w * e_theta);  // m
  // A stance whose push left the object further off is passed over for a while.
  if (place_stance_ && error > place_error_) pass_over(place_avoid_, *place_stance_);
  place_stance_.reset();
  // The correction as a strategy's push would make it: scaled to the query's offset, the
  // rotation scaled with the displacement, so that their ratio is what is still wanted.
  const double scale = offset_ / std::max(error, 1e-4);
  SpecialResult sp = goal_.heading ? reg_.special_turn(e_O * scale, e_theta * scale, place_avoid_)
                                   : reg_.special(e_O * scale, place_avoid_);
  rig_.activity().phase = "placing";
  if (!usable(s_, sp.p))
    if (const auto alt = nearest_usable_push(s_, e_O * scale, e_theta * scale, place_avoid_))
      sp = *alt;
  if (!reach(s_.X_WO, sp.p)) {
    pass_over(place_avoid_, sp.p);
    if (rig_.ticks() == ticks) rig_.tick();
    return;
  }
  rig_.activity().has_circle = false;
  rig_.activity().phase = "placing";
  place_stance_ = sp.p;
  place_error_ = error;
  // As long as the neighbours' push would make the correction, no longer.
  const double predicted = std::hypot(norm(sp.s), goal_.heading ? w * sp.dtheta : 0.0);
  const double length =
      std::clamp(norm(sp.r) * error / std::max(predicted, 1e-3), kPlaceMinPush, kTurnPush);
  discrete_push(rotate(sp.r, rig_.settle().X_WO.theta), length, true);
  if (rig_.ticks() == ticks) rig_.tick();  // every round must advance time: no livelock
}

std::optional<SpecialResult> LearnedDelivery::nearest_usable_push(
    const SettledPoses& s, Vec2 want, double dtheta, const std::vector<Vec2>& avoid) const {
  return reg_.nearest_direction(
      want, dtheta, goal_.heading.has_value(), kEpsilon,
      [&](const PushSample& a) {
        return usable(s, a.p) && !towards_edge(s.X_WO.p, s.X_WO.p + rotate(a.s, s.X_WO.theta));
      },
      avoid);
}

/// A special-case stance is usable where the robot can stand and no stance it could not get to
/// rules it out.
bool LearnedDelivery::usable(const SettledPoses& s, Vec2 p_O) const {
  const Vec2 W = s.X_WO.transform(p_O);
  return stance_free(rig_, W) && !unreached_.rules_out(W);
}

LearnedDelivery::Verdict LearnedDelivery::special() {
  const SettledPoses& s = s_;
  // A stance whose push and the pushing after it did not bring the object nearer is not chosen
  // again for a while.
  if (last_stance_ && res_.final_error > last_stance_error_ - kStanceProgress)
    pass_over(avoid_, *last_stance_);
  // The wanted object displacement, in the object frame, and the rotation with it.
  const Vec2 s_query = rotate(normalized(to_goal_), -s.X_WO.theta) * offset_;
  const double turn = wanted_turn(s.X_WO.theta, res_.final_error);
  SpecialResult sp = query_special(s_query, turn, avoid_);
  // Stances out of reach stay so while the object lies where it was then.
  unreached_.forget_if_moved(s.X_WO);
  // Where the robot cannot stand for the push wanted (past the table's edge, against a wall)
  // or could not get there: the strategy's push most nearly the way wanted that it can make.
  if (!usable(s, sp.p))
    if (const auto alt = nearest_usable_push(s, s_query, turn, avoid_)) sp = *alt;
  // On the empty table, with no push the way wanted from a stance on it: the object drawn away
  // from the edge first, by the push most nearly straight in from the nearest edge.
  if (!obstacles_ && !usable(s, sp.p))
    if (const auto alt = nearest_usable_push(
            s, rotate(away_from_edge(s.X_WO.p), -s.X_WO.theta) * offset_, 0.0, avoid_))
      sp = *alt;
  if (!obstacles_ && !usable(s, sp.p)) {
    // No push held here has a stance the robot can stand at: on the empty table the walk there
    // would end past the edge (among obstacles the planned walk keeps to the table and fails,
    // below). The stance is passed over and time passes; the next round chooses again.
    pass_over(avoid_, sp.p);
    last_stance_.reset();
    rig_.tick();
    return std::nullopt;
  }
  last_stance_ = sp.p;
  last_stance_error_ = res_.final_error;
  const bool reached = walk_to(s.X_WO, sp.p);
  if (!reached && obstacles_ && unreachable_ < kUnreachableInARow) {
    // Among obstacles a stance may lie where the robot cannot stand (against a wall, past the
    // table's edge) or get to: pass it over and choose another.
    ++unreachable_;
    pass_over(avoid_, sp.p);
    unreached_.add(s.X_WO.transform(sp.p), s.X_WO);
    last_stance_.reset();
    return std::nullopt;
  }
  if (!reached) return Outcome::kStuck;
  unreachable_ = 0;
  rig_.activity().has_circle = false;
  rig_.activity().phase = "special case";
  return push(sp.r, true, false);
}

LearnedDelivery::Verdict LearnedDelivery::follow() {
  rig_.activity().phase = "follow-through";
  return push(follow_r_, false, true);  // the stance worked: the same push, from where it is
}

/// A discrete push along `r_O` (object frame), judged by the angle between the object's motion
/// and the goal direction, not by the distance alone (which lets the object orbit the goal).
/// A push that worked after a special-case stance is followed through with the same push (a
/// departure from the paper, which returns to the general case at once).
LearnedDelivery::Verdict LearnedDelivery::push(Vec2 r_O, bool came_from_special, bool following) {
  const Vec2 r_W = rotate(r_O, rig_.settle().X_WO.theta);
  // Near the goal, shorten the push in proportion to the distance left (coarse/fine levels).
  const double shrink = std::min(1.0, res_.final_error / offset_);
  double length = std::clamp(norm(r_O) * shrink, kMinPush, kMaxPush);
  // A push that would carry the robot over the table's edge (or among obstacles against
  // one) stops short (or, when even that is off, is not made).
  length = stopped_short(r_W, length);
  if (length <= 0.0) {
    // A special-case stance whose push cannot be made is passed over for a while, and time
    // passes: the same stance, chosen again at once, looped without end.
    if (came_from_special && last_stance_) pass_over(avoid_, *last_stance_);
    mode_ = Mode::kSpecial;
    last_stance_.reset();
    rig_.tick();
    return std::nullopt;
  }
  // A follow-through push repeats one the strategy already holds; as a sample it would only
  // pile copies of it into the strategy.
  const PushResult pr = discrete_push(r_W, length, !following);
  const Vec2 moved = pr.after.X_WO.p - pr.before.X_WO.p;
  const bool near_goal = res_.final_error < 2.0 * goal_.tolerance;
  bool good = pr.object_moved, special = !pr.object_moved;
  if (pr.object_moved && !near_goal) {
    good = dot(normalized(moved), normalized(to_goal_)) >= std::cos(kAwayAngle) &&
           !towards_edge(pr.before.X_WO.p, pr.after.X_WO.p);
    special = !good;
  }
  if ((came_from_special || following) && good && !near_goal) {
    mode_ = Mode::kFollow;
    follow_r_ = r_O;
  } else {
    // A failed follow-through goes back to the general case.
    mode_ = special && !following ? Mode::kSpecial : Mode::kGeneral;
  }
  return std::nullopt;
}

}  // namespace pushbench::learned
