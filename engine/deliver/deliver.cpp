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
  r.closest = std::min(r.closest, norm(goal_ - s.X_WO.p));
  if (heading_ && rig.time() >= next_heading_) {
    r.heading_errors.push_back(std::abs(wrap_angle(*heading_ - s.X_WO.theta)));
    next_heading_ = (next_heading_ < 0.0 ? rig.time() : next_heading_) + 1.0;
  }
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
