// Quasi-static pushing by a point contact, computed from the object's own pressure distribution:
// an oracle independent of the simulator. The ground friction of a twist is summed
// over support points (the limit surface integrated numerically); the pusher's contact either
// sticks (the contact point moves with the pusher) or slides along an edge of its friction cone
// (Lynch and Mason's motion cone). Everything in the object's body frame.
#pragma once

#include <vector>

#include "engine/core/geometry.h"

namespace pushbench {

struct PressurePoint {
  Vec2 r;    // position, body frame (m)
  double w;  // share of the normal load (any unit; only ratios matter)
};

struct PointPush {
  std::vector<PressurePoint> support;  // the pressure distribution
  Vec2 com;                            // centre of mass, body frame (m)
  Vec2 contact;                        // the contact point, body frame (m)
  Vec2 normal;                         // unit inward normal of the object at the contact
  double mu_contact = 0.3;             // pusher-object friction coefficient
};

/// An object twist: velocity of the centre of mass (m/s) and rotation rate (rad/s).
struct Twist {
  Vec2 v;
  double w = 0.0;
};

/// Ground friction of a twist, per unit friction coefficient and load: force and moment about
/// `about` (body frame). Points at rest contribute nothing.
struct Wrench {
  Vec2 f;
  double m = 0.0;
};
Wrench ground_friction(const PointPush& P, const Twist& t, Vec2 about);

/// The motion cone of the contact: the twists the cone's two edge forces produce (unit contact
/// speed along the normal), and the pusher directions (rad, against the inward normal, positive
/// counter-clockwise) at which sticking ends on each side.
struct MotionCone {
  Twist left, right;        // twist for the edge force rotated +atan(mu) / -atan(mu) off n
  double left_angle = 0.0;  // pusher directions in (right_angle, left_angle) stick
  double right_angle = 0.0;
};
MotionCone motion_cone(const PointPush& P);

struct PushMotion {
  bool sticking = false;
  Twist twist;                // for the pusher's velocity
  double rotation_per_metre;  // rad per metre the pusher travels
};
/// The object's quasi-static motion for a pusher moving at `pusher_v` (body frame, m/s) at the
/// contact: sticking where the pusher's direction lies inside the motion cone, otherwise sliding
/// along the nearer cone edge with the contact's normal speed matched.
PushMotion quasi_static_push(const PointPush& P, Vec2 pusher_v);

}  // namespace pushbench
