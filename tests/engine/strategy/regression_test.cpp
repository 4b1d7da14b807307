#include "engine/strategy/regression.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/core/rng.h"

namespace pushbench {
namespace {

PushSample sample(Vec2 p, Vec2 r, Vec2 s, double dtheta = 0.0) {
  PushSample x;
  x.p = p;
  x.r = r;
  x.s = s;
  x.dtheta = dtheta;
  return x;
}

TEST(Regression, GeneralCaseIsTheKernelWeightedMeanOfTheKNearest) {
  // Three samples near the query, one far away; k = 3 keeps the far one out.
  const std::vector<PushSample> d = {
      sample({0.00, 0.0}, {0.10, 0.00}, {0.02, 0.0}),   // distance 0
      sample({0.01, 0.0}, {0.00, 0.10}, {0.02, 0.0}),   // distance 0.01
      sample({0.00, 0.02}, {-0.10, 0.0}, {0.02, 0.0}),  // distance 0.02
      sample({0.50, 0.5}, {9.0, 9.0}, {0.02, 0.0}),     // far
  };
  RegressionParams prm;
  prm.k = 3;
  prm.kernel_width = 0.018;
  for (SearchBackend b : {SearchBackend::kBruteForce, SearchBackend::kKdTree}) {
    KernelRegression reg(d, b, prm);
    const GeneralResult g = reg.general({0.0, 0.0}, {0.02, 0.0});
    const double kw2 = prm.kernel_width * prm.kernel_width;
    const double w0 = 1.0, w1 = std::exp(-1e-4 / kw2), w2 = std::exp(-4e-4 / kw2);
    const double sum = w0 + w1 + w2;
    EXPECT_NEAR(g.r.x, (0.10 * w0 - 0.10 * w2) / sum, 1e-15);
    EXPECT_NEAR(g.r.y, (0.10 * w1) / sum, 1e-15);
    EXPECT_EQ(g.used, 3);
    EXPECT_DOUBLE_EQ(g.nearest, 0.0);
  }
  // k = 1 gives the nearest sample's r exactly.
  prm.k = 1;
  KernelRegression one(d, SearchBackend::kKdTree, prm);
  EXPECT_EQ(one.general({0.011, 0.0}, {0.02, 0.0}).r, (Vec2{0.0, 0.10}));
}

TEST(Regression, KernelWidthSetsHowFastWeightsFall) {
  const std::vector<PushSample> d = {sample({0, 0}, {1, 0}, {0, 0}),
                                     sample({0.02, 0}, {0, 1}, {0, 0})};
  RegressionParams narrow, wide;
  narrow.kernel_width = 0.005;
  wide.kernel_width = 0.5;
  const Vec2 rn = KernelRegression(d, SearchBackend::kBruteForce, narrow).general({0, 0}, {0, 0}).r;
  const Vec2 rw = KernelRegression(d, SearchBackend::kBruteForce, wide).general({0, 0}, {0, 0}).r;
  EXPECT_GT(rn.x, 0.9999);        // exp(-16): the second sample hardly counts
  EXPECT_NEAR(rw.x, 0.5, 0.001);  // nearly equal weights
}

TEST(Regression, FarQueriesDoNotUnderflow) {
  const std::vector<PushSample> d = {sample({0, 0}, {1, 0}, {0, 0}),
                                     sample({0.01, 0}, {0, 1}, {0, 0})};
  const GeneralResult g = KernelRegression(d).general({5.0, 5.0}, {0, 0});  // exp(-d^2/Kw^2) = 0
  EXPECT_TRUE(std::isfinite(g.r.x) && std::isfinite(g.r.y));
  EXPECT_NEAR(g.r.x + g.r.y, 1.0, 1e-12);
}

TEST(Regression, QuantilesOfTheObjectDisplacementLength) {
  // |s| = 1, 2, ..., 10 cm in shuffled order: the offset's quantiles pick from the sorted lengths.
  std::vector<PushSample> d;
  for (int i : {7, 3, 10, 1, 5, 9, 2, 8, 4, 6})
    d.push_back(sample({0, 0}, {0, 0}, {0.0, 0.01 * i}));
  const KernelRegression reg(d);
  EXPECT_DOUBLE_EQ(reg.quantile_s(0.5), 0.06);  // element 5 of 0..9
  EXPECT_DOUBLE_EQ(reg.quantile_s(0.9), 0.10);
  EXPECT_DOUBLE_EQ(reg.quantile_s(0.0), 0.01);
  EXPECT_DOUBLE_EQ(reg.quantile_s(1.0), 0.10);  // clamped to the largest
  EXPECT_DOUBLE_EQ(KernelRegression({}).quantile_s(0.9), 0.0);
}

TEST(Regression, SpecialCaseAveragesOnlyNeighboursOnTheSameSide) {
  // Two samples give the wanted s from the left of the object, one from the right.
  const std::vector<PushSample> d = {
      sample({-0.20, 0.00}, {0.05, 0.0}, {0.020, 0.0}),
      sample({-0.20, 0.01}, {0.05, 0.0}, {0.021, 0.0}),
      sample({0.20, 0.00}, {0.05, 0.0}, {0.019, 0.001}),
      sample({0.0, 0.2}, {0.0, -0.05}, {0.0, -0.02}),
  };
  RegressionParams prm;
  prm.k = 3;
  KernelRegression reg(d, SearchBackend::kKdTree, prm);
  const SpecialResult sp = reg.special({0.02, 0.0});
  EXPECT_EQ(sp.used, 2);  // the right-hand sample is dropped
  EXPECT_NEAR(sp.p.x, -0.20, 1e-12);
  EXPECT_GT(sp.p.y, 0.0);
  EXPECT_LT(sp.p.y, 0.01);
  EXPECT_NEAR(sp.r.x, 0.05, 1e-12);
  // With the left-hand stance to be avoided, the right-hand sample becomes the anchor.
  const SpecialResult other = reg.special({0.02, 0.0}, {Vec2{-0.20, 0.005}});
  EXPECT_EQ(other.used, 1);
  EXPECT_EQ(other.p, (Vec2{0.20, 0.0}));
  // Avoiding every candidate falls back to the paper's choice.
  const SpecialResult all =
      reg.special({0.02, 0.0}, {Vec2{-0.20, 0.0}, Vec2{0.20, 0.0}, Vec2{0.0, 0.2}});
  EXPECT_EQ(all.p, sp.p);
}

TEST(Regression, TurnQueriesWeighTheRotationAgainstTheDisplacement) {
  // Two stances give the same displacement; only their rotations differ (+0.3 and -0.3 rad).
  const std::vector<PushSample> d = {
      sample({-0.20, 0.05}, {0.05, 0.0}, {0.02, 0.0}, 0.3),
      sample({-0.20, -0.05}, {0.05, 0.0}, {0.02, 0.0}, -0.3),
  };
  RegressionParams prm;
  prm.k = 1;
  for (SearchBackend b : {SearchBackend::kBruteForce, SearchBackend::kKdTree}) {
    KernelRegression reg(d, b, prm);
    // The special case by displacement alone cannot tell them apart; with the rotation it picks
    // the stance that turns the object the wanted way, and predicts that rotation.
    EXPECT_EQ(reg.special_turn({0.02, 0.0}, 0.3).p, (Vec2{-0.20, 0.05}));
    EXPECT_EQ(reg.special_turn({0.02, 0.0}, -0.3).p, (Vec2{-0.20, -0.05}));
    EXPECT_DOUBLE_EQ(reg.special_turn({0.02, 0.0}, -0.25).dtheta, -0.3);
    // Distance in the turn space is |dp, ds, w * ddtheta|. Standing on the +0.3 sample and
    // asking for -0.3 rad: at w = 0.1 m/rad it is 0.06 m away, the other sample 0.1 m (its
    // stance), so the sample stood on stays nearest; at w = 0.5 m/rad it is 0.3 m away and the
    // sample with the right rotation wins.
    const GeneralResult g = reg.general_turn({-0.20, 0.05}, {0.02, 0.0}, -0.3);
    EXPECT_NEAR(g.nearest, 0.06, 1e-12);
    EXPECT_DOUBLE_EQ(g.dtheta, 0.3);
    prm.rotation_weight = 0.5;
    const GeneralResult h =
        KernelRegression(d, b, prm).general_turn({-0.20, 0.05}, {0.02, 0.0}, -0.3);
    EXPECT_NEAR(h.nearest, 0.1, 1e-12);
    EXPECT_DOUBLE_EQ(h.dtheta, -0.3);
    prm.rotation_weight = 0.1;
  }
}

TEST(Regression, BruteForceAndKdTreeAgreeOnRandomStrategies) {
  for (uint64_t seed : {1, 2, 3}) {
    Rng rng(seed);
    std::vector<PushSample> d;
    const int n = seed == 1 ? 50 : 3000;
    for (int i = 0; i < n; ++i)
      d.push_back(sample({rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3)},
                         {rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1)},
                         {rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05)},
                         rng.uniform(-0.4, 0.4)));
    KernelRegression brute(d, SearchBackend::kBruteForce), kd(d, SearchBackend::kKdTree);
    for (int q = 0; q < 500; ++q) {
      const Vec2 p{rng.uniform(-0.4, 0.4), rng.uniform(-0.4, 0.4)},
          s{rng.uniform(-0.06, 0.06), rng.uniform(-0.06, 0.06)};
      const GeneralResult a = brute.general(p, s), b = kd.general(p, s);
      EXPECT_EQ(a.r, b.r) << "seed " << seed << " query " << q;
      const SpecialResult c = brute.special(s), e = kd.special(s);
      EXPECT_EQ(c.p, e.p);
      EXPECT_EQ(c.r, e.r);
      const std::vector<Vec2> avoid = {c.p};
      EXPECT_EQ(brute.special(s, avoid).p, kd.special(s, avoid).p);
      // The rotation-weighted spaces agree too.
      const double dt = rng.uniform(-0.5, 0.5);
      const GeneralResult gt = brute.general_turn(p, s, dt), ht = kd.general_turn(p, s, dt);
      EXPECT_EQ(gt.r, ht.r) << "seed " << seed << " turn query " << q;
      EXPECT_EQ(gt.nearest, ht.nearest);
      const SpecialResult st = brute.special_turn(s, dt), ut = kd.special_turn(s, dt);
      EXPECT_EQ(st.p, ut.p);
      EXPECT_EQ(st.r, ut.r);
      EXPECT_EQ(st.dtheta, ut.dtheta);
      EXPECT_EQ(brute.special_turn(s, dt, {st.p}).p, kd.special_turn(s, dt, {st.p}).p);
    }
    // Samples added later are used by the next query in both.
    const PushSample extra = sample({0.0, 0.0}, {7.0, 7.0}, {0.0, 0.0});
    brute.add(extra);
    kd.add(extra);
    EXPECT_EQ(brute.general({0, 0}, {0, 0}).r, kd.general({0, 0}, {0, 0}).r);
    EXPECT_GT(kd.general({0, 0}, {0, 0}).r.x, 3.0) << "the exact match dominates the mean";
  }
}

// Where the special case's stance cannot be used: the allowed sample whose motion points most
// nearly the wanted way, with the rotation weighed in when asked, and none when no allowed
// sample moves the object any of the wanted way.
TEST(Regression, NearestDirectionTakesTheAllowedSampleMostNearlyTheWayWanted) {
  // Stances on three sides (x < 0 is "off the table" below); motions at 0, 45, 90 and 180
  // degrees of +x, one of them turning the object.
  const std::vector<PushSample> samples = {
      sample({-0.1, 0.0}, {0.02, 0.0}, {0.02, 0.0}),             // 0: straight along +x
      sample({0.0, -0.1}, {0.01, 0.02}, {0.014, 0.014}),         // 1: 45 degrees
      sample({0.05, -0.1}, {0.0, 0.02}, {0.0, 0.02}, 0.4),       // 2: 90 degrees, turning
      sample({0.1, 0.0}, {-0.02, 0.0}, {-0.02, 0.0}),            // 3: backwards
      sample({0.0, 0.1}, {0.0, -0.001}, {0.0005, -0.0005}, 0.0)  // 4: hardly moves the object
  };
  const KernelRegression reg(samples);
  auto all = [](const PushSample&) { return true; };
  auto on_table = [](const PushSample& a) { return a.p.x >= 0.0; };
  const auto best = reg.nearest_direction({0.02, 0.0}, 0.0, false, 0.002, all);
  ASSERT_TRUE(best);
  EXPECT_EQ(best->p, samples[0].p);
  EXPECT_EQ(best->r, samples[0].r);
  EXPECT_EQ(best->used, 1);
  // Sample 0's stance passed over (a stance within the agreement of it, 1 mm off): sample 1.
  const auto passed = reg.nearest_direction({0.02, 0.0}, 0.0, false, 0.002, all, {{-0.101, 0.0}});
  ASSERT_TRUE(passed);
  EXPECT_EQ(passed->p, samples[1].p);
  // Sample 0 ruled out: the 45-degree push, not the turning one at 90 or the backward one.
  const auto side = reg.nearest_direction({0.02, 0.0}, 0.0, false, 0.002, on_table);
  ASSERT_TRUE(side);
  EXPECT_EQ(side->p, samples[1].p);
  // Asked for a turn as well, the turning push wins: its cosine in (sx, sy, w * dtheta) is
  // higher than the 45-degree push's, which does not turn.
  const auto turning = reg.nearest_direction({0.0, 0.01}, 0.5, true, 0.002, on_table);
  ASSERT_TRUE(turning);
  EXPECT_EQ(turning->p, samples[2].p);
  // Wanted straight back along -y: no sample on the table has any of it (4 moves too little).
  EXPECT_FALSE(reg.nearest_direction({0.0, -0.02}, 0.0, false, 0.002, on_table));
  EXPECT_FALSE(reg.nearest_direction({0.0, 0.0}, 0.0, false, 0.002, all));
}

}  // namespace
}  // namespace pushbench
