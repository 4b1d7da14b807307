#include "engine/plan/planner.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/engine/plan/plan_cases.h"
#include "tests/test_util.h"

namespace pushbench {
namespace {

using namespace plan_cases;

/// Every pose along the path, at 2 mm, is valid: no wall was stepped over.
void expect_valid_all_along(const PlanRequest& r, const PlanResult& p) {
  ASSERT_GE(p.path.size(), 2u);
  for (size_t i = 0; i + 1 < p.path.size(); ++i) {
    const Pose2 a = p.path[i], b = p.path[i + 1];
    const int n = std::max(2, static_cast<int>(norm(b.p - a.p) / 0.002));
    for (int k = 0; k <= n; ++k) {
      const double t = static_cast<double>(k) / n;
      const Pose2 X{a.p + (b.p - a.p) * t, a.theta + wrap_angle(b.theta - a.theta) * t};
      ASSERT_TRUE(footprint_valid(r, X)) << "segment " << i << " at t = " << t;
    }
  }
  EXPECT_LT(norm(p.path.back().p - r.goal), 1e-9);
  EXPECT_LT(norm(p.path.front().p - r.start.p), 1e-9);
}

TEST(Planner, AFreeTableGivesTheStraightWay) {
  const PlanRequest r = free_table();
  const PlanResult p = plan_object_path(r);
  ASSERT_TRUE(p.found()) << p.why;
  EXPECT_NEAR(p.length, norm(r.goal - r.start.p), 1e-6);  // simplified to one segment
  expect_valid_all_along(r, p);
}

TEST(Planner, ABoxInTheWayIsGoneRoundWithTheClearance) {
  const PlanRequest r = detour();
  const PlanResult p = plan_object_path(r);
  ASSERT_TRUE(p.found()) << p.why;
  EXPECT_GT(p.length, 1.0 + 0.01);  // longer than the blocked straight metre
  EXPECT_LT(p.length, 1.6);         // and not a wander round the table
  EXPECT_GE(p.min_clearance, r.clearance - 1e-9);
  expect_valid_all_along(r, p);
}

TEST(Planner, AGapTooNarrowForAnyHeadingIsNoPath) {
  PlanRequest quick = gap_too_narrow();
  quick.iterations = 3000;
  const PlanResult p = plan_object_path(quick);
  EXPECT_EQ(p.status, PlanStatus::kNoPath) << plan_status_name(p.status);
  EXPECT_NE(p.why.find("3000 planner iterations"), std::string::npos) << p.why;
}

TEST(Planner, AGapPassableOnlyWhenTurnedIsPassedTurned) {
  // A 30 x 6 cm bar, started across the gap's direction: 6 cm + 2 x 2 cm fits the 14 cm gap only
  // with the bar along x.
  const PlanRequest r = gap_passable_turned();
  const PlanResult p = plan_object_path(r);
  ASSERT_TRUE(p.found()) << p.why;
  expect_valid_all_along(r, p);
  // Where the bar's centre crosses the wall it lies near x: its cut across the gap is
  // 6 cm / cos(a) + 2 cm x tan(a) (the wall's thickness), which with 2 x 2 cm of clearance fits
  // 14 cm only for headings a within about 43 degrees of x. It started at 90.
  for (size_t i = 0; i + 1 < p.path.size(); ++i) {
    const Pose2 a = p.path[i], b = p.path[i + 1];
    if ((a.p.x < 0.0) == (b.p.x < 0.0)) continue;
    const double t = -a.p.x / (b.p.x - a.p.x);
    const double heading = a.theta + wrap_angle(b.theta - a.theta) * t;
    EXPECT_LT(std::abs(std::sin(heading)), std::sin(deg2rad(45.0))) << "heading " << heading;
  }
}

TEST(Planner, AThinWallIsNotSteppedOver) {
  // A 4 mm wall with no gap but a long way round; the motion check's step stays below it.
  const PlanRequest r = thin_wall();
  const PlanResult p = plan_object_path(r);
  ASSERT_TRUE(p.found()) << p.why;
  EXPECT_LE(p.resolution, 0.002 + 1e-12);
  expect_valid_all_along(r, p);
  EXPECT_GT(p.length, 0.9);  // round the wall's open end at y = -0.45, not through it
}

TEST(Planner, BlockedStartsAndGoalsAreSaidSo) {
  const Polygon box = rect(-0.05, -0.05, 0.05, 0.05);
  const std::vector<Polygon> obstacle = {rect(0.3, -0.1, 0.5, 0.1)};
  PlanResult p = plan_object_path(request(box, {{-0.5, 0.0}, 0.0}, {0.4, 0.0}, obstacle));
  EXPECT_EQ(p.status, PlanStatus::kGoalBlocked);
  EXPECT_NE(p.why.find("does not fit at the goal"), std::string::npos) << p.why;
  p = plan_object_path(request(box, {{0.4, 0.0}, 0.0}, {-0.5, 0.0}, obstacle));
  EXPECT_EQ(p.status, PlanStatus::kStartBlocked);
  p = plan_object_path(request(box, {{0.0, 0.0}, 0.0}, {0.88, 0.0}, {}));  // off the table
  EXPECT_EQ(p.status, PlanStatus::kGoalBlocked);
}

TEST(Planner, ClearanceIsZeroWhenOverlappingAndExactOtherwise) {
  PlanRequest r = request(rect(-0.05, -0.05, 0.05, 0.05), {}, {}, {rect(0.1, -0.05, 0.2, 0.05)});
  EXPECT_NEAR(footprint_clearance(r, {{0.0, 0.0}, 0.0}), 0.05, 1e-12);
  EXPECT_EQ(footprint_clearance(r, {{0.1, 0.0}, 0.0}), 0.0);
  EXPECT_EQ(footprint_clearance(r, {{0.15, 0.0}, 0.3}), 0.0);  // inside: no edge crossing
  EXPECT_TRUE(std::isinf(footprint_clearance(request(r.footprint, {}, {}, {}), {})));
}

// The obstacle scenes' starts and goals leave every paper object clear of every obstacle (the
// reader checks points only; the object's size is the scene's promise to these six objects).
TEST(Planner, ObstacleScenesStartEveryPaperObjectClearOfTheObstacles) {
  for (const char* name : {"corridor", "l-turn", "clutter", "narrow"}) {
    const SceneDef scene = test::scene(name);
    ASSERT_FALSE(scene.obstacles.empty()) << name;
    ASSERT_EQ(scene.starts.size(), 6u) << name;
    for (const char* object :
         {"irregular", "irregular-corner", "L-shape", "wire-cutter", "scissors", "snake-shape"}) {
      PlanRequest r;
      r.footprint = test::object(object).outline;  // body frame: posed by the start's X_WB
      r.obstacles = scene.obstacles;
      r.table_size = scene.table_size;
      for (const auto& [start, pose] : scene.starts) {
        EXPECT_GT(footprint_clearance(r, pose.object), 0.02)
            << name << " " << start << " " << object;
        r.clearance = 0.0;
        EXPECT_TRUE(footprint_valid(r, pose.object)) << name << " " << start << " " << object;
      }
    }
  }
}

}  // namespace
}  // namespace pushbench
