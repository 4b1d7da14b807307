#include "engine/deliver/deliver.h"

#include <algorithm>
#include <cmath>

#include "engine/control/push.h"
#include "engine/control/reposition.h"
#include "engine/core/overlap.h"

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
  if (goal.coverage && heading_judged) {
    if (goal_coverage(goal, object) >= *goal.coverage) return Outcome::kSuccess;
    return judge(scene, goal.position, object.p, robot, elapsed, -1.0, time_limit);
  }
  const bool turned = !goal.heading || !heading_judged ||
                      std::abs(heading_error(goal, object.theta)) < goal.heading_tolerance;
  // Not yet turned: everything but success is judged as before.
  return judge(scene, goal.position, object.p, robot, elapsed, turned ? goal.tolerance : -1.0,
               time_limit);
}

Goal make_goal(Vec2 position, std::optional<double> heading, const GoalTolerance& tolerance,
               const Polygon& footprint) {
  Goal g;
  g.position = position;
  g.heading = heading;
  g.tolerance = tolerance.position;
  g.heading_tolerance = deg2rad(tolerance.heading);
  g.coverage = tolerance.coverage;
  if (heading) g.judge_footprint = footprint;
  return g;
}

double goal_coverage(const Goal& goal, const Pose2& X_WO) {
  return coverage(goal.judge_footprint, X_WO, goal.pose());
}

void record_end(const Goal& goal, const Pose2& X_WO, DeliveryResult& r) {
  r.final_pose = X_WO;
  r.final_error = norm(goal.position - X_WO.p);
  r.final_heading_error = heading_error(goal, X_WO.theta);
  if (goal.heading && !goal.judge_footprint.empty()) {
    r.coverage = goal_coverage(goal, X_WO);
    r.best_coverage = std::max(r.best_coverage, r.coverage);
  }
}

bool within(const Goal& goal, const Pose2& X_WO) {
  if (goal.coverage) return goal_coverage(goal, X_WO) >= *goal.coverage;
  return norm(goal.position - X_WO.p) < goal.tolerance &&
         std::abs(heading_error(goal, X_WO.theta)) < goal.heading_tolerance;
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

TrackRecorder::TrackRecorder(Rig& rig, DeliveryResult& result, bool on, const Goal& goal, double t0)
    : rig_(rig), on_(on), goal_(goal), t0_(t0) {
  before_ = rig_.set_tick_measure([this, &result](const Rig& r) { sample(r, result); });
}

TrackRecorder::~TrackRecorder() { rig_.set_tick_measure(std::move(before_)); }

void TrackRecorder::sample(const Rig& rig, DeliveryResult& r) {
  if (rig.ticks() == last_tick_) return;
  const TrackedState& s = rig.state();
  // Path lengths always, in steps of at least kPathStep; the tracks themselves only when asked
  // for (they are large).
  if (last_tick_ < 0) {
    last_robot_ = s.X_WR.p;
    last_object_ = s.X_WO.p;
  }
  if (const double d = norm(s.X_WR.p - last_robot_); d >= kPathStep) {
    r.robot_path += d;
    last_robot_ = s.X_WR.p;
  }
  if (const double d = norm(s.X_WO.p - last_object_); d >= kPathStep) {
    r.object_path += d;
    last_object_ = s.X_WO.p;
  }
  r.closest = std::min(r.closest, norm(goal_.position - s.X_WO.p));
  const bool judged = goal_.heading && !goal_.judge_footprint.empty();
  const double c = judged ? goal_coverage(goal_, s.X_WO) : -1.0;
  if (judged) r.best_coverage = std::max(r.best_coverage, c);
  if (goal_.heading && rig.time() >= next_heading_) {
    r.heading_errors.push_back(std::abs(heading_error(goal_, s.X_WO.theta)));
    if (judged) r.coverages.push_back(c);
    next_heading_ = (next_heading_ < 0.0 ? rig.time() : next_heading_) + 1.0;
  }
  const double t = rig.time() - t0_;
  if (r.time_to_paper < 0.0 && norm(goal_.position - s.X_WO.p) < kSuccessRadius &&
      std::abs(heading_error(goal_, s.X_WO.theta)) < kHeadingTolerance)
    r.time_to_paper = t;
  // A coverage goal is judged by the coverage computed above, not computed twice.
  if (r.time_to_tolerance < 0.0 && (goal_.coverage ? c >= *goal_.coverage : within(goal_, s.X_WO)))
    r.time_to_tolerance = t;
  last_tick_ = rig.ticks();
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

}  // namespace pushbench
