// Delivery of an object to a goal with a learned pushing strategy (paper Algorithm 2).
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "engine/control/manoeuvre.h"
#include "engine/strategy/regression.h"

namespace pushbench {

// kNoPath: the planner found no way to the goal. kLeft: a leg of a planned delivery ended at
// its caller's request (never a delivery's final outcome).
enum class Outcome { kSuccess, kOutOfBounds, kTimeout, kStuck, kTrackingLost, kNoPath, kLeft };
const char* outcome_name(Outcome o);

/// What a delivery did, for tables and figures.
struct DeliveryResult {
  Outcome outcome = Outcome::kStuck;
  double time = 0.0;         // simulated time taken (s)
  double final_error = 0.0;  // object marker to goal at the end (m)
  double closest = 1e9;      // least tracked distance of the object marker to the goal (m)
  int pushes = 0;
  int repositions = 0;             // special-case (or dipole circling) manoeuvres
  double robot_path = 0.0;         // length of the robot's tracked path, frame to frame (m)
  double object_path = 0.0;        // length of the object's tracked path, frame to frame (m)
  std::vector<Vec2> robot_track;   // tracked robot positions, one per control tick (m)
  std::vector<Vec2> object_track;  // tracked marker positions, one per control tick (m)
  // With a goal heading: |goal heading - tracked heading| once per simulated second (rad).
  std::vector<double> heading_errors;
  double final_heading_error = 0.0;  // goal heading less the object's at the end (rad); 0: none
  int turns = 0;                     // pushes made to turn the object at the goal
  // Among obstacles (deliver_planned):
  int replans = 0;                 // plans after the first (strayed, or the way was blocked)
  int robot_plans = 0;             // re-positionings that needed the robot's own planned way
  double touch_time = 0.0;         // simulated time the object touched an obstacle (s)
  std::vector<Vec2> planned_path;  // the first planned way of the marker (m)
  std::vector<double> plan_ms;     // wall time of each object-path query (ms)
  bool success() const { return outcome == Outcome::kSuccess; }
};

struct DeliveryParams {
  RegressionParams regression;
  double offset = 0.0;  // |s| of the query (m); 0 = a quantile of the strategy's |s|
  // The paper sets the offset "near the range" of the strategy's |s|. A high quantile, because
  // the large pushes' directions are the reliable ones (tracking noise and slip matter less);
  // measured against the median in docs/RESULTS.md ("Parameter choices").
  double offset_quantile = 0.9;
  double success_radius = 0.022;  // m (paper: 10 px)
  double time_limit = 480.0;      // s (paper: 8 minutes)
  double away_angle = 1.05;       // rad (60 deg): a push that moved the object further than
                                  // this off the goal direction triggers the special case
  double max_push = 0.08;         // cap on one push (m)
  double min_push = 0.008;        // shortest push near the goal (m)
  double epsilon = 0.002;         // an object that moved less than this did not move (m)
  double object_radius = 0.15;    // bounding radius of the object about its marker (m)
  double circle_margin = 0.03;    // extra space of the bound-all circle (m)
  bool record_track = true;
  // Continuous general case: the robot steers along the regression's push direction every frame
  // (the paper's "continuous small pushes"), judged and sampled per segment of travel.
  bool continuous = true;
  double segment = 0.02;              // robot travel per judged segment / supplemental sample (m)
  double speed = 0.05;                // forward speed far from the goal (m/s)
  double slow_radius = 0.10;          // slow down within this distance of the goal (m)
  double turn_in_place = 0.5;         // spin on the spot above this heading error (rad)
  double heading_gain = 3.0;          // turn rate per rad of heading error while driving (1/s)
  double segment_timeout = 8.0;       // a segment that takes longer than this counts as stuck (s)
  double straight_tolerance = 0.035;  // heading change below which a segment is a sample (rad)
  // Report straight continuous segments as supplemental samples. Off, because segments of a
  // steered curve crowd out the strategy's own pushes (docs/RESULTS.md, "Parameter choices").
  bool sample_segments = false;
  int strikes = 3;             // segments in a row off the goal direction before re-positioning
  bool follow_through = true;  // repeat a working special-case push before the general case
  bool avoid_failed_stances = true;  // special case: skip stances that recently led nowhere
  double stance_progress = 0.03;     // a stance led somewhere if the goal got this much nearer (m)
  // Among obstacles, a stance the robot could not get to rules out the others this near it
  // until the object has moved or turned this much.
  double unreached_radius = 0.04;  // m; 0 = off
  double unreached_move = 0.01;    // m
  double unreached_turn = 0.1;     // rad
  // Re-positioning drives out to the bound-all circle and along it in one motion, and on to the
  // stance without stopping on the circle first (the paper: out, along, in, as separate moves).
  bool smooth_walk = true;
  // Among obstacles, a delivery straight to the goal can sit in front of a wall for ever: it
  // ends as stuck when the object has come no `stall_progress` nearer the goal in `stall_time`.
  double stall_time = 300.0;     // s; 0 = never
  double stall_progress = 0.01;  // m
  // A leg of a planned delivery likewise (nearer its sub-goal), sooner: the sub-goal is near,
  // and a new way is planned from where the object lies (one jammed against a box was pushed
  // to and fro along it until the time ran out).
  double leg_stall_time = 150.0;  // s; 0 = never
  // A goal with an orientation (issue 18): the object's marker frame turned to `heading` in W.
  // The queries gain the rotation still wanted (the regression's general_turn/special_turn):
  // all of it within `offset` of the goal, in proportion to the push before that. Without a
  // heading every query and every outcome is the position-only one, bit for bit.
  std::optional<double> heading;                // rad, W; none = the position alone
  double heading_tolerance = 10.0 * kPi / 180;  // rad: success within this of `heading`
  // false: the heading steers the pushes but the goal counts as reached on its position alone
  // (a planned delivery's intermediate sub-goals).
  bool heading_required = true;
  double max_query_turn = 0.6;  // rad: the most rotation one query asks for
  // Near the goal with the heading still off, the object is turned by pushes chosen for their
  // rotation, each at most this long (m): a turn on the spot, not a journey.
  double turn_push = 0.04;  // m
  // The turn is pushed from where the robot stands when its nearest sample there is this near
  // in the regression's key space, else from a special-case stance.
  double turn_here = 0.03;  // m
};

/// The end of a delivery, if it has come: the object within `success_radius` of the goal, the
/// robot or the object off the table, or the time limit passed; nothing while it goes on.
std::optional<Outcome> judge(const SceneDef& scene, Vec2 goal, Vec2 object, Vec2 robot,
                             double elapsed, double success_radius, double time_limit);
/// The same with the object's heading judged too, when `P` has one that is required.
std::optional<Outcome> judge(const SceneDef& scene, Vec2 goal, const Pose2& object, Vec2 robot,
                             double elapsed, const DeliveryParams& P);
/// The heading still to turn (rad, in (-pi, pi]): 0 without a goal heading.
double heading_error(const DeliveryParams& P, double theta);

/// Bound-all circle around the tracked marker for these parameters and robot.
BoundAllCircle bound_all(const Rig& rig, Vec2 marker_W, const DeliveryParams& params);

/// Watches a delivery's progress: stalled once the distance to the goal has not fallen by
/// `progress` within `window` (both 0 or less: never).
class StallWatch {
 public:
  StallWatch(double window, double progress) : window_(window), progress_(progress) {}
  bool stalled(double time, double distance);  // time (s), distance to the goal (m)

 private:
  double window_, progress_;  // s, m
  double best_ = 0.0, since_ = 0.0;
  bool started_ = false;
};

/// Adds up path lengths per control tick while a delivery runs, and keeps the tracks if `on`.
class TrackRecorder {
 public:
  TrackRecorder(bool on, Vec2 goal, std::optional<double> heading = std::nullopt)
      : on_(on), goal_(goal), heading_(heading) {}
  void sample(const Rig& rig, DeliveryResult& r);

 private:
  bool on_;
  Vec2 goal_;                      // W (m)
  std::optional<double> heading_;  // W (rad)
  double next_heading_ = -1.0;     // simulated time of the next heading error sample (s)
  long last_tick_ = -1;
  Vec2 last_robot_, last_object_;  // m
};

/// Special-case stances the robot could not get to, and where the object lay then: among
/// obstacles they rule out their neighbours until the object has moved.
struct UnreachedStances {
  std::vector<Vec2> stances;  // W (m)
  Pose2 object;               // X_WO when the first was recorded (m, rad)
};

/// What a planned delivery adds to one leg of it (deliver_learned to a sub-goal).
struct DeliveryLeg {
  /// Asked every control tick with the tracked state; true ends the leg (Outcome::kLeft).
  std::function<bool(const TrackedState&)> leave;
  /// Asked every control tick, also within a push; true stops the push there and ends the leg
  /// (Outcome::kLeft) as `leave` does: the object closing on an obstacle.
  std::function<bool(const TrackedState&)> guard;
  bool ends(const TrackedState& s) const { return (leave && leave(s)) || (guard && guard(s)); }
  /// The free corridor: true when the object may be at this marker pose (W). Among the general
  /// case's candidate pushes (the goal direction turned by up to `turn` either way), the first
  /// whose predicted object motion (`lookahead` of it) ends inside is taken.
  std::function<bool(const Pose2&)> inside;
  double lookahead = 0.05;     // m of predicted object motion checked against the corridor
  Polygon footprint;           // marker frame (m): the outline the robot's own way keeps out of
  double turn = 0.7;           // rad: the widest candidate turned off the goal direction
  bool start_special = false;  // begin with the special case: choose a stance, walk there
  // Kept from leg to leg (a leg that ends stuck on them is followed by one from the same pose).
  UnreachedStances* unreached = nullptr;
};

/// Pushes the object to `goal_W` with the strategy in `regression`. Every push is reported to
/// `on_push` as a supplemental sample; the caller decides whether to keep and add it.
DeliveryResult deliver_learned(Rig& rig, KernelRegression& regression, Vec2 goal_W,
                               const DeliveryParams& params,
                               const std::function<void(const PushSample&)>& on_push = nullptr,
                               const DeliveryLeg* leg = nullptr);

}  // namespace pushbench
