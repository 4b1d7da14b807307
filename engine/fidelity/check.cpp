#include "engine/fidelity/check.h"

#include <algorithm>
#include <cmath>

namespace pushbench {

RotationError rotation_error(double oracle, double measured) {
  if (std::abs(oracle) < 0.1) return {std::abs(measured - oracle), true};
  return {std::abs(measured / oracle - 1.0), false};
}

namespace {

/// The push angle (rad) at which pushbench's contact starts to slide, by bisection over [0, 70]
/// degrees.
double sliding_onset(const SceneDef& scene, const ObjectDef& obj, CanonicalPush p,
                     const FidelityPushes& how) {
  double lo = 0.0, hi = deg2rad(70.0);
  for (int k = 0; k < 12; ++k) {
    p.angle = 0.5 * (lo + hi);
    const double slip = simulate_push(scene, obj, p, how.speed, how.cone_distance).slip;
    (std::abs(slip) < kStuckSlip ? lo : hi) = p.angle;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

FidelityCheck check_fidelity(const SceneDef& scene, const std::vector<ObjectDef>& objects,
                             const FidelityPushes& how) {
  FidelityCheck out;
  const double R = scene.robot.radius;
  for (const CanonicalPush& p : canonical_pushes(objects, R)) {
    const ObjectDef& obj = object_of(objects, p);
    PushCheck c;
    c.push = p;
    c.oracle = quasi_static_push(analytic_push(obj, p, R), rotate(p.normal, p.angle) * how.speed);
    c.run = simulate_push(scene, obj, p, how.speed, how.distance);
    c.sticking = std::abs(c.run.slip) < kStuckSlip;
    c.error = rotation_error(c.oracle.rotation_per_metre, c.run.rotation_per_metre);
    if (c.oracle.sticking) {
      ++out.sticking;
      out.within += c.error.within();
    }
    out.agree += c.sticking == c.oracle.sticking;
    out.worst_drift = std::max(out.worst_drift, c.run.drift);
    out.sim_time += c.run.sim_time;
    out.wall_time += c.run.wall_time;
    out.pushes.push_back(std::move(c));
  }
  // The boundary of the motion cone: the box pushed at its face's centre and 2 cm off, towards +y.
  for (const ObjectDef& obj : objects) {
    if (obj.name != "box") continue;
    for (double y : {0.0, 0.02}) {
      double left = 1e9;
      for (Vec2 q : obj.outline) left = std::min(left, q.x);
      const CanonicalPush p{"", obj.name, {left, y}, {1, 0}, 0.0};
      const MotionCone cone = motion_cone(analytic_push(obj, p, R));
      const double found = sliding_onset(scene, obj, p, how);
      const ConeCheck c{y, rad2deg(cone.left_angle), rad2deg(found),
                        rad2deg(found - cone.left_angle)};
      out.worst_cone = std::max(out.worst_cone, std::abs(c.difference));
      out.cones.push_back(c);
    }
  }
  return out;
}

}  // namespace pushbench
