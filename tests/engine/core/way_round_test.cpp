#include "engine/core/way_round.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace pushbench {
namespace {

double length_of(const std::vector<Vec2>& way) {
  double l = 0.0;
  for (size_t i = 1; i < way.size(); ++i) l += norm(way[i] - way[i - 1]);
  return l;
}

TEST(WayRound, TheHullKeepsTheOutermostPointsCounterClockwise) {
  // A square's corners, points inside it and one on an edge between two corners.
  const Polygon h = convex_hull({{1, 1}, {0, 0}, {0.5, 0.2}, {1, 0}, {0.5, 0}, {0, 1}, {0.3, 0.7}});
  ASSERT_EQ(h.size(), 4u);
  EXPECT_GT(signed_area(h), 0.0);
  EXPECT_NEAR(signed_area(h), 1.0, 1e-12);
  for (Vec2 v : h) EXPECT_TRUE(std::abs(v.x - 0.5) == 0.5 && std::abs(v.y - 0.5) == 0.5);
  // The L-shape's outline: its hull drops the inner corner.
  const Polygon l = convex_hull({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}});
  EXPECT_EQ(l.size(), 5u);
  EXPECT_NEAR(signed_area(l), 3.5, 1e-12);
}

TEST(WayRound, TheGrownHullHoldsEveryPointWithinItsDistanceAndLittleMore) {
  const Polygon h = convex_hull({{0, 0}, {0.3, 0}, {0.3, 0.1}, {0.1, 0.25}, {-0.05, 0.1}});
  const double by = 0.06;
  const Polygon g = grown(h, by);
  EXPECT_TRUE(is_convex(g));
  // Points at `by` from the hull (round each vertex, where that vertex is the nearest point,
  // and off each edge's middle) are inside it; every vertex of it within by / cos(step / 2).
  const double r = by * (1.0 - 1e-9);
  int checked = 0;
  for (size_t i = 0; i < h.size(); ++i) {
    for (int k = 0; k < 64; ++k) {
      const Vec2 q = h[i] + unit(2.0 * kPi * k / 64) * r;
      if (contains(h, q) || boundary_distance(h, q) < r - 1e-12) continue;
      EXPECT_TRUE(contains(g, q)) << q.x << ", " << q.y;
      ++checked;
    }
    const Vec2 e = h[(i + 1) % h.size()] - h[i];
    EXPECT_TRUE(contains(g, h[i] + e * 0.5 + normalized(Vec2{e.y, -e.x}) * r));
  }
  EXPECT_GT(checked, 40);
  for (Vec2 v : g) {
    EXPECT_GE(boundary_distance(h, v), by - 1e-9);
    EXPECT_LE(boundary_distance(h, v), by / std::cos(0.25) + 1e-9);
  }
}

TEST(WayRound, RoundASquareTheWayTouchesTwoCornersAndIsStraightWhereItCan) {
  const Polygon sq{{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  const std::vector<Vec2> w = shortest_way_round(sq, {-2, 0}, {2, 0});
  ASSERT_EQ(w.size(), 4u);
  EXPECT_NEAR(length_of(w), 2.0 * std::sqrt(2.0) + 2.0, 1e-12);
  EXPECT_NEAR(std::abs(w[1].y), 1.0, 1e-12);
  EXPECT_EQ(w[1].y, w[2].y);  // both corners on the same side
  // In sight of each other: straight. Along an edge: straight too (the boundary is not inside).
  EXPECT_EQ(shortest_way_round(sq, {-2, 0}, {-2, 3}).size(), 2u);
  EXPECT_EQ(shortest_way_round(sq, {-1, -1}, {1, -1}).size(), 2u);
  // From inside there is no way round.
  EXPECT_TRUE(shortest_way_round(sq, {0, 0}, {2, 0}).empty());
  EXPECT_TRUE(crosses_interior(sq, {-2, 0}, {2, 0}));
  EXPECT_FALSE(crosses_interior(sq, {-2, -1}, {2, -1}));
  EXPECT_FALSE(crosses_interior(sq, {-2, 0}, {0, 2}));  // through a corner
}

// Random convex polygons and ends outside them: the way never enters, is no shorter than the
// straight line, and no longer than going round the boundary either way from the nearest
// vertices (a way this search must at least match).
TEST(WayRound, TheWayKeepsOutAndIsNoLongerThanEitherWayRoundTheBoundary) {
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int round = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<Vec2> pts;
    for (int i = 0; i < 12; ++i) pts.push_back({u(gen) * 0.3, u(gen) * 0.2});
    const Polygon h = convex_hull(pts);
    const Vec2 a = unit(u(gen) * kPi) * 0.5, b = unit(u(gen) * kPi) * 0.5;
    if (contains(h, a) || contains(h, b)) continue;
    const std::vector<Vec2> w = shortest_way_round(h, a, b);
    ASSERT_GE(w.size(), 2u);
    EXPECT_EQ(w.front(), a);
    EXPECT_EQ(w.back(), b);
    for (size_t i = 1; i < w.size(); ++i) EXPECT_FALSE(crosses_interior(h, w[i - 1], w[i]));
    const double l = length_of(w);
    EXPECT_GE(l, norm(b - a) - 1e-12);
    if (!crosses_interior(h, a, b)) {
      EXPECT_NEAR(l, norm(b - a), 1e-12);
      continue;
    }
    ++round;
    // Round the boundary from a's nearest vertex to b's, both ways.
    auto nearest = [&](Vec2 p) {
      size_t k = 0;
      for (size_t i = 1; i < h.size(); ++i)
        if (norm(h[i] - p) < norm(h[k] - p)) k = i;
      return k;
    };
    const size_t ia = nearest(a), ib = nearest(b), n = h.size();
    for (int dir : {1, -1}) {
      std::vector<Vec2> alt{a};
      for (size_t i = ia;; i = (i + n + dir) % n) {
        alt.push_back(h[i]);
        if (i == ib) break;
      }
      alt.push_back(b);
      bool valid = true;
      for (size_t i = 1; i < alt.size(); ++i) valid &= !crosses_interior(h, alt[i - 1], alt[i]);
      if (valid) {
        EXPECT_LE(l, length_of(alt) + 1e-12);
      }
    }
  }
  EXPECT_GT(round, 50);  // a third of the ends are out of each other's sight
}

}  // namespace
}  // namespace pushbench
