#include "engine/core/polygon.h"

#include <gtest/gtest.h>

namespace pushbench {
namespace {

const Polygon kSquare{{0, 0}, {2, 0}, {2, 2}, {0, 2}};
const Polygon kL{{0, 0}, {3, 0}, {3, 1}, {1, 1}, {1, 3}, {0, 3}};

TEST(Polygon, AreaSignFollowsOrientation) {
  EXPECT_DOUBLE_EQ(signed_area(kSquare), 4.0);
  Polygon cw(kSquare.rbegin(), kSquare.rend());
  EXPECT_DOUBLE_EQ(signed_area(cw), -4.0);
  EXPECT_DOUBLE_EQ(signed_area(kL), 5.0);
}

TEST(Polygon, CentroidOfLShape) {
  // Two rectangles: 3x1 at (1.5, 0.5) and 1x2 at (0.5, 2): weighted (3*1.5 + 2*0.5)/5 = 1.1.
  const Vec2 c = centroid(kL);
  EXPECT_NEAR(c.x, 1.1, 1e-12);
  EXPECT_NEAR(c.y, 1.1, 1e-12);
}

TEST(Polygon, SimplicityAndConvexity) {
  EXPECT_TRUE(is_simple(kL));
  EXPECT_FALSE(is_convex(kL));
  EXPECT_TRUE(is_convex(kSquare));
  const Polygon bowtie{{0, 0}, {1, 1}, {1, 0}, {0, 1}};
  EXPECT_FALSE(is_simple(bowtie));
  ASSERT_TRUE(first_crossing(bowtie).has_value());
  const Polygon repeated{{0, 0}, {1, 0}, {1, 0}, {0, 1}};
  EXPECT_FALSE(is_simple(repeated));
}

TEST(Polygon, ContainmentAndDistances) {
  EXPECT_TRUE(contains(kL, {0.5, 2.5}));
  EXPECT_FALSE(contains(kL, {2.0, 2.0}));  // in the notch
  EXPECT_TRUE(contains(kL, {3.0, 0.5}));   // on the boundary
  EXPECT_NEAR(boundary_distance(kL, {2.0, 2.0}), 1.0, 1e-12);
  EXPECT_NEAR(bounding_radius(kSquare, {1, 1}), std::sqrt(2.0), 1e-12);
}

TEST(Pose2, ComposeAndInvert) {
  const Pose2 X{{1.0, 2.0}, 0.5}, Y{{-0.3, 0.7}, -1.2};
  const Pose2 I = X * X.inverse();
  EXPECT_NEAR(I.p.x, 0.0, 1e-12);
  EXPECT_NEAR(I.theta, 0.0, 1e-12);
  const Vec2 q{0.4, -0.9};
  const Vec2 a = (X * Y).transform(q), b = X.transform(Y.transform(q));
  EXPECT_NEAR(a.x, b.x, 1e-12);
  EXPECT_NEAR(a.y, b.y, 1e-12);
  EXPECT_NEAR(X.inverse_transform(X.transform(q)).x, q.x, 1e-12);
  EXPECT_NEAR(wrap_angle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(-3 * kPi), kPi, 1e-12);
}

}  // namespace
}  // namespace pushbench
