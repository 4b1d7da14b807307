// A sweep as a run: the options that make its trials what they are, the command that makes it,
// and its run beside a journal, so that an interrupted sweep is resumed where it stopped.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "engine/experiment/experiment.h"

namespace pushbench {

/// The paper's six objects, in its order.
const std::vector<std::string>& paper_objects();

/// What a sweep is made of. Each kind (table, learning, headings, obstacles, transfer) reads the
/// fields it needs.
struct SweepOptions {
  std::string scene = "fig10";  // the table's scene; obstacles: where strategies are collected
  std::vector<std::string> objects = paper_objects();
  std::vector<std::string> starts = {"A", "B", "C", "D", "E", "F"};
  std::vector<int> counts = {25, 50, 100, 200, 400};  // learning: sample counts
  int trials = 10;                                    // per cell
  int queries = 10;                                   // learning: goal queries per count
  int samples = 400;       // initial samples when a strategy must be collected
  int active_samples = 0;  // initial samples of an active strategy; 0 = `samples`
  std::vector<std::string> collections = {"random"};  // learning, transfer: random and/or active
  std::string perturb;  // the objects changed after their strategies were learned
  uint64_t seed = 1;
  std::string shard = "0/1";
  std::vector<std::string> methods = {"dipole", "learned"};
  std::vector<std::string> scenes = {"corridor", "l-turn", "clutter", "narrow"};  // obstacles
  // Simulated time per obstacle trial (s); none: each trial's from its way (way_time_limit).
  std::optional<double> obstacle_time_limit;
  // obstacles: goals drawn over the table instead of the scene's, this many per scene, object
  // and start (one trial each, every other with a heading); 0: the scene's goal, `trials` times.
  int random_goals = 0;
  int k = 5;                      // regression neighbours
  double kernel_width = 0.018;    // Kw (m)
  double offset = 0.0;            // |s| of the query (m); 0 = the 90th percentile of |s|
  bool tracks = false;            // keep each trial's tracks
  std::string tracker = "truth";  // truth | camera
  // How near counts as there, as the flags give it: --tolerance "POS_M,ANGLE_DEG" (empty: the
  // paper's 0.022,10) for every sweep's goals; headings: --coverage for the goals with a heading.
  std::string tolerance;
  std::optional<double> goal_coverage;  // in (0, 1]
  // placement: success at this coverage, within this simulated time (s)
  double coverage = 0.95;
  double placement_time_limit = 600.0;
  // placement: goals in the band along the table's edge (edge_goal_pose) instead of anywhere
  bool edge_goals = false;
};

/// What makes a sweep's trials what they are, as JSON: its options and a hash of the scene and
/// object files it reads (an edited scene makes other trials). A journal is resumed only under
/// the same.
nlohmann::json sweep_identity(const std::string& kind, const SweepOptions& o);

/// The command line that makes this sweep (the first line of its Markdown).
std::string sweep_command(const std::string& kind, const SweepOptions& o);

/// What a results file keeps of its sweep so that the merge of its shards writes the bytes of
/// the whole run: the identity without the shard, the whole run's command line, and the text
/// after its table.
struct SweepRecord {
  nlohmann::json identity;
  std::string command;
  std::string appendix;
};
/// The record of this sweep as one process running all of it would write it.
SweepRecord sweep_record(const std::string& kind, const SweepOptions& o,
                         const std::string& appendix);

/// The results file PREFIX.json: kind, scene, seed, shard, the sweep's record, every trial (and
/// the scenes of an obstacle sweep); written atomically, its directory made.
void save_sweep_results(const std::string& prefix, const std::string& kind, const SweepOptions& o,
                        const std::vector<TrialOutcome>& trials, const SweepRecord& record);

/// The trials of PREFIX.json when it holds this very sweep, all `trials` of it (the same kind,
/// identity and shard): a task that finished and is started again has nothing to do. None when
/// there is no such file or it holds anything else.
std::optional<std::vector<TrialOutcome>> finished_results(const std::string& kind,
                                                          const SweepOptions& o,
                                                          const std::string& prefix, size_t trials);

/// Runs `specs` with a journal beside the results (PREFIX.partial.jsonl): each trial is synced
/// to it as it finishes, and with `resume` the trials an earlier run of the same sweep finished
/// are taken from it. Then `save(all)` writes the results, the journal is removed, and the
/// trials are returned in spec order. `on_trial(done, total, trial)` follows the progress.
std::vector<TrialOutcome> run_journaled(
    const std::string& kind, const SweepOptions& o, const std::string& prefix, bool resume,
    const ExperimentContext& ctx, const std::vector<TrialSpec>& specs,
    const std::function<void(const std::vector<TrialOutcome>&)>& save,
    const std::function<void(int, int, const TrialOutcome&)>& on_trial = nullptr);

}  // namespace pushbench
