#include "engine/control/manoeuvre.h"

#include <algorithm>
#include <cmath>

namespace pushbench {

namespace {
constexpr double kRadialGain = 5.0;  // 1/m: heading correction per metre off the circle
constexpr double kDiffStep = 0.01;   // rad: step of the walk radius's numerical derivatives

/// The wanted direction `want` at `p` (m) with no part that carries the robot further past the
/// walk's keep line (kOnTable + kWalkSpare inside the table's edge), and back in where it is
/// past it: the walk's steering keeps to the curve, but a robot off the curve, closing in on
/// it, would otherwise drive on out.
Vec2 kept_to_table(const Rig& rig, Vec2 p, Vec2 want) {
  const double keep = kOnTable + kWalkSpare;  // m
  const Vec2 half = rig.scene().table_size * 0.5 - Vec2{keep, keep};
  const double past_x = std::abs(p.x) - half.x, past_y = std::abs(p.y) - half.y;  // m
  if (past_x > 0.0 && want.x * p.x > 0.0) want.x = 0.0;
  if (past_y > 0.0 && want.y * p.y > 0.0) want.y = 0.0;
  if (past_x > 0.0) want.x -= std::copysign(kRadialGain * past_x, p.x);
  if (past_y > 0.0) want.y -= std::copysign(kRadialGain * past_y, p.y);
  return want;
}
}  // namespace

double walk_radius(const Rig& rig, const BoundAllCircle& c, double angle) {
  const double keep = kOnTable + kWalkSpare;  // m
  const Vec2 half = rig.scene().table_size * 0.5 - Vec2{keep, keep};
  const Vec2 u = unit(angle);
  double reach = c.radius;
  if (u.x > 0.0) reach = std::min(reach, (half.x - c.centre.x) / u.x);
  if (u.x < 0.0) reach = std::min(reach, (-half.x - c.centre.x) / u.x);
  if (u.y > 0.0) reach = std::min(reach, (half.y - c.centre.y) / u.y);
  if (u.y < 0.0) reach = std::min(reach, (-half.y - c.centre.y) / u.y);
  return std::max(reach, rig.scene().robot.radius);
}

MoveResult move_to(Rig& rig, Vec2 target_W) {
  const Pose2 X = rig.settle().X_WR;
  const Vec2 d = target_W - X.p;
  if (norm(d) < rig.scene().robot.position_tolerance) return {true, 0.0, 0.0, 0};
  face(rig, target_W);
  return move_forward(rig, dot(target_W - rig.settle().X_WR.p, unit(rig.settle().X_WR.theta)));
}

bool drive_through(Rig& rig, const std::vector<Vec2>& points) {
  constexpr double kPassed = 0.01;  // m: a point this near is passed, on to the next
  const RobotDef& robot = rig.scene().robot;
  for (size_t i = 1; i + 1 < points.size(); ++i) {
    // What is left of the way from here (m): slowing is for its end, not each turn.
    double rest = 0.0;
    for (size_t j = i; j + 1 < points.size(); ++j) rest += norm(points[j + 1] - points[j]);
    const double t0 = rig.time();
    const double timeout =
        norm(points[i] - rig.state().X_WR.p) / robot.fine_speed + kPi / robot.max_turn_rate + 10.0;
    for (;;) {
      const Pose2 X = rig.state().X_WR;
      const Vec2 d = points[i] - X.p;
      if (norm(d) < kPassed) break;
      if (rig.time() - t0 > timeout) return false;
      const double err = wrap_angle(std::atan2(d.y, d.x) - X.theta);
      const Steering st = steer_toward(robot, err, norm(d) + rest);
      rig.command(st.v, st.omega);
      rig.tick();
    }
  }
  if (points.size() >= 2) move_to(rig, points.back());
  return true;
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
  auto radius = [&](double angle) {
    return o.keep_to_table ? walk_radius(rig, c, angle) : c.radius;
  };
  auto at = [&](double angle) { return c.centre + unit(angle) * radius(angle); };
  // Out (or in) to the nearest point of the circle.
  if (o.separate_step_out && !move_to(rig, at(phi)).reached) return false;
  double arc = wrap_angle(target_angle - phi);
  if (o.direction > 0 && arc < 0.0) arc += 2.0 * kPi;
  if (o.direction < 0 && arc > 0.0) arc -= 2.0 * kPi;
  const double off0 = std::abs(norm(rel) - radius(phi));
  if (std::abs(arc) > 0.1 || (!o.separate_step_out && off0 > 0.01)) {
    // Drive along the circle without stopping: steer to the walk's tangent, corrected toward
    // its radius. Well inside the circle (stepping out in the same motion), head straight out
    // first.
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
      // The walk's radius here and its first two derivatives in the angle (m, m/rad, m/rad^2).
      const double r = radius(now);
      const double r_plus = radius(now + kDiffStep);
      const double r_minus = radius(now - kDiffStep);
      const double dr = (r_plus - r_minus) / (2.0 * kDiffStep);
      const double ddr = (r_plus - 2.0 * r + r_minus) / (kDiffStep * kDiffStep);
      const double off = norm(d) - r;  // m, negative inside
      if (left <= 0.05 && (o.separate_step_out || std::abs(off) < 0.01)) break;
      const Vec2 radial = unit(now);
      const Vec2 tangent = normalized(perp(radial) * r + radial * dr) * dir;
      // Curvature of the walk (1/m): the circle's 1/r, a straight edge's 0.
      const double curvature = (r * r + 2.0 * dr * dr - r * ddr) / std::pow(r * r + dr * dr, 1.5);
      const double along = o.separate_step_out ? 1.0
                           : left > 0.05       ? std::clamp(1.0 + off / 0.04, 0.0, 1.0)
                                               : 0.0;
      Vec2 want = tangent * along - radial * (kRadialGain * off);
      if (o.keep_to_table) want = kept_to_table(rig, s.X_WR.p, want);
      const double err = wrap_angle(std::atan2(want.y, want.x) - s.X_WR.theta);
      if (std::abs(err) > 0.5) {
        rig.command(0.0, std::copysign(robot.max_turn_rate, err));
      } else {
        // Slow down for the last part so the stop lands near the target.
        const double to_go = o.separate_step_out ? left * r : std::max(left * r, std::abs(off));
        const double speed =
            std::clamp(to_go / 0.05, robot.fine_speed / robot.max_speed, 1.0) * robot.max_speed;
        rig.command(speed, std::clamp(3.0 * err + dir * along * speed * curvature,
                                      -robot.max_turn_rate, robot.max_turn_rate));
      }
      rig.tick();
    }
    rig.settle();
  }
  if (!o.exact_end) return true;
  // The last bit exactly, as a straight move.
  return move_to(rig, at(target_angle)).reached;
}

}  // namespace pushbench
