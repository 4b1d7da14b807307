#include "engine/control/manoeuvre.h"

#include <algorithm>
#include <cmath>

namespace pushbench {

namespace {
constexpr double kRadialGain = 5.0;  // 1/m: heading correction per metre off the circle
}  // namespace

MoveResult move_to(Rig& rig, Vec2 target_W) {
  const Pose2 X = rig.settle().X_WR;
  const Vec2 d = target_W - X.p;
  if (norm(d) < rig.scene().robot.position_tolerance) return {true, 0.0, 0.0, 0};
  face(rig, target_W);
  return move_forward(rig, dot(target_W - rig.settle().X_WR.p, unit(rig.settle().X_WR.theta)));
}

bool walk_bound_all_circle(Rig& rig, const BoundAllCircle& c, double target_angle,
                           const WalkOptions& o) {
  // Back away first: the robot has usually just pushed, so its front touches the object.
  Vec2 rel = rig.settle().X_WR.p - c.centre;
  if (norm(rel) < c.radius - 0.005) {
    const MoveResult back = move_forward(rig, -0.02);
    if (!back.reached && std::abs(back.error) > 0.01) return false;
    rel = rig.settle().X_WR.p - c.centre;
  }
  double phi = std::atan2(rel.y, rel.x);
  // Out (or in) to the nearest point of the circle.
  if (o.separate_step_out && !move_to(rig, c.centre + unit(phi) * c.radius).reached) return false;
  double arc = wrap_angle(target_angle - phi);
  if (o.direction > 0 && arc < 0.0) arc += 2.0 * kPi;
  if (o.direction < 0 && arc > 0.0) arc -= 2.0 * kPi;
  const double off0 = std::abs(norm(rel) - c.radius);
  if (std::abs(arc) > 0.1 || (!o.separate_step_out && off0 > 0.01)) {
    // Drive along the circle without stopping: steer to the tangent, corrected toward the radius.
    // Well inside the circle (stepping out in the same motion), head straight out first.
    const auto& robot = rig.scene().robot;
    const double dir = arc > 0.0 ? 1.0 : -1.0;
    const double t0 = rig.time();
    const double timeout =
        (std::abs(arc) * c.radius + (o.separate_step_out ? 0.0 : off0)) / robot.fine_speed + 10.0;
    double left = std::abs(arc), last = phi;
    while (rig.time() - t0 < timeout) {
      const TrackedState& s = rig.state();
      const Vec2 d = s.X_WR.p - c.centre;
      const double now = std::atan2(d.y, d.x);
      left -= dir * wrap_angle(now - last);
      last = now;
      const double off = norm(d) - c.radius;  // m, negative inside
      if (left <= 0.05 && (o.separate_step_out || std::abs(off) < 0.01)) break;
      const Vec2 radial = unit(now);
      const double along = o.separate_step_out ? 1.0
                           : left > 0.05       ? std::clamp(1.0 + off / 0.04, 0.0, 1.0)
                                               : 0.0;
      const Vec2 want = perp(radial) * (dir * along) - radial * (kRadialGain * off);
      const double err = wrap_angle(std::atan2(want.y, want.x) - s.X_WR.theta);
      if (std::abs(err) > 0.5) {
        rig.command(0.0, std::copysign(robot.max_turn_rate, err));
      } else {
        // Slow down for the last part so the stop lands near the target.
        const double to_go =
            o.separate_step_out ? left * c.radius : std::max(left * c.radius, std::abs(off));
        const double speed =
            std::clamp(to_go / 0.05, robot.fine_speed / robot.max_speed, 1.0) * robot.max_speed;
        rig.command(speed, std::clamp(3.0 * err + dir * along * speed / c.radius,
                                      -robot.max_turn_rate, robot.max_turn_rate));
      }
      rig.tick();
    }
    rig.settle();
  }
  if (!o.exact_end) return true;
  // The last bit exactly, as a straight move.
  return move_to(rig, c.centre + unit(target_angle) * c.radius).reached;
}

}  // namespace pushbench
