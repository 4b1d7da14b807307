// The progress view's reading of a sweep's files: journals (with the wall times their trials
// finished at), shards' results and the merged results, on a clock the test sets.
#include "engine/experiment/progress.h"

#include <gtest/gtest.h>

#include <fstream>

#include "engine/core/error.h"
#include "engine/experiment/journal.h"
#include "engine/experiment/sweep.h"
#include "tests/test_util.h"

namespace pushbench {
namespace {

const std::vector<std::string> kObjects = {"disk"};
const std::vector<std::string> kStarts = {"A", "B", "C"};

TrialOutcome outcome(const TrialSpec& spec, bool success) {
  TrialOutcome t;
  t.spec = spec;
  t.result.outcome = success ? Outcome::kSuccess : Outcome::kTimeout;
  t.result.time = 10.0;
  return t;
}

/// The options of shard i of n of a small table sweep, and its trials.
SweepOptions shard_options(int i, int n) {
  SweepOptions o;
  o.objects = kObjects;
  o.starts = kStarts;
  o.trials = 2;
  o.shard = std::to_string(i) + "/" + std::to_string(n);
  return o;
}
std::vector<TrialSpec> shard_specs(int i, int n) {
  return table_specs(kObjects, kStarts, 2, {0.4, 0.0}, 1,
                     parse_shard(std::to_string(i) + "/" + std::to_string(n)));
}

TEST(Progress, ReadsRunningShardsCountsFailuresAndEstimatesTheTimeLeft) {
  const auto dir = test::fresh_temp_dir("progress");
  const std::string prefix = (dir / "fig11").string();
  // Shard 0/2 finished (its results), shard 1/2 running: 3 of its 6 trials, 1 failed, finished
  // at t = 1000, 1030 and 1060 s; the clock reads 1090.
  {
    const SweepOptions o0 = shard_options(0, 2);
    const auto s0 = shard_specs(0, 2);
    std::vector<TrialOutcome> done;
    for (size_t k = 0; k < s0.size(); ++k) done.push_back(outcome(s0[k], k != 0));
    save_sweep_results(shard_prefix(prefix, 0, 2), "table", o0, done,
                       sweep_record("table", o0, ""));
  }
  const auto s1 = shard_specs(1, 2);
  ASSERT_EQ(s1.size(), 6u);
  {
    double now = 1000.0;
    SweepJournal j(shard_prefix(prefix, 1, 2) + ".partial.jsonl",
                   sweep_identity("table", shard_options(1, 2)), s1, false, [&] { return now; });
    for (int k = 0; k < 3; ++k, now += 30.0) j.record(outcome(s1[k], k != 1));
  }
  const SweepProgress p = read_progress(prefix, 1090.0);
  ASSERT_EQ(p.shards.size(), 2u);
  EXPECT_EQ(p.shards[0].shard, "0/2");
  EXPECT_EQ(p.shards[0].state, ShardProgress::State::kDone);
  EXPECT_EQ(p.shards[0].done, 6);
  EXPECT_EQ(p.shards[0].failures, 1);
  EXPECT_EQ(p.shards[1].state, ShardProgress::State::kRunning);
  EXPECT_EQ(p.shards[1].done, 3);
  EXPECT_EQ(p.shards[1].total, 6);
  EXPECT_EQ(p.shards[1].failures, 1);
  EXPECT_EQ(p.done, 9);
  EXPECT_EQ(p.total, 12);
  EXPECT_EQ(p.failures, 2);
  EXPECT_FALSE(p.merged);
  // Two trials in the 90 s since the first of the window: 1/45 trials/s, 3 left: 135 s.
  ASSERT_TRUE(p.rate && p.left);
  EXPECT_NEAR(*p.rate, 2.0 / 90.0, 1e-9);
  EXPECT_NEAR(*p.left, 135.0, 1e-6);
  // Stamps older than the window make no rate.
  const SweepProgress stale = read_progress(prefix, 1060.0 + kRateWindow + 1.0);
  EXPECT_FALSE(stale.rate);
  EXPECT_FALSE(stale.left);
}

TEST(Progress, AShardNotStartedIsUnknownAndAMergedSweepIsDone) {
  const auto dir = test::fresh_temp_dir("progress-merged");
  const std::string prefix = (dir / "t").string();
  const auto s0 = shard_specs(0, 3);
  SweepJournal(shard_prefix(prefix, 0, 3) + ".partial.jsonl",
               sweep_identity("table", shard_options(0, 3)), s0, false);
  SweepProgress p = read_progress(prefix, 0.0);
  ASSERT_EQ(p.shards.size(), 3u);
  EXPECT_EQ(p.shards[0].state, ShardProgress::State::kWaiting);
  EXPECT_EQ(p.shards[0].total, static_cast<int>(s0.size()));
  EXPECT_EQ(p.shards[2].total, -1);  // no file of it yet
  EXPECT_EQ(p.total, -1);
  EXPECT_FALSE(p.merged);

  // Every shard done and the whole sweep's results beside them: merged.
  std::vector<TrialOutcome> all;
  for (int i = 0; i < 3; ++i) {
    std::vector<TrialOutcome> done;
    for (const auto& s : shard_specs(i, 3)) done.push_back(outcome(s, true));
    save_sweep_results(shard_prefix(prefix, i, 3), "table", shard_options(i, 3), done,
                       sweep_record("table", shard_options(i, 3), ""));
    all.insert(all.end(), done.begin(), done.end());
  }
  std::filesystem::remove(shard_prefix(prefix, 0, 3) + ".partial.jsonl");
  p = read_progress(prefix, 0.0);
  EXPECT_FALSE(p.merged);  // the shards are done, the merge is not written
  EXPECT_EQ(p.done, 12);   // 1 object x 3 starts x 2 trials x 2 methods
  EXPECT_EQ(p.total, 12);
  save_sweep_results(prefix, "table", shard_options(0, 1), all,
                     sweep_record("table", shard_options(0, 1), ""));
  EXPECT_TRUE(read_progress(prefix, 0.0).merged);
  // The results of another sweep under the prefix are not its merge.
  SweepOptions other = shard_options(0, 1);
  other.seed = 2;
  save_sweep_results(prefix, "table", other, all, sweep_record("table", other, ""));
  EXPECT_FALSE(read_progress(prefix, 0.0).merged);
}

TEST(Progress, RefusesAPrefixWithNoSweepAndShardsOfTwoDivisions) {
  const auto dir = test::fresh_temp_dir("progress-bad");
  const std::string prefix = (dir / "x").string();
  EXPECT_THROW(read_progress(prefix, 0.0), InputError);
  SweepJournal(shard_prefix(prefix, 0, 2) + ".partial.jsonl",
               sweep_identity("table", shard_options(0, 2)), shard_specs(0, 2), false);
  SweepJournal(shard_prefix(prefix, 1, 3) + ".partial.jsonl",
               sweep_identity("table", shard_options(1, 3)), shard_specs(1, 3), false);
  try {
    read_progress(prefix, 0.0);
    FAIL() << "two divisions were read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("shards of 2 and 3"), std::string::npos) << e.what();
  }
}

TEST(Journal, KeepsTheStampsOfTheTrialsItTakesUpAndNamesTheOptionsThatDiffer) {
  const auto dir = test::fresh_temp_dir("journal-stamps");
  const std::string path = (dir / "j.partial.jsonl").string();
  const auto specs = shard_specs(0, 1);
  const nlohmann::json id = sweep_identity("table", shard_options(0, 1));
  {
    SweepJournal j(path, id, specs, false, [] { return 1234.5; });
    j.record(outcome(specs[0], true));
  }
  {
    SweepJournal j(path, id, specs, true, [] { return 2000.0; });
    EXPECT_EQ(j.resumed(), 1);
    j.record(outcome(specs[1], true));
  }
  std::ifstream in(path);
  std::vector<nlohmann::json> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(nlohmann::json::parse(l));
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0]["trials"], specs.size());
  EXPECT_DOUBLE_EQ(lines[1]["at"].get<double>(), 1234.5);  // kept through the resume
  EXPECT_DOUBLE_EQ(lines[2]["at"].get<double>(), 2000.0);
  SweepOptions other = shard_options(0, 1);
  other.seed = 9;
  try {
    SweepJournal(path, sweep_identity("table", other), specs, true);
    FAIL() << "another sweep's journal was taken up";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("other options (seed differ"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace pushbench
