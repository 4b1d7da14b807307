#include "engine/control/manoeuvre.h"

#include <cmath>

namespace pushbench {

MoveResult move_to(Rig& rig, Vec2 target_W) {
  const Pose2 X = rig.settle().X_WR;
  const Vec2 d = target_W - X.p;
  if (norm(d) < rig.world().scene().robot.position_tolerance) return {true, 0.0, 0.0, 0};
  face(rig, target_W);
  return move_forward(rig, dot(target_W - rig.settle().X_WR.p, unit(rig.settle().X_WR.theta)));
}

bool walk_bound_all_circle(Rig& rig, const BoundAllCircle& c, double target_angle, double max_step) {
  // Back away first: the robot has usually just pushed, so its front touches the object.
  Vec2 rel = rig.settle().X_WR.p - c.centre;
  if (norm(rel) < c.radius - 0.005) {
    const MoveResult back = move_forward(rig, -0.02);
    if (!back.reached && std::abs(back.error) > 0.01) return false;
    rel = rig.settle().X_WR.p - c.centre;
  }
  double phi = std::atan2(rel.y, rel.x);
  // Out (or in) to the nearest point of the circle.
  if (!move_to(rig, c.centre + unit(phi) * c.radius).reached) return false;
  double remaining = wrap_angle(target_angle - phi);
  while (std::abs(remaining) > 1e-3) {
    const double step = std::copysign(std::min(std::abs(remaining), max_step), remaining);
    phi += step;
    remaining -= step;
    if (!move_to(rig, c.centre + unit(phi) * c.radius).reached) return false;
  }
  return true;
}

}  // namespace pushbench
