// Delivery of an object to a goal with a learned pushing strategy (paper Algorithm 2).
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "engine/api/params.h"
#include "engine/control/manoeuvre.h"
#include "engine/core/polygon.h"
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
  int repositions = 0;  // special-case (or dipole circling) manoeuvres
  // Lengths of the tracked paths (m), counted between points kPathStep apart: summed frame to
  // frame, the tracker's noise on a resting object (0.5 mm a frame) made up a fifth of the
  // object's path.
  double robot_path = 0.0;
  double object_path = 0.0;
  std::vector<Vec2> robot_track;   // tracked robot positions, one per control tick (m)
  std::vector<Vec2> object_track;  // tracked marker positions, one per control tick (m)
  // With a goal heading: |goal heading - tracked heading| once per simulated second (rad).
  std::vector<double> heading_errors;
  double final_heading_error = 0.0;  // goal heading less the object's at the end (rad); 0: none
  Pose2 final_pose;                  // the object's marker pose at the end, as tracked (m, rad; W)
  // With a goal heading and an outline to judge by: the coverage of the goal's outline at the
  // end, and the best over the delivery (tracked poses, each control tick); -1: not judged.
  double coverage = -1.0, best_coverage = -1.0;
  std::vector<double> coverages;  // the coverage once per simulated second, where judged
  // Simulated time from the start until the tracked object first lay within the paper's rule
  // (2.2 cm, and 10 degrees with a heading), and within the goal's own tolerances (s); -1: never.
  double time_to_paper = -1.0, time_to_tolerance = -1.0;
  int turns = 0;  // pushes made to turn the object at the goal
  // Among obstacles (deliver_planned):
  int replans = 0;  // plans after the first (strayed, or the way was blocked)
  // Plans whose way passes an obstacle on another side than the way before (that side blocked).
  int side_changes = 0;
  double longest_no_gain = 0.0;    // the longest time without 5 cm gained along the way (s)
  int robot_plans = 0;             // re-positionings that needed the robot's own planned way
  double touch_time = 0.0;         // simulated time the object touched an obstacle (s)
  std::vector<Vec2> planned_path;  // the first planned way of the marker (m)
  double way_length = 0.0;  // the way a planned delivery would take from the start (m); 0: none
  double time_limit = 0.0;  // the simulated time the delivery was given (s)
  // Why it ended where it did, in words, when that is more than its outcome says (a goal the
  // rule refused, a delivery that gained nothing along its way); "" otherwise.
  std::string why;
  std::string refused;  // the one rule's verdict on a goal it refused ("no_room", ...); "": run
  bool success() const { return outcome == Outcome::kSuccess; }
};

/// A delivery succeeds with the object's marker this near its goal (m): the paper's 10 px ...
inline constexpr double kSuccessRadius = 0.022;
/// ... and, with a goal heading, the marker frame's heading this near it (rad).
inline constexpr double kHeadingTolerance = 10.0 * kPi / 180.0;
/// The bound-all circle's room beyond the robot's and the object's radii (m).
inline constexpr double kCircleMargin = 0.03;

/// Where a delivery is to end, and how near counts as there.
struct Goal {
  Vec2 position;                                 // W (m)
  std::optional<double> heading;                 // the marker frame's there (rad, W); none: any
  double tolerance = kSuccessRadius;             // m
  double heading_tolerance = kHeadingTolerance;  // rad
  // Success at this coverage or more instead (needs the heading). The outline it is judged and
  // reported on is the judge's alone, as a referee holds it: the delivery asks only whether it
  // has arrived.
  std::optional<double> coverage;
  Polygon judge_footprint;  // the outline in the marker frame (m), with a heading; empty: none
  Pose2 pose() const { return {position, heading.value_or(0.0)}; }
  /// Tight: asks more than the paper's rule, so that the fine placement finishes it.
  bool tight() const {
    return coverage || tolerance < kSuccessRadius || heading_tolerance < kHeadingTolerance;
  }
};

/// The goal at `position` (and `heading`) with the user's tolerances; `footprint` (marker
/// frame, m) is kept for the judge with a heading.
Goal make_goal(Vec2 position, std::optional<double> heading, const GoalTolerance& tolerance,
               const Polygon& footprint);
/// The coverage of the goal's outline by the object at `X_WO` (needs a heading and a footprint).
double goal_coverage(const Goal& goal, const Pose2& X_WO);
/// Whether the object at `X_WO` is within the goal's tolerances (position and heading, or the
/// coverage).
bool within(const Goal& goal, const Pose2& X_WO);
/// The result's end: the final pose, its errors and (with the judge's outline) its coverage.
void record_end(const Goal& goal, const Pose2& X_WO, DeliveryResult& r);

/// One delivery as it is asked for.
struct DeliveryRequest {
  Goal goal;
  DeliveryOptions options;  // k and Kw (the caller's regression's), the offset, the time limit
  // The object's bounding radius about its marker (m): all the learner is told of its shape.
  double object_radius = 0.15;
  bool record_track = true;  // keep the tracks in the result
};

/// A request to deliver to `position` with the defaults otherwise.
inline DeliveryRequest delivery_to(Vec2 position) {
  DeliveryRequest r;
  r.goal.position = position;
  return r;
}

/// The regression parameters the options ask for.
RegressionParams regression_params(const DeliveryOptions& options);

/// The end of a delivery, if it has come: the object within `radius` of `goal`, the robot or
/// the object off the table, or the time limit passed; nothing while it goes on.
std::optional<Outcome> judge(const SceneDef& scene, Vec2 goal, Vec2 object, Vec2 robot,
                             double elapsed, double radius, double time_limit);
/// The same for a goal with its tolerances, the heading judged too when it has one and
/// `heading_judged`.
std::optional<Outcome> judge(const SceneDef& scene, const Goal& goal, const Pose2& object,
                             Vec2 robot, double elapsed, double time_limit,
                             bool heading_judged = true);
/// The heading still to turn (rad, in (-pi, pi]): 0 without a goal heading.
double heading_error(const Goal& goal, double theta);

/// The bound-all circle around the tracked marker for an object of `object_radius` (m).
BoundAllCircle bound_all(const Rig& rig, Vec2 marker_W, double object_radius);

/// Watches a delivery's progress: stalled once the distance to the goal has not fallen by
/// `progress` (m) within `window` (s).
class StallWatch {
 public:
  StallWatch(double window, double progress) : window_(window), progress_(progress) {}
  bool stalled(double time, double distance);  // time (s), distance to the goal (m)

 private:
  double window_, progress_;  // s, m
  double best_ = 0.0, since_ = 0.0;
  bool started_ = false;
};

/// The least step (m) a tracked path is counted in. Two frames of a resting pose differ by the
/// tracker's noise (0.5 mm a coordinate: more than 5 mm once in e^25 frames; at 2 mm still 2 cm
/// in 10 s), and a 5 mm chord of a 5 cm turn is 0.04 % short of its arc.
inline constexpr double kPathStep = 0.005;

/// Adds up a delivery's path lengths, closest approach, coverages and times on every control
/// tick while it lives (the rig's tick measure, whatever motion runs: steering, pushes, walks),
/// and keeps the tracks if `on`. Not copyable: the rig calls it where it is.
class TrackRecorder {
 public:
  TrackRecorder(Rig& rig, DeliveryResult& result, bool on, const Goal& goal, double t0);
  ~TrackRecorder();
  TrackRecorder(const TrackRecorder&) = delete;
  TrackRecorder& operator=(const TrackRecorder&) = delete;
  /// Samples the rig's tracked state now (once a tick: a second call in a tick does nothing).
  void sample(const Rig& rig, DeliveryResult& r);

 private:
  Rig& rig_;
  std::function<void(const Rig&)> before_;  // the measure this one replaced
  bool on_;
  Goal goal_;
  double t0_;                   // the delivery's start (s, simulated)
  double next_heading_ = -1.0;  // simulated time of the next heading error sample (s)
  long last_tick_ = -1;
  Vec2 last_robot_, last_object_;  // m, where each path was last counted to
};

/// Special-case stances the robot could not get to, and where the object lay then: among
/// obstacles they rule out their neighbours (a slot between the object and a box is free as a
/// point but closed) until the object has moved.
struct UnreachedStances {
  std::vector<Vec2> stances;  // W (m)
  Pose2 object;               // X_WO when the first was recorded (m, rad)
  /// Records `stance_W` as out of reach with the object at `X_WO`.
  void add(Vec2 stance_W, const Pose2& X_WO);
  /// Forgets them once the object lies more than 1 cm or 0.1 rad from where it lay then.
  void forget_if_moved(const Pose2& X_WO);
  /// True when `stance_W` lies within 4 cm of one of them.
  bool rules_out(Vec2 stance_W) const;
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
  /// case's candidate pushes (the goal direction turned a little either way), the first whose
  /// predicted object motion ends inside is taken.
  std::function<bool(const Pose2&)> inside;
  Polygon footprint;           // marker frame (m): the outline the robot's own way keeps out of
  bool start_special = false;  // begin with the special case: choose a stance, walk there
  bool coarse = false;         // an intermediate sub-goal: full speed up to it, no fine approach
  bool heading_judged = true;  // false: the goal's heading steers the pushes, not the ending
  // Kept from leg to leg (a leg that ends stuck on them is followed by one from the same pose).
  UnreachedStances* unreached = nullptr;
};

/// Pushes the object to the request's goal with the strategy in `regression`. Every push is
/// reported to `on_push` as a supplemental sample; the caller decides whether to keep it.
DeliveryResult deliver_learned(Rig& rig, KernelRegression& regression,
                               const DeliveryRequest& request,
                               const std::function<void(const PushSample&)>& on_push = nullptr,
                               const DeliveryLeg* leg = nullptr);

}  // namespace pushbench
