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
/// the way; with their tracks.
/// The context the obstacle sweep gives the planned trials of `o` in `scene` (named `key`).
ExperimentContext planned_context(const SceneDef& scene, const ObjectDef& o,
                                  const std::string& key) {
  ExperimentContext ctx;
  ctx.scene = test::scene("fig10");
  ctx.objects[o.name] = o;
  ctx.strategies[strategy_key(o.name, "planned")] = test::collected(ctx.scene, o, 1);
  ctx.scenes[key] = scene;
  ctx.way_time_limit = true;
  ctx.record_tracks = true;
  ctx.threads = 2;
  return ctx;
}

std::vector<TrialOutcome> seeded_trials(const SceneDef& scene, const ObjectDef& o, Vec2 goal,
                                        const std::vector<std::pair<std::string, uint64_t>>& runs) {
  const ExperimentContext ctx = planned_context(scene, o, scene.name);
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

/// Layout `index` of hard family `f` drawn from `seed`: the first draw with `description` (as
/// generate-scenes writes it, before its difficulty).
SceneDef hard(LayoutFamily f, uint64_t seed, int index, const std::string& description) {
  const SceneDef base = test::scene("fig10");
  for (int attempt = 0; attempt < 200; ++attempt) {
    const RandomScene r = random_scene(base, f, seed, index, attempt);
    if (r.description == description) return r.scene;
  }
  ADD_FAILURE() << "no draw of " << layout_name(f, seed, index) << " is " << description;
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

// The hard layouts' tuning set (seed 1; `experiment obstacles --methods planned`, its trial
// seeds): trials that went over the table's edge, or ended stuck against it, where the object
// lay between its way and the edge, in a snake's strip, by a table's corner and in a pocket.
// Where the push wanted needs the robot beyond the edge or against a wall, the delivery takes
// the strategy's push most nearly the way wanted that it can make, and the robot's centre may
// come to 1 cm of the edge as on the empty table: each is delivered, and the robot's centre
// never leaves the table. With either rule alone switched off, one or more is not delivered.
TEST(Layout, AnObjectBetweenItsWayAndTheTablesEdgeIsBroughtBackWithoutStandingOffTheTable) {
  struct Case {
    LayoutFamily family;
    int index;
    std::string description, object, start;
    uint64_t seed;
  };
  const std::string snake0 =
      "snake1-00: 1.8 x 1.3 m; walls from alternating edges at x -0.11 (from the bottom, its gap "
      "0.52 m), 0.43 (from the top, its gap 0.55 m); the goal by the last wall's top end";
  const std::string snake2 =
      "snake1-02: 1.8 x 1.3 m; walls from alternating edges at x -0.12 (from the top, its gap "
      "0.55 m), 0.44 (from the bottom, its gap 0.47 m); the goal by the last wall's bottom end";
  const std::vector<Case> cases = {
      {LayoutFamily::kSnake, 0, snake0, "irregular", "C", 1706551730330851523u},
      {LayoutFamily::kSnake, 0, snake0, "irregular", "E", 7190057006530516757u},
      {LayoutFamily::kSnake, 0, snake0, "snake-shape", "E", 1986748605449592570u},
      {LayoutFamily::kSnake, 0, snake0, "L-shape", "D", 6588863295381242133u},
      {LayoutFamily::kSnake, 2, snake2, "L-shape", "C", 1959029104031995870u},
      {LayoutFamily::kSnake, 2, snake2, "scissors", "B", 2972479560490462266u},
      {LayoutFamily::kBeside, 7,
       "beside1-07: 3.0 x 2.0 m; the goal in the table's top-right corner, 0.17 and 0.16 m from "
       "its edges; a wall from the top edge at x 0.51, its gap 0.82 m against the bottom edge; a "
       "wall from the top edge at x -0.77, its gap 0.67 m against the bottom edge",
       "L-shape", "E", 9005127614591443597u},
      {LayoutFamily::kPocket, 3,
       "pocket1-03: 3.0 x 2.0 m; the goal 0.38 m deep in a pocket 0.75 m wide, open towards the "
       "far edge; a free wall of 0.39 m at (0.14, 0.71)",
       "L-shape", "B", 5194260596428860936u}};
  for (const Case& c : cases) {
    const SceneDef scene = hard(c.family, 1, c.index, c.description);
    const auto runs = seeded_trials(scene, test::object(c.object), scene.goal, {{c.start, c.seed}});
    ASSERT_EQ(runs.size(), 1u);
    const DeliveryResult& r = runs[0].result;
    const std::string which = scene.name + " " + c.object + " " + c.start;
    EXPECT_TRUE(r.success()) << which << ": " << outcome_name(r.outcome) << " in " << r.time;
    const Vec2 half = scene.table_size * 0.5;
    double beyond = -1.0;  // m the robot's centre came past the edge, at most
    for (Vec2 p : r.robot_track)
      beyond = std::max(beyond, std::max(std::abs(p.x) - half.x, std::abs(p.y) - half.y));
    EXPECT_LT(beyond, 0.0) << which << ": the robot was " << beyond << " m past the edge";
  }
}

TEST(Layout, TurningAtTheGoalWalksToNoStanceKnownOutOfReach) {
  // The operator's goals on the hard report set (`experiment obstacles --goals random:2 --scenes
  // out/hard2/...`), snake2-01, the snake-shape from F to its second goal, with a heading:
  // turning at the goal, the robot could get to none of the stances chosen, and each round
  // planned a walk to the next one (20,000 planner iterations for a tick of simulated time), so
  // that the trial ran on for hours. A stance out of reach is not walked to again while the
  // object lies where it was: the trial ends, delivered, in a few dozen plans.
  const SceneDef scene = hard(
      LayoutFamily::kSnake, 2, 1,
      "snake2-01: 2.4 x 1.8 m; walls from alternating edges at x -0.40 (from the top, its gap "
      "0.47 m), 0.16 (from the bottom, its gap 0.52 m), 0.74 (from the top, its gap 0.53 m); the "
      "goal by the last wall's top end");
  const std::string key = "out/hard2/snake2-01.json";  // as the sweep names it (the seeds' key)
  const ExperimentContext ctx = planned_context(scene, test::object("snake-shape"), key);
  const auto specs =
      random_goal_specs(ctx.scenes, {key}, {"snake-shape"}, {"F"}, 2, {"planned"}, 1);
  ASSERT_EQ(specs.size(), 2u);
  ASSERT_TRUE(specs[1].heading.has_value());
  const auto runs = run_trials(ctx, {specs[1]});
  ASSERT_EQ(runs.size(), 1u);
  const DeliveryResult& r = runs[0].result;
  EXPECT_TRUE(r.success()) << outcome_name(r.outcome) << " in " << r.time << " s";
  EXPECT_LT(r.robot_plans, 100) << "robot plans in " << r.time << " s";
}

}  // namespace
}  // namespace pushbench
