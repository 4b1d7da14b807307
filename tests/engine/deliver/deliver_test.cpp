#include "engine/deliver/deliver.h"

#include <gtest/gtest.h>

#include "engine/collect/collect.h"
#include "engine/deliver/dipole.h"
#include "tests/test_util.h"

namespace pushbench {
namespace {

/// A strategy collected in the test itself: a few hundred random pushes on the default scene.
std::vector<PushSample> collect(const ObjectDef& o, int samples, uint64_t seed) {
  const SceneDef scene = test::scene();
  Rig rig(scene, o, scene.start, seed);
  CollectParams P = collect_params_for(o);
  P.samples = samples;
  KernelRegression reg({});
  Rng rng(seed);
  collect_strategy(rig, reg, P, rng);
  return reg.samples();
}

const Vec2 kGoals[] = {{0.45, 0.25}, {-0.45, 0.20}, {0.35, -0.30}, {-0.40, -0.25}, {0.0, 0.35}};

int deliveries(const char* name, const std::vector<PushSample>& strategy) {
  const SceneDef scene = test::scene();
  const ObjectDef o = test::object(name);
  int ok = 0;
  for (int i = 0; i < 5; ++i) {
    Rig rig(scene, o, scene.start, 100 + i);
    KernelRegression reg(strategy);
    DeliveryParams P;
    P.object_radius = o.marker_bounding_radius();
    const DeliveryResult r = deliver_learned(rig, reg, kGoals[i], P);
    const double truth_error = norm(rig.world().object_marker_pose().p - kGoals[i]);
    if (r.success()) {
      EXPECT_LT(truth_error, P.success_radius + 0.003) << name << " goal " << i;
    }
    ok += r.success() && truth_error < P.success_radius + 0.003;
  }
  return ok;
}

TEST(Delivery, CollectedStrategyDeliversDiskAndLShapeToFiveGoals) {
  const int disk = deliveries("disk", collect(test::object("disk"), 250, 21));
  const int l_shape = deliveries("L-shape", collect(test::object("L-shape"), 300, 22));
  std::printf("learned: disk %d/5, L-shape %d/5\n", disk, l_shape);
  EXPECT_GE(disk, 4);
  EXPECT_GE(l_shape, 4);
}

TEST(Delivery, DipoleDeliversTheDisk) {
  const SceneDef scene = test::scene();
  const ObjectDef o = test::object("disk");
  int ok = 0;
  for (int i = 0; i < 5; ++i) {
    Rig rig(scene, o, scene.start, 200 + i);
    ok += deliver_dipole(rig, kGoals[i], DipoleParams{}).success();
  }
  std::printf("dipole: disk %d/5\n", ok);
  EXPECT_GE(ok, 4);
}

TEST(Delivery, DipoleFieldPointsWhereTheDesignSays) {
  const Vec2 object{0, 0}, goal{1, 0};
  const Vec2 behind = dipole_direction({-0.2, 0.0}, object, goal, 2.0);
  EXPECT_NEAR(behind.x, 1.0, 1e-12);  // push toward the goal
  const Vec2 beside = dipole_direction({0.0, 0.2}, object, goal, 2.0);
  EXPECT_NEAR(beside.x, -1.0, 1e-12);  // back off and circle round
}

TEST(Delivery, SpecialCaseRepositionsAndThenGainsOnTheGoal) {
  // A strategy whose only push from where the robot stands moves the object away from the goal
  // (to -x), while pushes from the other side move it toward the goal (+x).
  const ObjectDef o = test::object("disk");
  std::vector<PushSample> d;
  for (int i = 0; i < 5; ++i) {
    const double y = 0.004 * (i - 2);
    PushSample from_right;  // robot right of the disk pushing -x: object goes -x
    from_right.p = {0.14, y};
    from_right.r = {-0.06, 0.0};
    from_right.s = {-0.03, 0.0};
    d.push_back(from_right);
    PushSample from_left = from_right;  // robot left pushing +x: object goes +x
    from_left.p = {-0.14, y};
    from_left.r = {0.06, 0.0};
    from_left.s = {0.03, 0.0};
    d.push_back(from_left);
  }
  SceneDef scene = test::scene();
  StartPose st;
  st.object = {{0.0, 0.0}, 0.0};
  st.robot = {0.14, 0.0};
  st.robot_heading = kPi;  // facing the disk from its right
  Rig rig(scene, o, st, 7);
  // General case with p on the right and the goal at +x: the nearest samples in (p, s) are the
  // from_right ones (p matches exactly), so the first push moves the object away from the goal.
  const Vec2 goal{0.40, 0.0};
  KernelRegression reg(d);
  DeliveryParams P;
  P.object_radius = o.marker_bounding_radius();
  P.continuous = false;  // one discrete push at a time, so each step can be inspected
  P.time_limit = 200.0;
  const DeliveryResult r = deliver_learned(rig, reg, goal, P);
  EXPECT_GE(r.repositions, 1);
  EXPECT_TRUE(r.success()) << outcome_name(r.outcome) << " error " << r.final_error;
  EXPECT_LT(norm(rig.world().object_marker_pose().p - goal), 0.03);
}

}  // namespace
}  // namespace pushbench
