// The obstacle scenes as assets of a planned delivery: what every start and goal promises the
// six paper objects (the scene reader checks points only).
#include <gtest/gtest.h>

#include "engine/deliver/planned.h"
#include "engine/plan/planner.h"
#include "engine/sim/world.h"
#include "tests/test_util.h"

namespace pushbench {
namespace {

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
        r.edge_clearance = 0.0;
        EXPECT_TRUE(footprint_valid(r, pose.object)) << name << " " << start << " " << object;
        // The robot stands clear of the object and the obstacles at every start.
        EXPECT_EQ(start_problem(scene, test::object(object), pose), "")
            << name << " " << start << " " << object;
      }
      // And the goal has room for the object, at some heading, with the robot's clearance.
      PlanRequest g = r;
      g.footprint = test::object(object).marker_footprint();
      g.clearance = kPlanClearance;
      g.edge_clearance = PlanRequest{}.edge_clearance;
      bool fits = false;
      for (int k = 0; k < 16 && !fits; ++k) fits = footprint_valid(g, {scene.goal, k * kPi / 8.0});
      EXPECT_TRUE(fits) << name << " goal, " << object;
    }
  }
}

}  // namespace
}  // namespace pushbench
