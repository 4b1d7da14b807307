// The quasi-static oracle on cases with closed forms or known answers, and its own consistency.
#include "engine/fidelity/analytic.h"

#include <gtest/gtest.h>

namespace pushbench {
namespace {

/// A uniform pressure over the rectangle [-a/2, a/2] x [-b/2, b/2], n x m cells.
std::vector<PressurePoint> rectangle(double a, double b, int n = 120, int m = 60) {
  std::vector<PressurePoint> out;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j)
      out.push_back({{-a / 2 + (i + 0.5) * a / n, -b / 2 + (j + 0.5) * b / m}, 1.0});
  return out;
}

std::vector<PressurePoint> disk(double r, int n = 80) {
  std::vector<PressurePoint> out;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Vec2 q{-r + (i + 0.5) * 2 * r / n, -r + (j + 0.5) * 2 * r / n};
      if (norm(q) <= r) out.push_back({q, 1.0});
    }
  return out;
}

PointPush face_push(std::vector<PressurePoint> support, Vec2 contact, double mu = 0.3) {
  return {std::move(support), {0.0, 0.0}, contact, {1.0, 0.0}, mu};
}

TEST(QuasiStatic, CentredPushesOfADiskAndABoxDoNotRotate) {
  for (const PointPush& P :
       {face_push(disk(0.06), {-0.06, 0.0}), face_push(rectangle(0.20, 0.10), {-0.10, 0.0})}) {
    const PushMotion m = quasi_static_push(P, {0.05, 0.0});
    EXPECT_TRUE(m.sticking);
    EXPECT_NEAR(m.rotation_per_metre, 0.0, 1e-6);
    EXPECT_NEAR(m.twist.v.x, 0.05, 1e-9);
    EXPECT_NEAR(m.twist.v.y, 0.0, 1e-9);
  }
}

TEST(QuasiStatic, OffCentreBoxPushGivesTheFoundingDesignsFigure) {
  // The founding design: box 0.20 x 0.10 pushed 3 cm off its centre line, -2.14 rad/m.
  const PushMotion m =
      quasi_static_push(face_push(rectangle(0.20, 0.10), {-0.10, 0.03}), {0.05, 0.0});
  EXPECT_TRUE(m.sticking);
  EXPECT_NEAR(m.rotation_per_metre, -2.14, 0.02);
}

TEST(QuasiStatic, MotionConeOfASquareIsSymmetricAndBoundsTheFrictionCone) {
  // A uniform square pushed at the centre of a face: the cone is symmetric about the normal.
  // Just inside a boundary the sticking solution's contact force lies inside the friction cone
  // (the two computations agree); beyond it the contact slides with its normal speed matched.
  for (double mu : {0.2, 0.5}) {
    const PointPush P = face_push(rectangle(0.12, 0.12, 80, 80), {-0.06, 0.0}, mu);
    const MotionCone c = motion_cone(P);
    EXPECT_NEAR(c.left_angle, -c.right_angle, 1e-3) << mu;
    EXPECT_GT(c.left_angle, 0.0) << mu;
    EXPECT_NEAR(c.left.w, -c.right.w, 1e-3 * std::abs(c.left.w) + 1e-9) << mu;
    for (double k : {0.97, 1.03}) {
      const double a = k * c.left_angle;
      const Vec2 vp = unit(a) * 0.05;
      const PushMotion m = quasi_static_push(P, vp);
      EXPECT_EQ(m.sticking, k < 1.0) << mu << " " << k;
      if (m.sticking) {
        const Wrench W = ground_friction(P, m.twist, P.contact);
        const Vec2 f = -W.f;  // the contact force balancing it
        EXPECT_LE(std::abs(std::atan2(f.y, f.x)), std::atan(mu) + 1e-3) << mu;
        EXPECT_GT(std::abs(std::atan2(f.y, f.x)), 0.9 * std::atan(mu)) << mu;
      } else {
        const Vec2 u = m.twist.v + cross(m.twist.w, P.contact - P.com);
        EXPECT_NEAR(u.x, vp.x, 1e-9) << mu;  // the normal speeds match
        // The pusher slides past the contact towards +y, dragging it that way (the left edge).
        EXPECT_LT(u.y, vp.y) << mu;
        EXPECT_GT(u.y, 0.0) << mu;
      }
    }
  }
}

TEST(QuasiStatic, AFaceCentrePushWithAFrictionlessContactHasTheNormalAsItsCone) {
  const PointPush P = face_push(rectangle(0.12, 0.12, 80, 80), {-0.06, 0.0}, 1e-9);
  const MotionCone c = motion_cone(P);
  EXPECT_NEAR(c.left_angle, 0.0, 1e-4);
  const PushMotion m = quasi_static_push(P, unit(deg2rad(30.0)) * 0.05);
  EXPECT_FALSE(m.sticking);
  EXPECT_NEAR(m.twist.v.y, 0.0, 1e-4);  // a frictionless contact pushes along the normal only
  EXPECT_NEAR(m.rotation_per_metre, 0.0, 1e-3);
}

}  // namespace
}  // namespace pushbench
