#include "engine/control/motion.h"

#include <algorithm>
#include <cmath>

namespace pushbench {

namespace {
/// Shared two-level loop. `measure()` gives the remaining amount from the latest report,
/// `settled_remaining()` the remaining amount from settled poses.
template <typename Measure, typename SettledRemaining>
MoveResult run_two_level(Rig& rig, double amount, double fast, double slow, double band, double tol,
                         bool rotation, const MotionParams& params, Measure measure,
                         SettledRemaining settled_remaining) {
  MoveResult res;
  const double t0 = rig.time();
  const double timeout = std::abs(amount) / slow + params.timeout_margin;
  double bias = 0.0;  // settled estimate minus single-frame estimate, after a failed check
  while (true) {
    const double pending = rotation ? rig.pending_rotation() : rig.pending_travel();
    const double rem = measure() + bias - pending;  // what is left once the unseen motion shows
    // Aim at half the tolerance on single frames; judge the result on settled poses.
    if (std::abs(rem) <= 0.5 * tol) {
      res.error = settled_remaining();
      if (std::abs(res.error) <= tol) {
        res.reached = true;
        break;
      }
      if (++res.corrections > params.max_corrections) break;
      bias = res.error - measure();  // correct from the averaged pose, not from one noisy frame
      continue;
    }
    if (rig.time() - t0 > timeout || (params.stop_if && params.stop_if())) {
      rig.settle();
      res.error = settled_remaining();
      break;
    }
    double speed = std::abs(rem) > band ? fast : slow;
    speed = std::min(speed, std::abs(rem) / rig.period());  // never overshoot within one tick
    const double u = std::copysign(speed, rem);
    rotation ? rig.command(0.0, u) : rig.command(u, 0.0);
    rig.tick();
  }
  rig.command(0.0, 0.0);
  res.duration = rig.time() - t0;
  return res;
}
}  // namespace

MoveResult move_forward(Rig& rig, double distance, const MotionParams& params) {
  const Pose2 start = rig.settle().X_WR;
  const Vec2 h = unit(start.theta);
  const auto& r = rig.scene().robot;
  auto measure = [&] { return distance - dot(rig.state().X_WR.p - start.p, h); };
  auto settled = [&] { return distance - dot(rig.settle().X_WR.p - start.p, h); };
  return run_two_level(rig, distance, r.max_speed, r.fine_speed, params.coarse_band,
                       r.position_tolerance, false, params, measure, settled);
}

MoveResult spin(Rig& rig, double angle, const MotionParams& params) {
  const auto& r = rig.scene().robot;
  // Accumulate heading changes frame to frame so that spins beyond half a turn work.
  const double start = rig.settle().X_WR.theta;
  double turned = 0.0, last = start;
  auto measure = [&] {
    turned += wrap_angle(rig.state().X_WR.theta - last);
    last = rig.state().X_WR.theta;
    return angle - turned;
  };
  auto settled = [&] {
    const double th = rig.settle().X_WR.theta;
    turned += wrap_angle(th - last);
    last = th;
    return angle - turned;
  };
  return run_two_level(rig, angle, r.max_turn_rate, r.fine_turn_rate, params.coarse_band_angle,
                       r.angle_tolerance, true, params, measure, settled);
}

void stop(Rig& rig) { rig.settle(); }

MoveResult face(Rig& rig, Vec2 target_W, const MotionParams& params) {
  const Pose2 X = rig.settle().X_WR;
  const Vec2 d = target_W - X.p;
  return spin(rig, wrap_angle(std::atan2(d.y, d.x) - X.theta), params);
}

Steering steer_toward(const RobotDef& robot, double err, double distance, double slow_radius) {
  constexpr double kTurnInPlace = 0.5;  // rad
  constexpr double kSpeed = 0.05;       // m/s
  constexpr double kHeadingGain = 3.0;  // 1/s
  if (std::abs(err) > kTurnInPlace) return {0.0, std::copysign(robot.max_turn_rate, err), false};
  const double slow = std::clamp(distance / slow_radius, robot.fine_speed / kSpeed, 1.0);
  return {kSpeed * slow, std::clamp(kHeadingGain * err, -robot.max_turn_rate, robot.max_turn_rate),
          true};
}

}  // namespace pushbench
