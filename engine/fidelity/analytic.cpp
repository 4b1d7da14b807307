#include "engine/fidelity/analytic.h"

#include <cmath>

namespace pushbench {

Wrench ground_friction(const PointPush& P, const Twist& t, Vec2 about) {
  Wrench out;
  for (const PressurePoint& q : P.support) {
    const Vec2 u = t.v + cross(t.w, q.r - P.com);
    const double n = norm(u);
    if (n < 1e-15) continue;
    const Vec2 f = u * (-q.w / n);
    out.f += f;
    out.m += cross(q.r - about, f);
  }
  return out;
}

namespace {
/// Bisection for a sign change of f on [lo, hi]; f(lo) and f(hi) must differ in sign.
template <class F>
double bisect(F f, double lo, double hi, int iterations = 44) {
  const bool lo_positive = f(lo) > 0.0;
  for (int k = 0; k < iterations; ++k) {
    const double mid = 0.5 * (lo + hi);
    ((f(mid) > 0.0) == lo_positive ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

/// The twist whose ground friction balances a force along `dir` applied at the contact: the
/// friction force points against `dir` and its moment about the contact vanishes. Searched as
/// (direction of v, rotation per unit speed): for each rotation rate the velocity's direction
/// is found where the friction force lines up, then the rate where the moment vanishes.
Twist twist_for_force(const PointPush& P, Vec2 dir) {
  const double target = std::atan2(-dir.y, -dir.x);  // the friction force's direction
  double scale = 0.0;  // the object's size, for the range of rotation rates
  for (const auto& q : P.support) scale = std::max(scale, norm(q.r - P.com));
  auto aligned = [&](double w) {  // v (unit) for rotation w whose friction points at target
    auto off = [&](double a) {
      const Wrench W = ground_friction(P, {unit(a), w}, P.contact);
      return wrap_angle(std::atan2(W.f.y, W.f.x) - target);
    };
    // Friction opposes motion: start from v along dir, the force's angle follows v's.
    const double a0 = std::atan2(dir.y, dir.x);
    return unit(bisect(off, a0 - 0.5 * kPi, a0 + 0.5 * kPi));
  };
  auto moment = [&](double w) { return ground_friction(P, {aligned(w), w}, P.contact).m; };
  const double wmax = 50.0 / std::max(scale, 1e-3);
  const double w = bisect(moment, -wmax, wmax);
  return {aligned(w), w};
}

Vec2 contact_velocity(const PointPush& P, const Twist& t) {
  return t.v + cross(t.w, P.contact - P.com);
}
}  // namespace

MotionCone motion_cone(const PointPush& P) {
  MotionCone c;
  const double edge = std::atan(P.mu_contact);
  for (int side : {+1, -1}) {
    Twist t = twist_for_force(P, rotate(P.normal, side * edge));
    const Vec2 u = contact_velocity(P, t);
    const double s = dot(u, P.normal);
    t.v = t.v * (1.0 / s);
    t.w /= s;
    const double angle = wrap_angle(std::atan2(u.y, u.x) - std::atan2(P.normal.y, P.normal.x));
    (side > 0 ? c.left : c.right) = t;
    (side > 0 ? c.left_angle : c.right_angle) = angle;
  }
  return c;
}

PushMotion quasi_static_push(const PointPush& P, Vec2 pusher_v) {
  PushMotion out;
  const double speed = norm(pusher_v);
  const double a =
      wrap_angle(std::atan2(pusher_v.y, pusher_v.x) - std::atan2(P.normal.y, P.normal.x));
  const MotionCone cone = motion_cone(P);
  if (a < cone.left_angle && a > cone.right_angle) {
    // Sticking: the contact point moves with the pusher; the rotation rate is where ground
    // friction has no moment about the contact (the contact force passes through it).
    auto twist_of = [&](double w) { return Twist{pusher_v - cross(w, P.contact - P.com), w}; };
    double scale = 0.0;
    for (const auto& q : P.support) scale = std::max(scale, norm(q.r - P.com));
    const double wmax = 50.0 * speed / std::max(scale, 1e-3);
    const double w =
        bisect([&](double x) { return ground_friction(P, twist_of(x), P.contact).m; }, -wmax, wmax);
    out.sticking = true;
    out.twist = twist_of(w);
  } else {
    // Sliding on the nearer edge: that edge's twist, scaled to the pusher's normal speed.
    const Twist& t = a >= cone.left_angle ? cone.left : cone.right;
    const double s = dot(pusher_v, P.normal);
    out.twist = {t.v * s, t.w * s};
  }
  out.rotation_per_metre = speed > 0.0 ? out.twist.w / speed : 0.0;
  return out;
}

}  // namespace pushbench
