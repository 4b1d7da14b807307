#include "engine/experiment/experiment.h"

#include <gtest/gtest.h>

#include <map>
#include <set>

#include "engine/collect/collect.h"
#include "engine/experiment/provision.h"
#include "engine/scene/random_object.h"
#include "engine/sim/world.h"
#include "tests/test_util.h"

namespace pushbench {
namespace {

const std::vector<std::string> kObjects = {"disk", "box"};
const std::vector<std::string> kStarts = {"A", "B", "C"};

TEST(Experiment, ShardsPartitionTheSweep) {
  const auto all = table_specs(kObjects, kStarts, 4, {0.4, 0.0}, 1);
  EXPECT_EQ(all.size(), 2u * 3 * 4 * 2);
  std::multiset<std::tuple<std::string, std::string, std::string, int>> seen;
  for (int i = 0; i < 3; ++i)
    for (const auto& t :
         table_specs(kObjects, kStarts, 4, {0.4, 0.0}, 1, parse_shard(std::to_string(i) + "/3")))
      seen.insert({t.object, t.start, t.method, t.trial});
  EXPECT_EQ(seen.size(), all.size());
  for (const auto& t : all) EXPECT_EQ(seen.count({t.object, t.start, t.method, t.trial}), 1u);
  EXPECT_THROW(parse_shard("3/3"), InputError);
  EXPECT_THROW(parse_shard("1/0"), InputError);
  EXPECT_THROW(parse_shard("a/b"), InputError);
}

TEST(Experiment, BothMethodsOfATrialShareItsSeedAndStart) {
  const auto all = table_specs(kObjects, kStarts, 2, {0.4, 0.0}, 7);
  for (size_t i = 0; i + 1 < all.size(); i += 2) {
    EXPECT_EQ(all[i].seed, all[i + 1].seed);
    EXPECT_NE(all[i].method, all[i + 1].method);
  }
  EXPECT_NE(all[0].seed, all[2].seed);
}

TEST(Experiment, StartPerturbationIsSmall) {
  Rng rng(3);
  const StartPose s{{{0.1, 0.2}, 0.5}, {-0.2, 0.2}};
  for (int i = 0; i < 100; ++i) {
    const StartPose p = perturbed_start(s, rng);
    EXPECT_LE(norm(p.object.p - s.object.p), 0.0142);
    EXPECT_LE(std::abs(wrap_angle(p.object.theta - s.object.theta)), deg2rad(5.0) + 1e-12);
    EXPECT_LE(norm(p.robot - s.robot), 0.0142);
  }
}

TEST(Experiment, APerturbationThatPutsTheRobotOnTheObjectIsDrawnAgain) {
  ExperimentContext ctx;
  ctx.scene = test::scene("fig10");
  ctx.objects["disk"] = test::object("disk");                  // 8 cm radius; the robot's is 5 cm
  ctx.scene.starts["T"] = {{{0.0, 0.0}, 0.0}, {-0.135, 0.0}};  // 5 mm apart, perturbations 1 cm
  ctx.threads = 2;
  ctx.options.time_limit = 0.5;
  auto specs = table_specs({"disk"}, {"T"}, 20, ctx.scene.goal, 5);
  std::erase_if(specs, [](const TrialSpec& t) { return t.method != "dipole"; });
  int overlapping = 0;  // first draws that overlap: the test must exercise the redraw
  for (const TrialSpec& t : specs) {
    Rng rng(t.seed);
    overlapping +=
        !start_problem(ctx.scene, ctx.objects["disk"], perturbed_start(ctx.scene.starts["T"], rng))
             .empty();
  }
  EXPECT_GE(overlapping, 3);
  std::vector<TrialOutcome> a, b;
  ASSERT_NO_THROW(a = run_trials(ctx, specs));
  ASSERT_NO_THROW(b = run_trials(ctx, specs));
  ASSERT_EQ(a.size(), specs.size());
  for (size_t i = 0; i < a.size(); ++i)
    EXPECT_EQ(a[i].result.robot_path, b[i].result.robot_path) << "deterministic";
}

TEST(Experiment, AStartNoPerturbationFreesFailsTheSweepNamingTheTrial) {
  ExperimentContext ctx;
  ctx.scene = test::scene("fig10");
  ctx.objects["disk"] = test::object("disk");
  ctx.scene.starts["X"] = {{{0.0, 0.0}, 0.0}, {0.0, 0.0}};  // the robot inside the disk
  ctx.threads = 2;                                          // thrown in a worker thread
  auto specs = table_specs({"disk"}, {"X"}, 4, ctx.scene.goal, 5);
  try {
    run_trials(ctx, specs);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("trial disk X "), std::string::npos) << m;
    EXPECT_NE(
        m.find(
            "start X of scene fig10: robot start (0.000000, 0.000000) overlaps the object 'disk'"),
        std::string::npos)
        << m;
  }
}

TEST(Experiment, ObstacleSpecsShareASeedAcrossMethodsAndNameTheirScene) {
  std::map<std::string, SceneDef> scenes = {{"corridor", test::scene("corridor")},
                                            {"narrow", test::scene("narrow")}};
  const auto specs = obstacle_specs(scenes, {"corridor", "narrow"}, {"L-shape"}, {"A", "B"}, 2,
                                    {"dipole", "learned", "planned"}, 3);
  ASSERT_EQ(specs.size(), 2u * 2 * 2 * 3);
  EXPECT_EQ(specs[0].scene, "corridor");
  EXPECT_EQ(specs.back().scene, "narrow");
  EXPECT_EQ(specs[0].seed, specs[1].seed);  // the same trial for every method
  EXPECT_EQ(specs[0].seed, specs[2].seed);
  EXPECT_NE(specs[0].seed, specs[3].seed);   // the next trial
  EXPECT_NE(specs[0].seed, specs[12].seed);  // the other scene
  EXPECT_EQ(norm(specs.back().goal - scenes["narrow"].goal), 0.0);
  // Sharded: the shards together are the whole, with nothing twice.
  const auto s0 = obstacle_specs(scenes, {"corridor", "narrow"}, {"L-shape"}, {"A", "B"}, 2,
                                 {"dipole", "learned", "planned"}, 3, {0, 2});
  const auto s1 = obstacle_specs(scenes, {"corridor", "narrow"}, {"L-shape"}, {"A", "B"}, 2,
                                 {"dipole", "learned", "planned"}, 3, {1, 2});
  EXPECT_EQ(s0.size() + s1.size(), specs.size());
}

TEST(Experiment, RandomGoalsCoverTheTableEveryOtherWithAHeadingAndTheSameForEveryMethod) {
  std::map<std::string, SceneDef> scenes = {{"clutter", test::scene("clutter")},
                                            {"corridor", test::scene("corridor")}};
  const auto specs = random_goal_specs(scenes, {"clutter", "corridor"}, {"L-shape"}, {"A", "B"}, 40,
                                       {"planned", "dipole"}, 5);
  ASSERT_EQ(specs.size(), 2u * 2 * 40 * 2);
  Vec2 lo{1e9, 1e9}, hi{-1e9, -1e9};
  int headings = 0;
  for (size_t i = 0; i < specs.size(); i += 2) {
    const TrialSpec &p = specs[i], &d = specs[i + 1];
    EXPECT_EQ(p.method, "planned");
    EXPECT_EQ(d.method, "dipole");
    EXPECT_EQ(norm(p.goal - d.goal), 0.0);  // one goal for every method
    EXPECT_EQ(p.seed, d.seed);
    EXPECT_EQ(p.heading.has_value(), p.trial % 2 == 1);
    EXPECT_FALSE(d.heading.has_value());  // the dipole delivers a position only
    headings += p.heading.has_value();
    const Vec2 half = scenes.at(p.scene).table_size * 0.5;
    EXPECT_LE(std::abs(p.goal.x), half.x);
    EXPECT_LE(std::abs(p.goal.y), half.y);
    if (p.scene == "clutter") {
      lo = {std::min(lo.x, p.goal.x), std::min(lo.y, p.goal.y)};
      hi = {std::max(hi.x, p.goal.x), std::max(hi.y, p.goal.y)};
    }
  }
  EXPECT_EQ(headings, 2 * 2 * 20);
  // Over the whole table, not near its centre: clutter's 2.4 x 1.8 m, 80 goals.
  EXPECT_LT(lo.x, -0.9);
  EXPECT_GT(hi.x, 0.9);
  EXPECT_LT(lo.y, -0.6);
  EXPECT_GT(hi.y, 0.6);
  // The same seed, the same goals; another, others.
  const auto again = random_goal_specs(scenes, {"clutter", "corridor"}, {"L-shape"}, {"A", "B"}, 40,
                                       {"planned", "dipole"}, 5);
  EXPECT_EQ(norm(again[7].goal - specs[7].goal), 0.0);
  const auto other = random_goal_specs(scenes, {"clutter"}, {"L-shape"}, {"A"}, 1, {"planned"}, 6);
  EXPECT_GT(norm(other[0].goal - specs[0].goal), 1e-6);
}

TEST(Experiment, HeadingSpecsPairEachTrialWithAndWithoutItsHeading) {
  const auto specs = heading_specs({"L-shape"}, {"A", "B"}, 5, {0.4, 0.0}, 7, {0, 1});
  ASSERT_EQ(specs.size(), 20u);
  for (size_t i = 0; i < specs.size(); i += 2) {
    const TrialSpec &pos = specs[i], &pose = specs[i + 1];
    EXPECT_EQ(pos.method, "learned");
    EXPECT_FALSE(pos.heading.has_value());
    EXPECT_EQ(pose.method, "pose");
    EXPECT_EQ(pose.seed, pos.seed) << "the same start noise with and without the heading";
    ASSERT_TRUE(pose.heading.has_value());
    // Headings 0, 90, 180, 270 degrees in turn (270 wraps to -90).
    const double want[] = {0.0, 0.5 * kPi, kPi, -0.5 * kPi};
    EXPECT_NEAR(std::abs(wrap_angle(*pose.heading - want[pose.trial % 4])), 0.0, 1e-12);
  }
}

// `--goals edge`: every goal's marker lies with its bounding circle between kKeepOff and
// kKeepOff + kEdgeBand inside its nearest edge, all four edges are drawn, and the trials are
// the same ones (seeds, starts) as anywhere's, only the goals differ.
TEST(Experiment, EdgeGoalsLieInTheBandAlongTheTablesEdge) {
  const SceneDef scene = test::scene();
  std::map<std::string, ObjectDef> objects{{"L-shape", test::object("L-shape")}};
  const double r = objects.at("L-shape").marker_bounding_radius();
  const auto edge = placement_specs(scene, objects, {"L-shape"}, 400, 3, {}, true);
  const auto anywhere = placement_specs(scene, objects, {"L-shape"}, 400, 3);
  ASSERT_EQ(edge.size(), anywhere.size());
  const Vec2 half = scene.table_size * 0.5;
  int sides[4] = {0, 0, 0, 0};  // right, left, top, bottom
  int far_anywhere = 0;
  for (size_t i = 0; i < edge.size(); ++i) {
    EXPECT_EQ(edge[i].seed, anywhere[i].seed);
    const Vec2 g = edge[i].goal;
    const double dx = half.x - std::abs(g.x), dy = half.y - std::abs(g.y);
    const double inside = std::min(dx, dy);  // m from the nearest edge
    EXPECT_GE(inside, r + kKeepOff - 1e-9) << i;
    EXPECT_LE(inside, r + kKeepOff + kEdgeBand + 1e-9) << i;
    ++sides[dx < dy ? (g.x > 0 ? 0 : 1) : (g.y > 0 ? 2 : 3)];
    const Vec2 a = anywhere[i].goal;
    far_anywhere +=
        std::min(half.x - std::abs(a.x), half.y - std::abs(a.y)) > r + kKeepOff + kEdgeBand;
  }
  for (int n : sides) EXPECT_GT(n, 40);
  EXPECT_GT(far_anywhere, 200);  // anywhere's goals mostly lie further in: the band is a choice
}

TEST(Experiment, PlacementTrialsStartAnywhereAndAimAtAnyPoseOnTheTable) {
  const SceneDef scene = test::scene();
  std::map<std::string, ObjectDef> objects{{"L-shape", test::object("L-shape")},
                                           {"scissors", test::object("scissors")}};
  const auto all = placement_specs(scene, objects, {"L-shape", "scissors"}, 50, 3);
  ASSERT_EQ(all.size(), 100u);
  // The same sweep again gives the same trials; shards partition it.
  const auto again = placement_specs(scene, objects, {"L-shape", "scissors"}, 50, 3);
  size_t in_shards = 0;
  for (int i = 0; i < 3; ++i)
    in_shards += placement_specs(scene, objects, {"L-shape", "scissors"}, 50, 3, {i, 3}).size();
  EXPECT_EQ(in_shards, all.size());
  double min_heading = 10, max_heading = -10;
  for (size_t i = 0; i < all.size(); ++i) {
    const TrialSpec& t = all[i];
    EXPECT_EQ(t.method, "place");
    EXPECT_EQ(t.start, "random");
    EXPECT_EQ(t.seed, again[i].seed);
    EXPECT_EQ(t.goal.x, again[i].goal.x);
    ASSERT_TRUE(t.heading.has_value());
    min_heading = std::min(min_heading, *t.heading);
    max_heading = std::max(max_heading, *t.heading);
    // The goal's bounding circle lies kKeepOff inside the table.
    const double r = objects.at(t.object).marker_bounding_radius() + kKeepOff;
    EXPECT_LE(std::abs(t.goal.x), 0.5 * scene.table_size.x - r + 1e-12);
    EXPECT_LE(std::abs(t.goal.y), 0.5 * scene.table_size.y - r + 1e-12);
  }
  // Headings all round: 100 uniform draws leave no half turn unvisited.
  EXPECT_LT(min_heading, -0.5 * kPi);
  EXPECT_GT(max_heading, 0.5 * kPi);
  // Random starts: on the table, the robot clear of the object, the same from the same seed,
  // spread over the table rather than near one place.
  const ObjectDef& L = objects.at("L-shape");
  double spread = 0.0;
  Vec2 first;
  for (uint64_t seed = 1; seed <= 30; ++seed) {
    Rng a(seed), b(seed);
    const StartPose s = random_start(scene, L, a), s2 = random_start(scene, L, b);
    EXPECT_EQ(s.object.p.x, s2.object.p.x);
    EXPECT_EQ(s.robot.y, s2.robot.y);
    EXPECT_TRUE(start_problem(scene, L, s).empty());
    EXPECT_TRUE(scene.on_table(s.robot));
    EXPECT_TRUE(scene.on_table((s.object * L.X_BO()).p));
    if (seed == 1) first = s.object.p;
    spread = std::max(spread, norm(s.object.p - first));
  }
  EXPECT_GT(spread, 0.5);
}

TEST(Experiment, AStrategyOfAnotherObjectOfTheSameNameIsCollectedAgain) {
  // Generated shapes of every seed are named unseen-00 .. unseen-09: a strategy is reused only
  // for the very object it was collected on.
  const SceneDef scene = test::scene();
  const ObjectDef box = test::object("box");
  const std::string file = (test::fresh_temp_dir("fingerprint") / "box.csv").string();
  const auto first = load_or_collect(scene, box, file, false, 12, 1);
  ASSERT_FALSE(first.empty());
  EXPECT_EQ(load_or_collect(scene, box, file, false, 12, 2), first) << "the same object: reused";
  ObjectDef other = box;
  other.contact_friction = 0.6;
  EXPECT_NE(fingerprint(other), fingerprint(box));
  EXPECT_EQ(fingerprint(box), fingerprint(test::object("box")));
  const auto again = load_or_collect(scene, other, file, false, 12, 2);
  EXPECT_NE(again, first) << "another box: collected again (with seed 2)";
  EXPECT_EQ(load_strategy(file).meta.at("object_fingerprint"), fingerprint(other));
}

}  // namespace
}  // namespace pushbench
