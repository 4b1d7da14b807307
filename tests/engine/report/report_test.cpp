#include <gtest/gtest.h>

#include <set>

#include "engine/collect/collect.h"
#include "engine/report/sweeps.h"
#include "engine/scene/random_object.h"
#include "tests/test_util.h"

namespace pushbench {
namespace {

const std::vector<std::string> kObjects = {"disk", "box"};
const std::vector<std::string> kStarts = {"A", "B", "C"};

TEST(Report, TrialsAreDeterministicAndTableMarkdownCountsThem) {
  ExperimentContext ctx;
  ctx.scene = test::scene("fig10");
  ctx.objects["disk"] = test::object("disk");
  ctx.threads = 2;
  auto specs = table_specs({"disk"}, {"B", "F"}, 2, ctx.scene.goal, 5);
  std::erase_if(specs, [](const TrialSpec& t) { return t.method != "dipole"; });
  const auto a = run_trials(ctx, specs);
  const auto b = run_trials(ctx, specs);
  ASSERT_EQ(a.size(), 4u);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_GT(a[i].result.object_path, 0.3) << "the goal is 0.4 m or more away";
    EXPECT_GT(a[i].result.robot_path, a[i].result.object_path * 0.5);
    EXPECT_TRUE(a[i].result.robot_track.empty()) << "tracks are not kept in sweeps";
    EXPECT_EQ(a[i].result.time, b[i].result.time);
    EXPECT_EQ(a[i].result.final_error, b[i].result.final_error);
    // The closest approach: under the final error (which comes from a settled pose, hence the
    // slack of a few noisy reports) and well under the 0.4 m the object started from.
    EXPECT_LE(a[i].result.closest, a[i].result.final_error + 0.002);
    EXPECT_LT(a[i].result.closest, 0.1);
    EXPECT_EQ(a[i].result.closest, b[i].result.closest);
  }
  const std::string md = table_markdown(a);
  int ok_b = 0;
  for (const auto& t : a) ok_b += t.spec.start == "B" && t.result.success();
  const std::string cell_b = "| B | " + std::to_string(ok_b * 50) + " |\n";
  EXPECT_NE(md.find(cell_b), std::string::npos) << md;
  // Only the methods that ran have columns.
  EXPECT_NE(md.find("| Initial position | disk dipole |\n"), std::string::npos) << md;
  EXPECT_EQ(md.find("ours"), std::string::npos) << md;
}

TEST(Report, ActiveCollectionRunsBesideRandomOnTheSameTrialsAndQueries) {
  EXPECT_EQ(strategy_key("L-shape", "learned"), "L-shape");
  EXPECT_EQ(strategy_key("L-shape", "active"), "L-shape@active");
  EXPECT_EQ(strategy_key("L-shape", "pose"), "L-shape");
  const SceneDef scene = test::scene("fig10");
  const auto table = table_specs({"box"}, {"A", "B"}, 2, scene.goal, 7, {}, {"learned", "active"});
  ASSERT_EQ(table.size(), 8u);
  for (size_t i = 0; i < table.size(); i += 2) {
    EXPECT_EQ(table[i].method, "learned");
    EXPECT_EQ(table[i + 1].method, "active");
    EXPECT_EQ(table[i].seed, table[i + 1].seed);
  }
  const auto learning = learning_specs(scene, {"box"}, {25, 50}, 3, 7, {}, {"learned", "active"});
  ASSERT_EQ(learning.size(), 12u);
  for (size_t i = 0; i < 6; ++i) {  // the same queries, in the same order, for both collections
    EXPECT_EQ(learning[i].method, "learned");
    EXPECT_EQ(learning[i + 6].method, "active");
    EXPECT_EQ(learning[i].goal, learning[i + 6].goal);
    EXPECT_EQ(learning[i].seed, learning[i + 6].seed);
    EXPECT_EQ(learning[i].samples, learning[i + 6].samples);
  }
  // Markdown: a column per collection; 1 of 3 random and 3 of 3 active at 25.
  std::vector<TrialOutcome> outcomes;
  for (const auto& spec : learning) {
    TrialOutcome t;
    t.spec = spec;
    const bool ok = spec.method == "active" || spec.samples == 50 || spec.trial == 0;
    t.result.outcome = ok ? Outcome::kSuccess : Outcome::kTimeout;
    outcomes.push_back(t);
  }
  const std::string md = learning_markdown(outcomes);
  EXPECT_NE(md.find("| samples | box random | box active |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 25 | 33 | 100 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 50 | 100 | 100 |"), std::string::npos) << md;
  std::vector<TrialOutcome> cells;
  for (const auto& spec : table) {
    TrialOutcome t;
    t.spec = spec;
    t.result.outcome =
        spec.method == "active" || spec.start == "A" ? Outcome::kSuccess : Outcome::kOutOfBounds;
    cells.push_back(t);
  }
  const std::string tmd = table_markdown(cells);
  EXPECT_NE(tmd.find("| Initial position | box ours | box ours, active |"), std::string::npos)
      << tmd;
  EXPECT_NE(tmd.find("| B | 0 | 100 |"), std::string::npos) << tmd;
}

TEST(Report, ObstaclesMarkdownCountsCellsAndTouchingAndHoldsNoWallTime) {
  std::vector<TrialOutcome> t;
  auto add = [&](const char* method, const char* start, Outcome o, double time, double touch) {
    TrialOutcome x;
    x.spec = {"corridor", "L-shape", start, method, 0, 0, {0.5, 0.1}, 1, {}};
    x.result.outcome = o;
    x.result.time = time;
    x.result.touch_time = touch;
    t.push_back(x);
  };
  add("planned", "A", Outcome::kSuccess, 100.0, 0.0);
  add("planned", "A", Outcome::kSuccess, 600.0, 3.0);
  add("planned", "B", Outcome::kNoPath, 1.0, 0.0);
  add("planned", "B", Outcome::kSuccess, 200.0, 0.0);
  add("dipole", "A", Outcome::kTimeout, 1200.0, 50.0);
  const std::string md = obstacles_markdown(t);
  EXPECT_NE(md.find("### corridor"), std::string::npos) << md;
  EXPECT_NE(md.find("| A | 100 | 0 |"), std::string::npos) << md;  // planned, then dipole
  EXPECT_NE(md.find("| B | 50 | - |"), std::string::npos) << md;
  // 3 of 4 succeed, the worst cell (B) at 50 %, 2 of 4 within 480 s, 1 of 3 successes touched,
  // mean time of the successes 300 s.
  EXPECT_NE(md.find("| planned | 4 | 75 | 50 | 50 | 33 | 300.0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("no_path 1"), std::string::npos) << md;
  EXPECT_EQ(md.find("ms"), std::string::npos) << md;  // nothing of the machine's speed
  EXPECT_NE(md.find("| dipole | 1 | 0 | 0 | 0 | - | - |"), std::string::npos) << md;
}

TEST(Report, HeadingsMarkdownComparesTimesAndReportsTheHeadingError) {
  std::vector<TrialOutcome> t;
  auto add = [&](const char* method, const char* start, bool ok, double time, double err_deg,
                 int turns) {
    TrialOutcome x;
    x.spec = {"", "L-shape", start, method, 0, 0, {0.4, 0.0}, 1, {}};
    x.result.outcome = ok ? Outcome::kSuccess : Outcome::kTimeout;
    x.result.time = time;
    x.result.final_heading_error = deg2rad(err_deg);
    x.result.turns = turns;
    t.push_back(x);
  };
  add("learned", "A", true, 100.0, 0.0, 0);
  add("learned", "B", true, 50.0, 0.0, 0);
  add("pose", "A", true, 150.0, -8.0, 2);
  add("pose", "B", true, 120.0, 4.0, 1);
  add("pose", "B", false, 600.0, 30.0, 5);  // a failure counts in the cell, not the means
  const std::string md = headings_markdown(t);
  EXPECT_NE(md.find("| A | 100 | 100 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| B | 100 | 50 |"), std::string::npos) << md;
  // 3 of 3 and 2 of 3; worst cell B at 50 %; mean times 75 and 135 s, ratio 1.80; heading
  // error |-8| and 4 deg: mean 6.0, max 8.0; 1.5 turning pushes per success.
  EXPECT_NE(md.find("| L-shape | 100 | 67 | 50 | 75.0 | 135.0 | 1.80 | 6.0 / 8.0 | 1.5 |"),
            std::string::npos)
      << md;
}

TEST(Report, PlacementTableCountsCoverageAndThePapersRuleApart) {
  std::vector<TrialOutcome> t;
  auto add = [&](const char* object, bool placed, double paper_at, double best, double time,
                 int pushes, double err_mm, double heading_deg) {
    TrialOutcome x;
    x.spec = {"", object, "random", "place", static_cast<int>(t.size()), 0, {0.1, 0.0}, 1, 0.3};
    x.result.outcome = placed ? Outcome::kSuccess : Outcome::kTimeout;
    x.result.time_to_paper = paper_at;
    x.result.best_coverage = best;
    x.result.coverage = best;
    x.result.time = time;
    x.result.pushes = pushes;
    x.result.final_error = err_mm / 1000.0;
    x.result.final_heading_error = deg2rad(heading_deg);
    t.push_back(x);
  };
  add("L-shape", true, 100.0, 0.97, 150.0, 30, 2.0, -0.5);
  add("L-shape", true, 90.0, 0.99, 130.0, 20, 1.0, 1.0);
  add("L-shape", true, 80.0, 0.96, 170.0, 40, 3.0, 0.25);
  add("L-shape", false, 70.0, 0.90, 600.0, 90, 9.0, 3.0);     // near by the paper's rule only
  add("scissors", false, -1.0, 0.50, 600.0, 80, 90.0, 40.0);  // never within the paper's rule
  const std::string md = placement_markdown(t, 0.95);
  EXPECT_NE(md.find("| object | trials | coverage >= 0.95 % | paper's rule % |"), std::string::npos)
      << md;
  // 3 of 4 placed, 4 of 4 within the paper's rule, mean best (0.97+0.99+0.96+0.90)/4 = 0.955;
  // the placed: times 130, 150, 170 (median 150), pushes 20, 30, 40, errors 1, 2, 3 mm, headings
  // 1.0, 0.5, 0.25 degrees (median 0.50).
  EXPECT_NE(md.find("| L-shape | 4 | 75 | 100 | 0.955 | 150 | 30 | 2.0 | 0.50 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| scissors | 1 | 0 | 0 | 0.500 | - | - | - | - |"), std::string::npos) << md;
  EXPECT_NE(md.find("| all | 5 | 60 | 80 | 0.864 |"), std::string::npos) << md;
  // The worst of each object: the least final coverage.
  const auto worst = worst_placements(t);
  ASSERT_EQ(worst.size(), 2u);
  EXPECT_EQ(worst[0].spec.trial, 3);
  EXPECT_EQ(worst[1].spec.object, "scissors");
}

TEST(Report, CoverageCurvesAverageTrialsHeldAtTheirLastValue) {
  std::vector<TrialOutcome> t(2);
  t[0].spec.object = t[1].spec.object = "L-shape";
  t[0].result.coverages = {0.0, 0.5, 0.96};
  t[1].result.coverages = {0.2, 0.4, 0.6, 0.8, 1.0};
  const auto curves = coverage_curves(t);
  ASSERT_EQ(curves.size(), 1u);
  const std::vector<double> want = {0.1, 0.45, 0.78, 0.88, 0.98};
  ASSERT_EQ(curves[0].mean.size(), want.size());
  for (size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(curves[0].mean[i], want[i], 1e-12) << i;
}

TEST(Report, HeadingCurvesHoldEndedTrialsAtTheirLastValue) {
  std::vector<TrialOutcome> t;
  auto add = [&](const char* object, std::vector<double> errors) {
    TrialOutcome x;
    x.spec.object = object;
    x.spec.method = "pose";
    x.result.heading_errors = std::move(errors);
    t.push_back(x);
  };
  add("L-shape", {1.0, 0.5, 0.1});
  add("L-shape", {-2.0, -1.0, -0.6, -0.3, -0.05});  // signed errors count by their size
  add("L-shape", {0.8, 0.2});
  add("disk", {});  // a trial without a heading: no curve
  const auto curves = heading_curves(t);
  ASSERT_EQ(curves.size(), 1u);
  EXPECT_EQ(curves[0].object, "L-shape");
  // Lengths 2, 3, 5: the curve runs to the 90th percentile, 5 s. Second 0: {1.0, 2.0, 0.8} -> 1.0;
  // second 1: {0.5, 1.0, 0.2} -> 0.5; second 2: {0.1, 0.6, 0.2} -> 0.2; second 3: {0.1, 0.3, 0.2}
  // -> 0.2; second 4: {0.1, 0.05, 0.2} -> 0.1.
  const std::vector<double> want = {1.0, 0.5, 0.2, 0.2, 0.1};
  ASSERT_EQ(curves[0].median.size(), want.size());
  for (size_t i = 0; i < want.size(); ++i) EXPECT_DOUBLE_EQ(curves[0].median[i], want[i]) << i;
}

TEST(Report, ObjectsGivenAsFilesAreNamedByTheirStemInTables) {
  TrialOutcome x;
  x.spec = {"", "out/unseen/unseen-03.json", "A", "learned", 0, 0, {0.4, 0.0}, 1, {}};
  x.result.outcome = Outcome::kSuccess;
  const std::string md = table_markdown({x});
  EXPECT_NE(md.find("| unseen-03 ours |"), std::string::npos) << md;
  EXPECT_EQ(md.find("out/unseen"), std::string::npos) << md;
}

TEST(Report, TransferAdaptsFromTheSameFirstDeliveryAndCountsTheWindow) {
  // The disk's strategy (collected here, 150 samples on fig10) on a copy 1.25 times its size.
  ExperimentContext ctx;
  ctx.scene = test::scene("fig10");
  const ObjectDef disk = test::object("disk");
  ctx.objects["disk"] = disk;
  const ObjectDef big = scaled_object(disk, 1.25);
  ctx.objects[big.name] = big;
  {
    Rig rig(ctx.scene, disk, ctx.scene.start, 4);
    CollectParams P = collect_params_for(disk);
    P.samples = 150;
    KernelRegression reg({});
    Rng rng(4);
    collect_strategy(rig, reg, P, rng);
    ctx.strategies["disk"] = reg.samples();
  }
  ctx.threads = 2;
  const TransferOutcome r = run_transfer(ctx, big.name, "disk", {"A", "F"}, 24, 3);
  ASSERT_EQ(r.frozen.size(), 24u);
  ASSERT_EQ(r.adapting.size(), 24u);
  EXPECT_EQ(r.samples_before, 150u);
  EXPECT_GT(r.samples_after, r.samples_before) << "deliveries add their pushes";
  // The first adapting delivery has nothing added yet: it is the frozen one, bit for bit.
  EXPECT_EQ(r.adapting[0].result.time, r.frozen[0].result.time);
  EXPECT_EQ(r.adapting[0].result.outcome, r.frozen[0].result.outcome);
  // Starts in turn; delivery i is trial i / 2 of its start, with the same seed in both runs.
  EXPECT_EQ(r.adapting[3].spec.start, "F");
  EXPECT_EQ(r.adapting[3].spec.trial, 1);
  EXPECT_EQ(r.adapting[3].spec.seed, r.frozen[3].spec.seed);
  // to_95: the first n >= 20 with 19 of deliveries n-19..n successes, counted here again.
  int want = -1;
  for (int n = 20; n <= 24 && want < 0; ++n) {
    int ok = 0;
    for (int i = n - 20; i < n; ++i) ok += r.adapting[i].result.success();
    if (ok >= 19) want = n;
  }
  EXPECT_EQ(r.to_95, want);
  const std::string md = transfer_markdown({r});
  EXPECT_NE(md.find("| disk-x1.25 | disk |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 1-20 | 21-24 |"), std::string::npos) << md;
}

}  // namespace
}  // namespace pushbench
