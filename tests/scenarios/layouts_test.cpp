// Generated layouts and the time that fits the way: what `generate-scenes` keeps, and the limit
// an obstacle trial is given.
#include <gtest/gtest.h>

#include "engine/deliver/planned.h"
#include "engine/experiment/experiment.h"
#include "engine/experiment/sweep.h"
#include "engine/scene/random_scene.h"
#include "tests/scenarios/collected.h"
#include "tests/test_util.h"

namespace pushbench {
namespace {

std::vector<ObjectDef> paper() {
  std::vector<ObjectDef> out;
  for (const std::string& n : paper_objects()) out.push_back(test::object(n));
  return out;
}

TEST(WayTimeLimit, FollowsTheWayProRataAndNeverFallsBelowFig10s) {
  EXPECT_DOUBLE_EQ(way_time_limit(0.0), 480.0);
  EXPECT_DOUBLE_EQ(way_time_limit(0.5), 480.0);
  EXPECT_DOUBLE_EQ(way_time_limit(0.8), 480.0);
  EXPECT_DOUBLE_EQ(way_time_limit(2.0), 1200.0);
  EXPECT_DOUBLE_EQ(way_time_limit(3.0), 1800.0);
}

TEST(Layout, ADrawThatAdmitsEveryPaperObjectIsFoundAndAWallAcrossIsRefusedNamingIt) {
  const SceneDef base = test::scene("fig10");
  // The first draw the generator keeps for layout 0 of the report set admits a way for every
  // paper object from every start.
  int kept = -1;
  for (int attempt = 0; attempt < 50 && kept < 0; ++attempt)
    if (layout_problem(random_scene(base, 2, 0, attempt).scene, paper(), 100000).empty())
      kept = attempt;
  ASSERT_GE(kept, 0);
  // The same layout with a wall across the whole table between the starts and the goal: no
  // way, and the reason names the start, the object and the planner's answer.
  SceneDef blocked = random_scene(base, 2, 0, kept).scene;
  const double h = 0.5 * blocked.table_size.y;
  blocked.obstacles.push_back({{0.0, -h}, {0.04, -h}, {0.04, h}, {0.0, h}});
  const std::string why = layout_problem(blocked, paper(), 20000);
  EXPECT_NE(why.find("start A, irregular: "), std::string::npos) << why;
  EXPECT_NE(why.find("no_path"), std::string::npos) << why;
}

TEST(Layout, AGapAgainstTheTablesEdgeIsDeliveredThroughAndTheLimitFollowsTheWay) {
  // A wall from the bottom edge that leaves its gap against the top edge, as generate-scenes
  // draws them: the way runs along the table's edge.
  SceneDef scene = test::scene("fig10");
  scene.name = "edge-gap";
  const double top = 0.5 * scene.table_size.y;
  scene.obstacles = {{{0.0, -top}, {0.04, -top}, {0.04, top - 0.55}, {0.0, top - 0.55}}};
  scene.goal = {0.55, -0.35};
  scene.starts = {{"A", {{{-0.55, -0.35}, 0.0}, {-0.8, -0.35}}}};
  const ObjectDef o = test::object("L-shape");
  ASSERT_EQ(layout_problem(scene, {o}, 100000), "");
  ExperimentContext ctx;
  ctx.scene = test::scene("fig10");
  ctx.objects[o.name] = o;
  ctx.strategies[strategy_key(o.name, "planned")] = test::collected(ctx.scene, o, 1);
  ctx.scenes[scene.name] = scene;
  ctx.way_time_limit = true;
  ctx.threads = 2;
  std::vector<TrialSpec> specs;
  for (int t = 0; t < 2; ++t) {
    TrialSpec s;
    s.scene = scene.name;
    s.object = o.name;
    s.start = "A";
    s.method = "planned";
    s.trial = t;
    s.goal = scene.goal;
    s.seed = 11 + t;
    specs.push_back(s);
  }
  for (const TrialOutcome& r : run_trials(ctx, specs)) {
    // The way goes up through the gap and down again: far longer than the straight 1.1 m.
    EXPECT_GT(r.result.way_length, 1.6);
    EXPECT_DOUBLE_EQ(r.result.time_limit, way_time_limit(r.result.way_length));
    EXPECT_GT(r.result.time_limit, 480.0);
    EXPECT_TRUE(r.result.success()) << outcome_name(r.result.outcome) << " in " << r.result.time;
  }
}

}  // namespace
}  // namespace pushbench
