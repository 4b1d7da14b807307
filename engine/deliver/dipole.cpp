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

DeliveryResult deliver_dipole(Rig& rig, Vec2 goal, const DipoleParams& P) {
  DeliveryResult res;
  TrackRecorder rec(P.record_track, goal);
  const SceneDef& scene = rig.scene();
  const auto& robot = scene.robot;
  const double t0 = rig.time();
  bool backing = false, pushing = false;
  // Pushes are counted from what the camera sees: an episode of the tracked object moving (a
  // resting object moves only when pushed), with hysteresis against the tracker's noise.
  constexpr int kWindow = 5;            // frames over which the object's motion is measured
  constexpr double kMovingOn = 0.003;   // m per window: starts an episode (~4 sigma of noise)
  constexpr double kMovingOff = 0.001;  // m per window: ends it
  std::deque<Vec2> recent;              // the object's last tracked positions (m)
  ViewNotes& N = rig.notes();
  N = ViewNotes{};
  N.job = "dipole";
  N.phase = "field";
  N.has_goal = true;
  N.goal = goal;
  N.success_radius = P.success_radius;
  const TimeLimitScope limit(rig, t0 + P.time_limit);
  StallWatch stall(scene.obstacles.empty() ? 0.0 : P.stall_time, P.stall_progress);
  try {
    while (true) {
      const TrackedState& s = rig.state();
      rec.sample(rig, res);
      res.final_error = norm(goal - s.X_WO.p);
      res.time = rig.time() - t0;
      auto end = judge(scene, goal, s.X_WO.p, s.X_WR.p, res.time, P.success_radius, P.time_limit);
      if (end == Outcome::kSuccess) {
        // Confirm on a settled pose: one noisy, late frame may flatter the approach.
        const SettledPoses& st = rig.settle();
        res.final_error = norm(goal - st.X_WO.p);
        end = judge(scene, goal, st.X_WO.p, st.X_WR.p, res.time, P.success_radius, P.time_limit);
      }
      if (rig.tracking_lost()) end = Outcome::kTrackingLost;
      if (!end && stall.stalled(res.time, res.final_error)) end = Outcome::kStuck;
      if (end) {
        res.outcome = *end;
        break;
      }
      Vec2 v = dipole_direction(s.X_WR.p, s.X_WO.p, goal, P.a);
      if (!scene.obstacles.empty()) {
        // The object's way turned off the obstacles near it, and the robot's off those near it.
        const Vec2 want = normalized(
            normalized(goal - s.X_WO.p) +
            repulsion(scene.obstacles, s.X_WO.p, P.object_radius, P.object_range, P.object_gain));
        v = normalized(
            dipole_direction_along(s.X_WR.p, s.X_WO.p, want, P.a) +
            repulsion(scene.obstacles, s.X_WR.p, robot.radius, P.robot_range, P.robot_gain));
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
      const double err = wrap_angle(std::atan2(v.y, v.x) - s.X_WR.theta);
      if (std::abs(err) > P.turn_in_place) {
        rig.command(0.0, std::copysign(robot.max_turn_rate, err));
      } else {
        const double slow =
            std::clamp(res.final_error / P.slow_radius, robot.fine_speed / P.speed, 1.0);
        rig.command(P.speed * slow,
                    std::clamp(P.heading_gain * err, -robot.max_turn_rate, robot.max_turn_rate));
      }
      rig.tick();
    }
  } catch (const TimeLimitReached&) {
    res.outcome = Outcome::kTimeout;
    res.final_error = norm(goal - rig.state().X_WO.p);
  }
  rig.command(0.0, 0.0);
  res.time = rig.time() - t0;
  return res;
}

}  // namespace pushbench
