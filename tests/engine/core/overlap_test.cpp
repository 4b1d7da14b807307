// Coverage against cases worked by hand: squares shifted and turned (the overlap of a square
// and its turn about the centre is the square less four corner triangles), an L shifted and
// turned half round (the overlap falls in two pieces that meet at a point).
#include "engine/core/overlap.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pushbench {
namespace {

const Polygon kUnitSquare{{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}};
// The 2 x 2 square less its top right quarter (area 3), counter-clockwise.
const Polygon kL{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};

double deg(double d) { return d * kPi / 180.0; }

TEST(Overlap, ShiftedSquaresCoverTheProductOfWhatIsLeftAlongEachAxis) {
  EXPECT_NEAR(coverage(kUnitSquare, {{0, 0}, 0}, {{0, 0}, 0}), 1.0, 1e-12);
  EXPECT_NEAR(coverage(kUnitSquare, {{0.1, 0}, 0}, {{0, 0}, 0}), 0.9, 1e-12);
  EXPECT_NEAR(coverage(kUnitSquare, {{0.1, -0.2}, 0}, {{0, 0}, 0}), 0.9 * 0.8, 1e-12);
  EXPECT_NEAR(coverage(kUnitSquare, {{1.0, 0}, 0}, {{0, 0}, 0}), 0.0, 1e-12);  // edge to edge
  EXPECT_NEAR(coverage(kUnitSquare, {{3.0, 3.0}, 0}, {{0, 0}, 0}), 0.0, 1e-12);
}

TEST(Overlap, ASquareTurnedAboutItsCentreLosesFourCornerTriangles) {
  // Each turned edge cuts a corner off with legs (s + c - 1) / c and (s + c - 1) / s (half
  // side 1/2): the overlap is 1 - (s + c - 1)^2 / (2 s c).
  for (double d : {1.5, 10.0, 30.0, 45.0}) {
    const double s = std::sin(deg(d)), c = std::cos(deg(d));
    const double expected = 1.0 - (s + c - 1) * (s + c - 1) / (2 * s * c);
    EXPECT_NEAR(coverage(kUnitSquare, {{0, 0}, deg(d)}, {{0, 0}, 0}), expected, 1e-12) << d;
  }
  // 45 degrees: the regular octagon of inradius 1/2, 8 r^2 tan(pi/8) = 2 (sqrt 2 - 1).
  EXPECT_NEAR(coverage(kUnitSquare, {{0, 0}, deg(45)}, {{0, 0}, 0}), 2 * (std::sqrt(2.0) - 1),
              1e-12);
  // 1.5 degrees is what a 0.95 coverage allows of a square alone: 0.987 here.
  EXPECT_GT(coverage(kUnitSquare, {{0, 0}, deg(1.5)}, {{0, 0}, 0}), 0.98);
}

TEST(Overlap, AnLShiftedOrTurnedCoversWhatIsLeftOfItself) {
  const Pose2 at{{0, 0}, 0};
  // Half a unit along x: [0.5, 2] x [0, 1] and [0.5, 1] x [1, 2] are left, 2 of 3.
  EXPECT_NEAR(coverage(kL, {{0.5, 0}, 0}, at), 2.0 / 3.0, 1e-12);
  // Turned half round about (1, 1): the 2 x 2 square less both corners, two unit squares that
  // meet at (1, 1).
  const Pose2 half_round{{2, 2}, kPi};  // x -> (2, 2) - x
  EXPECT_NEAR(coverage(kL, half_round, at), 2.0 / 3.0, 1e-12);
  // A quarter turn about (1, 1), (x, y) -> (2 - y, x): the missing corner goes to [0, 1] x
  // [1, 2] and the bottom bar [0, 2] x [0, 1] is left.
  EXPECT_NEAR(coverage(kL, {{2, 0}, kPi / 2}, at), 2.0 / 3.0, 1e-12);
  // Nothing changes when both poses move together (a goal anywhere on the table).
  const Pose2 W{{0.3, -0.7}, deg(37)};
  EXPECT_NEAR(coverage(kL, W * Pose2{{0.5, 0}, 0}, W * at), 2.0 / 3.0, 1e-12);
  // A clockwise outline is the same outline.
  const Polygon cw(kL.rbegin(), kL.rend());
  EXPECT_NEAR(coverage(cw, {{0.5, 0}, 0}, at), 2.0 / 3.0, 1e-12);
}

TEST(Overlap, AnOutlineWithoutAreaIsAnError) {
  EXPECT_THROW(coverage({{0, 0}, {1, 0}, {2, 0}}, {{0, 0}, 0}, {{0, 0}, 0}), std::invalid_argument);
}

}  // namespace
}  // namespace pushbench
