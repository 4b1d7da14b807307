#include "engine/collect/collect.h"

#include <gtest/gtest.h>

#include <set>

#include "tests/test_util.h"

namespace pushbench {
namespace {

TEST(BoundaryManoeuvre, ReturnsAnObjectPushedOutsideBackInside) {
  const SceneDef scene = test::scene();
  for (const char* name : {"box", "L-shape"}) {
    const ObjectDef o = test::object(name);
    const double radius = o.marker_bounding_radius();
    // Object near the right edge, beyond the inset the collection keeps; robot on its left.
    StartPose st;
    st.object = {{0.80, 0.10}, 0.3};
    st.robot = {0.45, 0.10};
    Rig rig(scene, o, st, 4);
    const double inset = rig.world().scene().robot.radius + radius + kCircleMargin;
    ASSERT_TRUE(outside_boundary(scene, rig.settle().X_WO.p, inset)) << name;
    EXPECT_TRUE(reset_robot_obj_boundary(rig, radius, inset)) << name;
    const Vec2 after = rig.world().object_marker_pose().p;  // truth, not the tracker's word
    EXPECT_FALSE(outside_boundary(scene, after, inset))
        << name << " at " << after.x << ", " << after.y;
    EXPECT_LT(after.x, 0.9 - inset) << name;
  }
}

TEST(Collection, InitialSamplesAllMovedTheObjectAndAreInItsFrame) {
  const SceneDef scene = test::scene();
  const ObjectDef o = test::object("L-shape");
  Rig rig(scene, o, scene.start, 2);
  CollectParams P = collect_params_for(o);
  P.samples = 60;
  KernelRegression reg({});
  Rng rng(2);
  int reported = 0;
  const CollectResult res =
      collect_strategy(rig, reg, P, rng, [&](const PushSample&) { ++reported; });
  EXPECT_EQ(res.progress.initial, 60);
  EXPECT_EQ(reported, 60);
  EXPECT_EQ(reg.samples().size(), 60u);
  for (const auto& s : reg.samples()) {
    EXPECT_GT(norm(s.s), P.epsilon);                         // every kept push moved the object
    EXPECT_LT(norm(s.p), o.marker_bounding_radius() + 0.2);  // the robot stood near the object
    EXPECT_LE(norm(s.r), P.max_distance + 0.005);
  }
}

TEST(ActiveCollection, FillsEveryStanceAndDirectionWhereRandomPushesDoNot) {
  // 36 pushes for 36 bins: an active collection reaches nearly all of them; the paper's random
  // pushes follow the object and stay on a few sides (docs/RESULTS.md: 39-69 % at 100 samples).
  const SceneDef scene = test::scene();
  const ObjectDef o = test::object("irregular");
  double filled[2];
  for (bool active : {false, true}) {
    Rig rig(scene, o, scene.start, 3);
    CollectParams P = collect_params_for(o);
    P.samples = 36;
    P.active = active;
    KernelRegression reg({});
    Rng rng(3);
    const CollectResult res = collect_strategy(rig, reg, P, rng);
    EXPECT_EQ(res.progress.initial, 36);
    const Coverage c = coverage_of(reg.samples(), P.coverage);
    filled[active] = c.control_filled();
    if (active) {
      EXPECT_GE(c.control_filled(), 0.8) << c.text_map();
      EXPECT_LE(c.control_max(), 3) << c.text_map();
      EXPECT_GT(res.walks, 0);
      for (const auto& s : reg.samples()) EXPECT_GT(norm(s.s), P.epsilon);
    }
  }
  EXPECT_GT(filled[1], filled[0] + 0.3);
}

TEST(ActiveCollection, IsDeterministicAndGoesOnFromGivenSamples) {
  const SceneDef scene = test::scene();
  const ObjectDef o = test::object("L-shape");
  auto run = [&](const std::vector<PushSample>& start, int n) {
    Rig rig(scene, o, scene.start, 5);
    CollectParams P = collect_params_for(o);
    P.samples = n;
    P.active = true;
    KernelRegression reg(start);
    Rng rng(5);
    collect_strategy(rig, reg, P, rng);
    return reg.samples();
  };
  const auto a = run({}, 20), b = run({}, 20);
  EXPECT_EQ(a, b);
  // Given 20 samples all in one bin, the next pushes go to the empty bins, each to another.
  std::vector<PushSample> one_bin(20, a.front());
  const auto more = run(one_bin, 12);
  ASSERT_EQ(more.size(), 32u);
  const Coverage given = coverage_of(one_bin);
  auto bin = [&](const PushSample& s) {
    return given.contact_bin(s.p) * given.params.direction_bins + given.direction_bin(s.p, s.r);
  };
  std::set<int> bins;
  for (size_t i = 20; i < more.size(); ++i) {
    EXPECT_NE(bin(more[i]), bin(a.front())) << "sample " << i;
    bins.insert(bin(more[i]));
  }
  EXPECT_GE(bins.size(), 10u);  // a push may land next to its bin when the object moved
}

TEST(ActiveCollection, EvaluationRefillsTheRegionOfAFailedQuery) {
  // Five initial samples cannot solve a query; each failure is followed by `refill` pushes,
  // kept as supplemental samples, on the side that pushes the object the way it had to go.
  const SceneDef scene = test::scene();
  const ObjectDef o = test::object("box");
  Rig rig(scene, o, scene.start, 6);
  CollectParams P = collect_params_for(o);
  P.samples = 5;
  P.active = true;
  P.evaluate = true;
  P.max_queries = 3;
  P.evaluation.time_limit = 20.0;
  KernelRegression reg({});
  Rng rng(6);
  const CollectResult res = collect_strategy(rig, reg, P, rng);
  int failed = 0;
  for (bool ok : res.query_success) failed += !ok;
  ASSERT_GT(failed, 0);
  EXPECT_EQ(res.refills, failed * P.refill);
  EXPECT_GE(res.progress.supplemental, failed);  // most refill pushes move the object
}

}  // namespace
}  // namespace pushbench
