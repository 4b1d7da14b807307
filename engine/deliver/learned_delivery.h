// Inside the deliver module: the learned delivery (paper Algorithm 2) as a type, its mode and
// what it remembers, shared by learned.cpp (the rounds, the general case) and stances.cpp (the
// special case, follow-through and turning at the goal).
#pragma once

#include <optional>
#include <vector>

#include "engine/control/push.h"
#include "engine/deliver/deliver.h"

namespace pushbench::learned {

// The query's |s| when the options leave it to the strategy: a high quantile of the strategy's
// |s|, because the large pushes' directions are the reliable ones (tracking noise and slip
// matter less); measured against the median in docs/RESULTS.md (Fig. 11, "What was tried").
inline constexpr double kOffsetQuantile = 0.9;
inline constexpr double kMinOffset = 0.01;  // m
// A push that moved the object further than this off the goal direction calls for the special
// case (rad, 60 degrees).
inline constexpr double kAwayAngle = 1.05;
inline constexpr double kMaxPush = 0.08;   // m: the longest discrete push
inline constexpr double kMinPush = 0.008;  // m: the shortest, near the goal
inline constexpr double kEpsilon = 0.002;  // m: an object that moved less did not move
// The general case steers continuously along the regression's push direction (the paper's
// "continuous small pushes"), judged per segment of robot travel.
inline constexpr double kSegment = 0.02;        // m of robot travel per judged segment
inline constexpr double kSegmentTimeout = 8.0;  // s: a segment taking longer counts as stuck
inline constexpr int kStrikes = 3;              // segments in a row off the goal direction
// A segment or a followed-through push that carries the object towards the table's edge, within
// this of it and nearer it than the goal lies, calls for a new stance: steering and following
// judge the motion by the goal's direction, which an object drifting off on a curve keeps.
inline constexpr double kEdgeMargin = 0.1;  // m
inline constexpr double kCoarseSlowRadius =
    1e-3;  // m: a leg to an intermediate sub-goal slows at it
// The special case: a stance whose push and the pushing after it did not bring the object this
// much nearer is passed over for a while (a departure from the paper: it breaks loops).
inline constexpr double kStanceProgress = 0.03;  // m
inline constexpr int kPassedOver = 4;            // stances passed over at once
inline constexpr int kUnreachableInARow = 4;     // stances out of reach in a row before giving up
// Among obstacles a delivery straight to the goal can sit in front of a wall for ever: it ends
// as stuck when the object has come no kStallProgress nearer the goal in kStallTime; a leg of a
// planned delivery (nearer its sub-goal) sooner, and a new way is planned from where it lies.
inline constexpr double kStallTime = 300.0;     // s
inline constexpr double kLegStallTime = 150.0;  // s
inline constexpr double kStallProgress = 0.01;  // m
// A corridor's candidate pushes: the goal direction turned by up to kCorridorTurn either way
// (in three steps), the first whose predicted object motion (kLookahead of it) stays inside.
inline constexpr double kCorridorTurn = 0.7;  // rad
inline constexpr double kLookahead = 0.05;    // m
inline constexpr double kPushStep = 0.005;    // m: a push shortened to stay on the table
// A goal with a heading: each query asks for the rotation still wanted, all of it within the
// offset of the goal, in proportion to the push before that, at most kMaxQueryTurn.
inline constexpr double kMaxQueryTurn = 0.6;  // rad
// At the goal with the heading off, pushes chosen for their rotation, each at most kTurnPush
// long; from where the robot stands when its nearest sample there is within kTurnHere in the
// regression's key space, else from a special-case stance.
inline constexpr double kTurnPush = 0.04;  // m
inline constexpr double kTurnHere = 0.03;  // m
// Fine placement, for a goal tighter than the paper's rule once within it: each push is chosen
// for the motion and rotation still wanted together, from the special case's stance, as long as
// the neighbours' pushes would make that much of it, within [kPlaceMinPush, kTurnPush].
inline constexpr double kPlaceMinPush = 0.002;  // m

/// Adds a stance to be passed over for a while: the last few are kept.
inline void pass_over(std::vector<Vec2>& stances, Vec2 p) {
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
        rec_(rig, res_, request.record_track, goal_, rig.time()),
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
  // Place: within the paper's rule of a tighter goal, small pushes for what is still wanted.
  enum class Mode { kGeneral, kSpecial, kFollow, kTurn, kPlace };
  enum class SteerEnd { kCheck, kSpecial, kLeave, kTurn };
  using Verdict = std::optional<Outcome>;

  Verdict judge_round(bool first);
  Verdict general();
  Verdict special();
  Verdict follow();
  void turn();
  void place();
  bool wants_place(const Pose2& X_WO) const;
  Verdict push(Vec2 r_O, bool came_from_special, bool following);
  SteerEnd steer();
  bool judged_here(const Pose2& X_WO, Vec2 robot) const;
  bool wants_turn(const Pose2& X_WO) const;
  /// Whether the object's motion from `from` to `to` (W, m) carried it towards the table's
  /// edge: within kEdgeMargin of it, nearer than before and nearer than the goal lies.
  bool towards_edge(Vec2 from, Vec2 to) const;
  /// The unit inward normal of the table's edge nearest `p` (W).
  Vec2 away_from_edge(Vec2 p) const;
  double wanted_turn(double theta, double dist) const;
  GeneralResult query_general(Vec2 p_O, Vec2 s_O, double turn) const;
  SpecialResult query_special(Vec2 s_O, double turn, const std::vector<Vec2>& avoid) const;
  Vec2 general_push(Vec2 p_O, Vec2 to_goal_W, const Pose2& X_WO) const;
  bool usable(const SettledPoses& s, Vec2 p_O) const;
  /// Where the stance of the push wanted (`want`, object frame, m, and `dtheta`, rad, with a
  /// heading) is not usable: the strategy's push most nearly the way wanted whose stance is, is
  /// not one of `avoid` (passed over, object frame, m) and whose motion does not carry the object
  /// towards the table's edge.
  std::optional<SpecialResult> nearest_usable_push(const SettledPoses& s, Vec2 want, double dtheta,
                                                   const std::vector<Vec2>& avoid) const;
  bool walk_to(const Pose2& X_WO, Vec2 p_O);
  /// walk_to for turning and placing, where a failed walk costs a round of one tick: a stance
  /// the robot could not get to while the object lies where it was is not walked to (nor planned
  /// for) again, and one it cannot get to now joins them (`unreached_`, as the special case's).
  bool reach(const Pose2& X_WO, Vec2 p_O);
  PushResult discrete_push(Vec2 r_W, double length, bool keep);
  /// `length` (m) of a push along `r_W` from where the robot stands, shortened in kPushStep
  /// steps until its end is a place the robot can stand (on the table, clear of obstacles); 0
  /// when even the shortest is not.
  double stopped_short(Vec2 r_W, double length);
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
  Vec2 follow_r_;                // the push followed through (object frame, m)
  // Turning at the goal.
  std::vector<Vec2> turn_avoid_;     // stances whose push did not turn the object nearer
  std::optional<Vec2> turn_stance_;  // the last turning stance walked to (object frame, m)
  double turn_stance_error_ = 0.0;   // |heading error| when it was chosen (rad)
  // Fine placement.
  std::vector<Vec2> place_avoid_;     // stances whose push left the object further off
  std::optional<Vec2> place_stance_;  // the last placing stance (object frame, m)
  double place_error_ = 0.0;          // the pose error when it was chosen (m; rotation weighted)
};

}  // namespace pushbench::learned
