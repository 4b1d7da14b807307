#include "engine/deliver/dipole.h"

#include <algorithm>
#include <cmath>
#include <deque>

namespace pushbench {

Vec2 dipole_direction(Vec2 robot, Vec2 object, Vec2 goal, double a) {
  return dipole_direction_along(robot, object, normalized(goal - object), a);
}

Vec2 repulsion(const std::vector<Polygon>& obstacles, Vec2 at, double radius, double range,
               double gain) {
  Vec2 sum;
  for (const Polygon& o : obstacles) {
    const Vec2 near = nearest_boundary_point(o, at);
    const bool inside = contains(o, at);
    const double gap = std::max((inside ? -1.0 : 1.0) * norm(at - near) - radius, 0.005);
    if (gap >= range) continue;
    const Vec2 away = normalized(inside ? near - at : at - near);
    sum += away * (gain * (1.0 / gap - 1.0 / range));
  }
  return sum;
}

Vec2 dipole_direction_along(Vec2 robot, Vec2 object, Vec2 d, double a) {
  const Vec2 rel = robot - object;
  const double th =
      std::atan2(cross(d, rel), dot(d, rel));  // robot's angle around the object from d
  const double c = std::cos(th), s = std::sin(th);
  return normalized(d * (c * c - a * s * s) + perp(d) * ((1.0 + a) * s * c));
}

namespace {
// The repulsive fields among obstacles, each gain * (1/d - 1/range), d the gap (m): the
// object's wanted direction turned off the obstacles within kObjectRange of its bounding disk,
// the robot's heading off those within kRobotRange of its bumper. A gain is the gap (m) at which
// the repulsion equals the goal's pull, about.
constexpr double kObjectRange = 0.15;  // m
constexpr double kObjectGain = 0.05;   // m
constexpr double kRobotRange = 0.08;   // m
constexpr double kRobotGain = 0.03;    // m
// In front of a wall the field has local minima: no kStallProgress nearer in kStallTime is stuck.
constexpr double kStallTime = 300.0;     // s
constexpr double kStallProgress = 0.01;  // m
// Pushes are counted from what the camera sees: an episode of the tracked object moving (a
// resting object moves only when pushed), with hysteresis against the tracker's noise.
constexpr int kWindow = 5;            // frames over which the object's motion is measured
constexpr double kMovingOn = 0.003;   // m per window: starts an episode (~4 sigma of noise)
constexpr double kMovingOff = 0.001;  // m per window: ends it
}  // namespace

DeliveryResult deliver_dipole(Rig& rig, const DeliveryRequest& request) {
  DeliveryResult res;
  const Vec2 goal = request.goal.position;
  const double radius = request.goal.tolerance, time_limit = request.options.time_limit;
  const double t0 = rig.time();
  TrackRecorder rec(rig, res, request.record_track, request.goal, t0);
  const SceneDef& scene = rig.scene();
  const auto& robot = scene.robot;
  bool backing = false, pushing = false;
  std::deque<Vec2> recent;  // the object's last tracked positions (m)
  Pose2 end_pose;           // the pose judged last (m, rad; W)
  JobActivity& N = rig.activity();
  N.start("dipole");
  N.phase = "field";
  N.has_goal = true;
  N.goal = goal;
  N.success_radius = radius;
  const TimeLimitScope limit(rig, t0 + time_limit);
  std::optional<StallWatch> stall;
  if (!scene.obstacles.empty()) stall.emplace(kStallTime, kStallProgress);
  try {
    while (true) {
      const TrackedState& s = rig.state();
      rec.sample(rig, res);
      res.final_error = norm(goal - s.X_WO.p);
      end_pose = s.X_WO;
      res.time = rig.time() - t0;
      auto end = judge(scene, goal, s.X_WO.p, s.X_WR.p, res.time, radius, time_limit);
      if (end == Outcome::kSuccess) {
        // Confirm on a settled pose: one noisy, late frame may flatter the approach.
        const SettledPoses& st = rig.settle();
        res.final_error = norm(goal - st.X_WO.p);
        end_pose = st.X_WO;
        end = judge(scene, goal, st.X_WO.p, st.X_WR.p, res.time, radius, time_limit);
      }
      if (rig.tracking_lost()) end = Outcome::kTrackingLost;
      if (!end && stall && stall->stalled(res.time, res.final_error)) end = Outcome::kStuck;
      if (end) {
        res.outcome = *end;
        break;
      }
      Vec2 v = dipole_direction(s.X_WR.p, s.X_WO.p, goal);
      if (!scene.obstacles.empty()) {
        // The object's way turned off the obstacles near it, and the robot's off those near it.
        const Vec2 want = normalized(
            normalized(goal - s.X_WO.p) +
            repulsion(scene.obstacles, s.X_WO.p, request.object_radius, kObjectRange, kObjectGain));
        v = normalized(dipole_direction_along(s.X_WR.p, s.X_WO.p, want) +
                       repulsion(scene.obstacles, s.X_WR.p, robot.radius, kRobotRange, kRobotGain));
      }
      // Count the circling manoeuvres: each time the field turns the robot back from the goal.
      const bool back = dot(v, normalized(goal - s.X_WO.p)) < 0.0;
      if (back && !backing) N.repositions = ++res.repositions;
      backing = back;
      recent.push_back(s.X_WO.p);
      if (recent.size() > kWindow) recent.pop_front();
      const double moved = norm(recent.back() - recent.front());
      const bool now_pushing = pushing ? moved > kMovingOff : moved > kMovingOn;
      if (now_pushing && !pushing) N.pushes = ++res.pushes;
      pushing = now_pushing;
      N.has_push = true;
      N.push_from = s.X_WR.p;
      N.push_to = s.X_WR.p + v * 0.05;
      const Steering st =
          steer_toward(robot, wrap_angle(std::atan2(v.y, v.x) - s.X_WR.theta), res.final_error);
      rig.command(st.v, st.omega);
      rig.tick();
    }
  } catch (const TimeLimitReached&) {
    res.outcome = Outcome::kTimeout;
  }
  record_end(request.goal, res.outcome == Outcome::kTimeout ? rig.state().X_WO : end_pose, res);
  rig.command(0.0, 0.0);
  res.time = rig.time() - t0;
  return res;
}

}  // namespace pushbench
