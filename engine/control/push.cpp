#include "engine/control/push.h"

#include <cmath>

namespace pushbench {

PushResult execute_push(Rig& rig, double spin_angle, double distance, double epsilon,
                        const std::function<bool()>& stop_if) {
  PushResult res;
  res.before = rig.settle();
  res.spin = spin(rig, spin_angle);
  MotionParams forward;
  forward.stop_if = stop_if;
  res.forward = move_forward(rig, distance, forward);
  res.after = rig.settle();
  res.sample = make_sample(res.before.X_WR, res.before.X_WO, res.after.X_WR, res.after.X_WO);
  res.object_moved = norm(res.after.X_WO.p - res.before.X_WO.p) > epsilon;
  return res;
}

bool approach_object(Rig& rig, double epsilon, double max_travel) {
  constexpr double kStep = 0.01;  // m per creep
  const Vec2 start = rig.settle().X_WR.p;
  const Vec2 o0 = rig.settle().X_WO.p;
  face(rig, o0);
  while (norm(rig.settle().X_WR.p - start) < max_travel) {
    const MoveResult m = move_forward(rig, kStep);
    if (norm(rig.settle().X_WO.p - o0) > epsilon) return true;
    if (!m.reached && std::abs(m.error) > 0.5 * kStep) return false;  // blocked, not by the object
    // Re-aim at the marker: it may be off the line we started on.
    const Vec2 to = rig.settle().X_WO.p - rig.settle().X_WR.p;
    if (std::abs(wrap_angle(std::atan2(to.y, to.x) - rig.settle().X_WR.theta)) > 0.05)
      face(rig, rig.settle().X_WO.p);
  }
  return false;
}

}  // namespace pushbench
