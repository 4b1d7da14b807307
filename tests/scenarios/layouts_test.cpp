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

/// The planned trials of `o` to `goal` in `scene` given by their starts and seeds, the strategy
/// collected on Fig. 10's empty table as the experiments collect it, the time limit following
/// the way.
std::vector<TrialOutcome> seeded_trials(const SceneDef& scene, const ObjectDef& o, Vec2 goal,
                                        const std::vector<std::pair<std::string, uint64_t>>& runs) {
  ExperimentContext ctx;
  ctx.scene = test::scene("fig10");
  ctx.objects[o.name] = o;
  ctx.strategies[strategy_key(o.name, "planned")] = test::collected(ctx.scene, o, 1);
  ctx.scenes[scene.name] = scene;
  ctx.way_time_limit = true;
  ctx.threads = 2;
  std::vector<TrialSpec> specs;
  for (const auto& [start, seed] : runs) {
    TrialSpec s;
    s.scene = scene.name;
    s.object = o.name;
    s.start = start;
    s.method = "planned";
    s.trial = static_cast<int>(specs.size());
    s.goal = goal;
    s.seed = seed;
    specs.push_back(s);
  }
  return run_trials(ctx, specs);
}

/// Layout `index` of the set drawn from `seed` as generate-scenes writes it: the first draw
/// with `description`.
SceneDef generated(uint64_t seed, int index, const std::string& description) {
  const SceneDef base = test::scene("fig10");
  for (int attempt = 0; attempt < 200; ++attempt) {
    const RandomScene r = random_scene(base, seed, index, attempt);
    if (r.description == description) return r.scene;
  }
  ADD_FAILURE() << "no draw of layout " << index << " is " << description;
  return base;
}

/// `n` planned trials of `o` from `start` to `goal` in `scene`, seeds 11, 12, ...
std::vector<TrialOutcome> planned_trials(const SceneDef& scene, const ObjectDef& o,
                                         const std::string& start, Vec2 goal, int n) {
  std::vector<std::pair<std::string, uint64_t>> runs;
  for (int t = 0; t < n; ++t) runs.emplace_back(start, 11 + t);
  return seeded_trials(scene, o, goal, runs);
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
  for (const TrialOutcome& r : planned_trials(scene, o, "A", scene.goal, 2)) {
    // The way goes up through the gap and down again: far longer than the straight 1.1 m.
    EXPECT_GT(r.result.way_length, 1.6);
    EXPECT_DOUBLE_EQ(r.result.time_limit, way_time_limit(r.result.way_length));
    EXPECT_GT(r.result.time_limit, 480.0);
    EXPECT_TRUE(r.result.success()) << outcome_name(r.result.outcome) << " in " << r.result.time;
  }
}

TEST(Layout, ADeadEndBeforeTheGoalIsGoneRoundAndTheObjectNeverPushedOffTheTable) {
  // A U of walls open towards the starts with the goal behind its closed end: the way goes round
  // it through the strips beside the table's edges. Without the heading nearest the object's
  // own in tight places and the guard on the outline's distance from the edge, both trials
  // ended out of bounds: the object was turned half round in the strip and swept over the edge.
  SceneDef scene = test::scene("fig10");
  scene.name = "dead-end";
  scene.obstacles = {{{-0.1, -0.2}, {0.3, -0.2}, {0.3, -0.16}, {-0.1, -0.16}},
                     {{-0.1, 0.16}, {0.3, 0.16}, {0.3, 0.2}, {-0.1, 0.2}},
                     {{0.26, -0.2}, {0.3, -0.2}, {0.3, 0.2}, {0.26, 0.2}}};
  scene.goal = {0.6, 0.0};
  scene.starts = {{"A", {{{-0.55, 0.0}, 0.0}, {-0.8, 0.0}}}};
  const ObjectDef o = test::object("L-shape");
  ASSERT_EQ(layout_problem(scene, {o}, 100000), "");
  // Of the two trials one is delivered; the other ends stuck after 40 plans, re-planned from one
  // side of the U to the other (the class still open, docs/RESULTS.md): neither leaves the table.
  int delivered = 0;
  for (const TrialOutcome& r : planned_trials(scene, o, "A", scene.goal, 2)) {
    EXPECT_NE(r.result.outcome, Outcome::kOutOfBounds) << "in " << r.result.time;
    delivered += r.result.success();
    // Round the U's outside: the way is longer than the straight 1.15 m by the detour.
    EXPECT_GT(r.result.way_length, 1.4);
  }
  EXPECT_GE(delivered, 1);
}

TEST(Layout, TheLongestObjectBesideAWallIsNotTurnedAgainstIt) {
  // The report set's layout 7, scissors from B and F (trials 4 and 3 of its table): stopped by
  // the guard beside the L's wall, the next way asked for a heading there that the pushes could
  // reach only by pressing the scissors against the wall, and both timed out touching it for
  // 806 and 267 s. A leg that starts with the object within the guard of an obstacle asks for
  // no heading, and both are delivered.
  const SceneDef scene =
      generated(2, 7,
                "gen2-07: 2.4 x 1.8 m; a wall across at x -0.42 with a 0.50 m gap at y -0.07; an "
                "L of walls (0.54 and 0.52 m) at (-0.19, 0.30)");
  const ObjectDef o = test::object("scissors");
  for (const TrialOutcome& r : seeded_trials(
           scene, o, scene.goal, {{"B", 6833987430544636245u}, {"F", 3576627681199222062u}})) {
    EXPECT_TRUE(r.result.success())
        << r.spec.start << ": " << outcome_name(r.result.outcome) << " in " << r.result.time
        << " s, touching " << r.result.touch_time << " s";
    EXPECT_LT(r.result.touch_time, 120.0) << r.spec.start;
  }
}

TEST(Layout, AGoalBesideABoxIsDeliveredWithTheGoalsClearance) {
  // In clutter, 12 cm from the box at x = 0.74 the L-shape has no room at any heading with the
  // robot's clearance; with the goal's 2 cm it has, and is delivered there.
  const SceneDef scene = test::scene("clutter");
  const ObjectDef o = test::object("L-shape");
  const Vec2 goal{0.60, 0.0};
  EXPECT_NE(fit_problem(scene, o, scene.start_named("A"), goal, kPlanClearance), "");
  EXPECT_EQ(room_problem(scene, o, goal), "");
  for (const TrialOutcome& r : planned_trials(scene, o, "A", goal, 2)) {
    EXPECT_TRUE(r.result.success()) << outcome_name(r.result.outcome) << " in " << r.result.time;
    EXPECT_LT(r.result.final_error, kSuccessRadius);
  }
}
}  // namespace
}  // namespace pushbench
