// A delivery that keeps to its way: the sides of the obstacles a way passes, the barriers that
// keep a re-plan on them, and the progress along the way that ends a delivery gaining nothing.
#include <gtest/gtest.h>

#include "engine/deliver/planned.h"
#include "engine/deliver/way_side.h"
#include "engine/plan/planner.h"
#include "tests/scenarios/collected.h"
#include "tests/test_util.h"

namespace pushbench {
namespace {

Polygon rect(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

TEST(WaySide, WaysRoundABoxOnOtherSidesAreToldApart) {
  const std::vector<Polygon> boxes = {rect(-0.1, -0.1, 0.1, 0.1), rect(0.5, 0.3, 0.6, 0.4)};
  const std::vector<Vec2> over = {{-0.5, 0.0}, {0.0, 0.3}, {0.5, 0.0}};
  const std::vector<Vec2> under = {{-0.5, 0.0}, {0.0, -0.3}, {0.5, 0.0}};
  const std::vector<Vec2> high = {{-0.5, 0.0}, {-0.2, 0.25}, {0.2, 0.25}, {0.5, 0.0}};
  EXPECT_EQ(sides_changed(over, under, boxes), std::vector<int>{0});
  EXPECT_TRUE(sides_changed(over, high, boxes).empty());  // the same side, another shape
  EXPECT_EQ(side_of(over, interior_point(boxes[0])), "right");
  EXPECT_EQ(side_of(under, interior_point(boxes[0])), "left");
}

TEST(WaySide, BarriersLeaveTheWayAndTieEveryObstacleToTheEdge) {
  const Vec2 table{1.8, 1.3};
  const std::vector<Polygon> boxes = {rect(-0.1, -0.1, 0.1, 0.1), rect(0.5, -0.6, 0.6, -0.4)};
  const std::vector<Vec2> over = {{-0.6, 0.0}, {0.0, 0.35}, {0.6, 0.0}};
  const std::vector<Polygon> cuts = side_barriers(over, boxes, table);
  ASSERT_EQ(cuts.size(), 2u);
  for (const Polygon& c : cuts) {
    // From inside its obstacle out to the table's edge, keeping the margin from the way.
    double reach = 0.0;
    for (Vec2 v : c) reach = std::max(reach, std::max(std::abs(v.x) - 0.9, std::abs(v.y) - 0.65));
    EXPECT_GT(reach, -1e-9);
    for (Vec2 w : over) EXPECT_GT(boundary_distance(c, w), 0.05);
  }
  // The box under the way is cut off below it, so that nothing passes it underneath.
  bool below = false;
  for (Vec2 v : cuts[0]) below |= v.y < -0.6;
  EXPECT_TRUE(below);
}

TEST(WaySide, AReplanKeepsTheSideOfTheWayWhileItIsOpen) {
  // A box in the middle of an empty table: unconstrained, the planner goes round either side as
  // its seed falls; kept to the side of the way above, it never goes below.
  const ObjectDef o = test::object("L-shape");
  PlanRequest r = way_request({1.8, 1.3}, {rect(-0.1, -0.15, 0.1, 0.15)}, o.marker_footprint(),
                              {{-0.55, 0.0}, 0.0}, {0.55, 0.0});
  const std::vector<Vec2> over = {{-0.55, 0.0}, {0.0, 0.45}, {0.55, 0.0}};
  int below_free = 0, below_kept = 0;
  for (uint32_t seed = 1; seed <= 12; ++seed) {
    r.seed = seed;
    r.barriers.clear();
    const PlanResult free = plan_object_path(r);
    ASSERT_TRUE(free.found());
    std::vector<Vec2> a;
    for (const Pose2& X : free.path) a.push_back(X.p);
    below_free += !sides_changed(over, a, r.obstacles).empty();
    r.barriers = side_barriers(over, r.obstacles, r.table_size);
    const PlanResult kept = plan_object_path(r);
    ASSERT_TRUE(kept.found()) << "seed " << seed;
    std::vector<Vec2> b;
    for (const Pose2& X : kept.path) b.push_back(X.p);
    below_kept += !sides_changed(over, b, r.obstacles).empty();
  }
  EXPECT_GT(below_free, 0);  // the check can fail: some free ways go below
  EXPECT_EQ(below_kept, 0);
  // Where the kept side is closed (a wall from the box to the top edge), there is no way on it.
  r.obstacles.push_back(rect(-0.02, 0.15, 0.02, 0.65));
  r.barriers = side_barriers(over, r.obstacles, r.table_size);
  r.iterations = 20000;
  EXPECT_FALSE(plan_object_path(r).found());
}

TEST(PlannedDelivery, ReplansKeepTheSideOfABoxTheWayPasses) {
  // A box in the middle of the table, the object knocked back along its way three times, so
  // that the way is planned again from behind the box each time: the re-plans keep the side the
  // first way took (chosen at random among equal ones, they went round the other side too).
  SceneDef scene = test::scene();
  scene.obstacles = {rect(-0.1, -0.15, 0.1, 0.15)};
  const ObjectDef o = test::object("L-shape");
  int changes = 0, replans = 0, delivered = 0;
  for (uint64_t seed : {21u, 22u, 23u}) {
    StartPose from;
    from.object = {{-0.6, 0.0}, 0.0};
    from.robot = {-0.85, 0.0};
    Rig rig(scene, o, from, seed);
    int knocks = 0;
    rig.set_tick_observer([&](const Rig&) {
      const Pose2 X_WB = rig.world().object_body_pose();
      if (knocks < 3 && rig.time() > 25.0 * (knocks + 1) && X_WB.p.x > -0.45) {
        ++knocks;
        rig.world().teleport_object({X_WB.p - Vec2{0.15, 0.0}, X_WB.theta});
      }
    });
    KernelRegression reg(test::collected(test::scene(), o, 22));
    DeliveryRequest request = delivery_to({0.6, 0.0});
    request.object_radius = o.marker_bounding_radius();
    request.options.time_limit = 900.0;
    PlannedInputs in;
    in.footprint = o.marker_footprint();
    in.seed = static_cast<uint32_t>(seed);
    const DeliveryResult r = deliver_planned(rig, reg, request, in);
    changes += r.side_changes;
    replans += r.replans;
    delivered += r.success();
  }
  EXPECT_GE(replans, 6);  // the knocks made the re-plans
  EXPECT_EQ(changes, 0);
  EXPECT_GE(delivered, 2);
}

TEST(WayProgress, GainingNothingAlongTheWayForTheWindowIsAStall) {
  WayProgress p(100.0, 0.05);
  p.follow({{0.0, 0.0}, {1.0, 0.0}}, true, 0.0);
  EXPECT_FALSE(p.stalled(0.0, {0.0, 0.0}));
  EXPECT_NEAR(p.to_go(), 1.0, 1e-12);
  EXPECT_FALSE(p.stalled(60.0, {0.04, 0.0}));  // 4 cm: not yet a gain
  EXPECT_FALSE(p.stalled(90.0, {0.06, 0.0}));  // 6 cm: a gain, the window starts again
  EXPECT_DOUBLE_EQ(p.since(), 90.0);
  EXPECT_FALSE(p.stalled(180.0, {0.06, 0.3}));  // off the way: what is to go grows
  EXPECT_NEAR(p.to_go(), 0.94 + 0.3, 1e-9);
  EXPECT_TRUE(p.stalled(191.0, {0.07, 0.0}));
  EXPECT_NEAR(p.longest(), 101.0, 1e-9);
  // A way on other sides starts the least anew; the same sides keep it.
  p.follow({{0.07, 0.0}, {0.07, 2.0}, {1.0, 2.0}}, true, 200.0);
  EXPECT_FALSE(p.stalled(250.0, {0.07, 0.0}));
  EXPECT_NEAR(p.least(), 2.93, 1e-9);
}

TEST(PlannedDelivery, ADeliveryThatGainsNothingAlongItsWayEndsStuckEarlySayingWhereAndWhy) {
  // Whatever the robot does, the object is put back where it lay every tick: no gain along the
  // way, and the delivery ends stuck after the stated 900 s, not at its limit of 1,500 s.
  const SceneDef scene = test::scene("corridor");
  const ObjectDef o = test::object("L-shape");
  Rig rig(scene, o, scene.start_named("C"), 13);
  const Pose2 X_WB = rig.world().object_body_pose();
  rig.set_tick_observer([&](const Rig&) { rig.world().teleport_object(X_WB); });
  KernelRegression reg(test::collected(test::scene(), o, 22));
  DeliveryRequest request = delivery_to(scene.goal);
  request.object_radius = o.marker_bounding_radius();
  request.options.time_limit = 1500.0;
  PlannedInputs in;
  in.footprint = o.marker_footprint();
  const DeliveryResult r = deliver_planned(rig, reg, request, in);
  EXPECT_EQ(r.outcome, Outcome::kStuck);
  EXPECT_LT(r.time, 1100.0);
  EXPECT_NE(r.why.find("no 5 cm gained along the way in 900 s"), std::string::npos) << r.why;
  // Where the object lay as the delivery saw it at its end.
  char where[64];
  std::snprintf(where, sizeof where, "the object at (%.2f, %.2f)", rig.state().X_WO.p.x,
                rig.state().X_WO.p.y);
  EXPECT_LT(norm(rig.state().X_WO.p - (X_WB * o.X_BO()).p), 0.1);
  EXPECT_NE(r.why.find(where), std::string::npos) << r.why;
}

}  // namespace
}  // namespace pushbench
