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

RegressionParams regression_params(const DeliveryOptions& options) {
  RegressionParams p;
  p.k = options.k;
  p.kernel_width = options.kw;
  return p;
}

std::optional<Outcome> judge(const SceneDef& scene, Vec2 goal, Vec2 object, Vec2 robot,
                             double elapsed, double radius, double time_limit) {
  if (norm(goal - object) < radius) return Outcome::kSuccess;
  if (!scene.on_table(object) || !scene.on_table(robot)) return Outcome::kOutOfBounds;
  if (elapsed > time_limit) return Outcome::kTimeout;
  return std::nullopt;
}

std::optional<Outcome> judge(const SceneDef& scene, const Goal& goal, const Pose2& object,
                             Vec2 robot, double elapsed, double time_limit, bool heading_judged) {
  const bool turned = !goal.heading || !heading_judged ||
                      std::abs(heading_error(goal, object.theta)) < goal.heading_tolerance;
  // Not yet turned: everything but success is judged as before.
  return judge(scene, goal.position, object.p, robot, elapsed, turned ? goal.tolerance : -1.0,
               time_limit);
}

double heading_error(const Goal& goal, double theta) {
  return goal.heading ? wrap_angle(*goal.heading - theta) : 0.0;
}

bool StallWatch::stalled(double time, double distance) {
  if (!started_ || distance < best_ - progress_) {
    started_ = true;
    best_ = distance;
    since_ = time;
  }
  return time - since_ > window_;
}

BoundAllCircle bound_all(const Rig& rig, Vec2 marker_W, double object_radius) {
  return {marker_W, rig.scene().robot.radius + object_radius + kCircleMargin};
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

void UnreachedStances::add(Vec2 stance_W, const Pose2& X_WO) {
  if (stances.empty()) object = X_WO;
  stances.push_back(stance_W);
}

void UnreachedStances::forget_if_moved(const Pose2& X_WO) {
  constexpr double kMove = 0.01;  // m
  constexpr double kTurn = 0.1;   // rad
  if (norm(X_WO.p - object.p) > kMove || std::abs(wrap_angle(X_WO.theta - object.theta)) > kTurn)
    stances.clear();
}

bool UnreachedStances::rules_out(Vec2 stance_W) const {
  constexpr double kRadius = 0.04;  // m
  for (Vec2 u : stances)
    if (norm(stance_W - u) < kRadius) return true;
  return false;
}

namespace {

// The query's |s| when the options leave it to the strategy: a high quantile of the strategy's
// |s|, because the large pushes' directions are the reliable ones (tracking noise and slip
// matter less); measured against the median in docs/RESULTS.md ("Parameter choices").
constexpr double kOffsetQuantile = 0.9;
constexpr double kMinOffset = 0.01;  // m
// A push that moved the object further than this off the goal direction calls for the special
// case (rad, 60 degrees).
constexpr double kAwayAngle = 1.05;
constexpr double kMaxPush = 0.08;   // m: the longest discrete push
constexpr double kMinPush = 0.008;  // m: the shortest, near the goal
constexpr double kEpsilon = 0.002;  // m: an object that moved less did not move
// The general case steers continuously along the regression's push direction (the paper's
// "continuous small pushes"), judged per segment of robot travel.
constexpr double kSegment = 0.02;           // m of robot travel per judged segment
constexpr double kSegmentTimeout = 8.0;     // s: a segment taking longer counts as stuck
constexpr int kStrikes = 3;                 // segments in a row off the goal direction
constexpr double kCoarseSlowRadius = 1e-3;  // m: a leg to an intermediate sub-goal slows at it
// The special case: a stance whose push and the pushing after it did not bring the object this
// much nearer is passed over for a while (a departure from the paper: it breaks loops).
constexpr double kStanceProgress = 0.03;  // m
constexpr int kPassedOver = 4;            // stances passed over at once
constexpr int kUnreachableInARow = 4;     // stances out of reach in a row before giving up
// The turns of the push wanted tried where its stance is not usable: 30 degrees at a time,
// up to 90 either way, and on to 180 once stances nearer the goal were out of reach.
constexpr double kSideTurn = 30.0 * kPi / 180.0;  // rad
constexpr int kSideTurns = 6, kSideTurnsOutOfReach = 11;
// Among obstacles a delivery straight to the goal can sit in front of a wall for ever: it ends
// as stuck when the object has come no kStallProgress nearer the goal in kStallTime; a leg of a
// planned delivery (nearer its sub-goal) sooner, and a new way is planned from where it lies.
constexpr double kStallTime = 300.0;     // s
constexpr double kLegStallTime = 150.0;  // s
constexpr double kStallProgress = 0.01;  // m
// A corridor's candidate pushes: the goal direction turned by up to kCorridorTurn either way
// (in three steps), the first whose predicted object motion (kLookahead of it) stays inside.
constexpr double kCorridorTurn = 0.7;  // rad
constexpr double kLookahead = 0.05;    // m
constexpr double kPushStep = 0.005;    // m: a push shortened to stay on the table
// A goal with a heading: each query asks for the rotation still wanted, all of it within the
// offset of the goal, in proportion to the push before that, at most kMaxQueryTurn.
constexpr double kMaxQueryTurn = 0.6;  // rad
// At the goal with the heading off, pushes chosen for their rotation, each at most kTurnPush
// long; from where the robot stands when its nearest sample there is within kTurnHere in the
// regression's key space, else from a special-case stance.
constexpr double kTurnPush = 0.04;  // m
constexpr double kTurnHere = 0.03;  // m

/// Adds a stance to be passed over for a while: the last few are kept.
void pass_over(std::vector<Vec2>& stances, Vec2 p) {
  stances.push_back(p);
  if (stances.size() > kPassedOver) stances.erase(stances.begin());
}

/// One learned delivery (Algorithm 2) as it runs: its mode, the stances it remembers, its
/// result. Each round judges the settled poses, then acts in the mode the last round left.
class LearnedDelivery {
 public:
  LearnedDelivery(Rig& rig, KernelRegression& reg, const DeliveryRequest& request,
                  const std::function<void(const PushSample&)>& on_push, const DeliveryLeg* leg)
      : rig_(rig),
        reg_(reg),
        rq_(request),
        goal_(request.goal),
        on_push_(on_push),
        leg_(leg),
        scene_(rig.scene()),
        obstacles_(!scene_.obstacles.empty()),
        t0_(rig.time()),
        rec_(request.record_track, goal_.position, goal_.heading),
        offset_(request.options.offset > 0.0
                    ? request.options.offset
                    : std::max(kMinOffset, reg.quantile_s(kOffsetQuantile))),
        slow_radius_(leg && leg->coarse ? kCoarseSlowRadius : kSteerSlowRadius),
        mode_(leg && leg->start_special ? Mode::kSpecial : Mode::kGeneral),
        unreached_(leg && leg->unreached ? *leg->unreached : own_unreached_) {}

  DeliveryResult run();

 private:
  // General: steer continuously along the regression's push. Special: choose a stance and
  // walk there, then push. Follow: repeat a push that worked. Turn: at the goal, turn the
  // object to its heading.
  enum class Mode { kGeneral, kSpecial, kFollow, kTurn };
  enum class SteerEnd { kCheck, kSpecial, kLeave, kTurn };
  using Verdict = std::optional<Outcome>;

  Verdict judge_round(bool first);
  Verdict general();
  Verdict special();
  Verdict follow();
  void turn();
  Verdict push(Vec2 r_O, bool came_from_special, bool following);
  SteerEnd steer();
  bool judged_here(const Pose2& X_WO, Vec2 robot) const;
  bool wants_turn(const Pose2& X_WO) const;
  double wanted_turn(double theta, double dist) const;
  GeneralResult query_general(Vec2 p_O, Vec2 s_O, double turn) const;
  SpecialResult query_special(Vec2 s_O, double turn, const std::vector<Vec2>& avoid) const;
  Vec2 general_push(Vec2 p_O, Vec2 to_goal_W, const Pose2& X_WO) const;
  bool usable(const SettledPoses& s, Vec2 p_O) const;
  bool walk_to(const Pose2& X_WO, Vec2 p_O);
  PushResult discrete_push(Vec2 r_W, double length, bool keep);
  PushResult push_along(Vec2 dir_W, double length);

  Rig& rig_;
  KernelRegression& reg_;
  const DeliveryRequest& rq_;
  const Goal& goal_;
  const std::function<void(const PushSample&)>& on_push_;
  const DeliveryLeg* leg_;
  const SceneDef& scene_;
  const bool obstacles_;  // the scene has some
  const double t0_;       // s
  DeliveryResult res_;
  TrackRecorder rec_;
  const double offset_;       // |s| of the queries (m)
  const double slow_radius_;  // m
  Mode mode_;
  // The round's settled poses and what follows from them.
  SettledPoses s_;
  Vec2 to_goal_;  // W (m)
  // The special case.
  std::vector<Vec2> avoid_;          // stances that led nowhere (object frame, m)
  std::optional<Vec2> last_stance_;  // the last stance chosen (object frame, m)
  double last_stance_error_ = 0.0;   // the distance to the goal when it was chosen (m)
  int unreachable_ = 0;              // stances in a row the robot could not get to
  UnreachedStances own_unreached_;
  UnreachedStances& unreached_;  // a leg's are its delivery's
  double along_side_ = 0.0;      // the way the last stance off the goal direction turned (+-1)
  Vec2 follow_r_;                // the push followed through (object frame, m)
  // Turning at the goal.
  std::vector<Vec2> turn_avoid_;     // stances whose push did not turn the object nearer
  std::optional<Vec2> turn_stance_;  // the last turning stance walked to (object frame, m)
  double turn_stance_error_ = 0.0;   // |heading error| when it was chosen (rad)
};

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
  rec_.sample(rig_, res_);
  N.pushes = ++res_.pushes;
  PushSample smp = pr.sample;
  smp.source = SampleSource::kSupplemental;
  if (pr.object_moved && on_push_ && keep) on_push_(smp);
  return pr;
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
    rec_.sample(rig_, res_);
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
    const Vec2 r_W =
        rotate(general_push(s.X_WO.inverse_transform(s.X_WR.p), to_goal, s.X_WO), s.X_WO.theta);
    const double err = wrap_angle(std::atan2(r_W.y, r_W.x) - s.X_WR.theta);
    JobActivity& N = rig_.activity();
    N.phase = "general";
    N.has_push = true;
    N.push_from = s.X_WR.p;
    N.push_to = s.X_WR.p + r_W;
    const Steering st = steer_toward(robot, err, dist, slow_radius_);
    // Among obstacles the ways run nearer the table's edge and the boxes: steering that would
    // carry the robot onto them hands over to the special case, as a discrete push stops short.
    if (st.forward && obstacles_ && !stance_free(rig_, s.X_WR.p + unit(s.X_WR.theta) * kSegment))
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
    const SpecialResult sp = reg_.special_turn(back_O, e, turn_avoid_);
    if (!walk_to(s_.X_WO, sp.p)) {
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
  const double length =
      std::clamp(norm(r_O) * std::min(1.0, std::abs(e) / std::max(std::abs(predicted), 0.02)),
                 kMinPush, kTurnPush);
  discrete_push(rotate(r_O, rig_.settle().X_WO.theta), length, true);
  ++res_.turns;
  if (rig_.ticks() == ticks) rig_.tick();  // every round must advance time: no livelock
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
  // Among obstacles, where the robot cannot stand for the push wanted, or could not get there,
  // a push turned off the goal direction (30 degrees at a time either way) whose stance it can
  // reach is taken instead: along a wall first, toward the goal later; up to 90 degrees, and
  // past that only once the stances nearer the goal were out of reach (out of a pocket the
  // object must come back before it goes on). The side taken last is tried first: against a
  // box's face, pushes along it one way and then the other undid each other for ever.
  const int turns = unreached_.stances.empty() ? kSideTurns : kSideTurnsOutOfReach;
  const bool straight_usable = !obstacles_ || usable(s, sp.p);
  if (straight_usable) along_side_ = 0.0;
  for (int k = 1; k <= turns && !straight_usable; ++k) {
    const double sign = (k % 2 ? 1.0 : -1.0) * (along_side_ < 0.0 ? -1.0 : 1.0);
    const double side = kSideTurn * ((k + 1) / 2) * sign;
    const SpecialResult alt = query_special(rotate(s_query, side), turn, avoid_);
    if (usable(s, alt.p)) {
      sp = alt;
      along_side_ = sign;
      break;
    }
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
  rec_.sample(rig_, res_);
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
  if (obstacles_) {
    // Among obstacles the ways run nearer the table's edge: a push that would carry the robot
    // over it stops short (or, when even that is off, is not made).
    const Vec2 from = rig_.settle().X_WR.p, dir = normalized(r_W);
    while (length > 0.0 && !stance_free(rig_, from + dir * length)) length -= kPushStep;
    if (length <= 0.0) {
      // A special-case stance whose push cannot be made is passed over for a while, and time
      // passes: the same stance, chosen again at once, looped without end.
      if (came_from_special && last_stance_) pass_over(avoid_, *last_stance_);
      mode_ = Mode::kSpecial;
      last_stance_.reset();
      rig_.tick();
      return std::nullopt;
    }
  }
  // A follow-through push repeats one the strategy already holds; as a sample it would only
  // pile copies of it into the strategy.
  const PushResult pr = discrete_push(r_W, length, !following);
  const Vec2 moved = pr.after.X_WO.p - pr.before.X_WO.p;
  const bool near_goal = res_.final_error < 2.0 * goal_.tolerance;
  bool good = pr.object_moved, special = !pr.object_moved;
  if (pr.object_moved && !near_goal) {
    good = dot(normalized(moved), normalized(to_goal_)) >= std::cos(kAwayAngle);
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
        switch (mode_) {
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
    res_.final_error = norm(goal_.position - rig_.state().X_WO.p);
  }
  res_.time = rig_.time() - t0_;
  return res_;
}

}  // namespace

DeliveryResult deliver_learned(Rig& rig, KernelRegression& reg, const DeliveryRequest& request,
                               const std::function<void(const PushSample&)>& on_push,
                               const DeliveryLeg* leg) {
  return LearnedDelivery(rig, reg, request, on_push, leg).run();
}

}  // namespace pushbench
