#include "engine/collect/collect.h"

#include <gtest/gtest.h>

#include "tests/test_util.h"

namespace pushbench {
namespace {

TEST(BoundaryManoeuvre, ReturnsAnObjectPushedOutsideBackInside) {
  const SceneDef scene = test::scene();
  for (const char* name : {"box", "L-shape"}) {
    const ObjectDef o = test::object(name);
    DeliveryParams P;
    P.object_radius = o.marker_bounding_radius();
    // Object near the right edge, beyond the inset the collection keeps; robot on its left.
    StartPose st;
    st.object = {{0.80, 0.10}, 0.3};
    st.robot = {0.45, 0.10};
    Rig rig(scene, o, st, 4);
    const double inset = rig.world().scene().robot.radius + P.object_radius + P.circle_margin;
    ASSERT_TRUE(outside_boundary(scene, rig.settle().X_WO.p, inset)) << name;
    EXPECT_TRUE(reset_robot_obj_boundary(rig, P, inset)) << name;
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

}  // namespace
}  // namespace pushbench
