// The experiment subcommands' shared parts: their options, the strategies they provision, the
// sweep runner that journals and writes PREFIX.json and PREFIX.md, and the common flags.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "app/cli.h"
#include "app/render_flags.h"
#include "engine/experiment/experiment.h"
#include "engine/experiment/sweep.h"

namespace pushbench::app {

/// The sweep's options and what only the command line has: where files go, threads, outputs.
struct ExperimentOptions : SweepOptions {
  int threads = 0;
  std::string strategies = "out/strategies";
  std::string out;
  std::vector<std::string> inputs;  // merge
  std::vector<std::string> obstacle_methods = {"dipole", "learned", "planned"};
  bool resume = false;
  std::vector<double> scales = {0.8, 1.25};  // transfer
  int deliveries = 120;                      // transfer
  int placement_trials = 100;                // placement: trials per object
  RenderFlags render;
};

/// Writes a result file atomically, creating its directory.
void write_file(const std::string& path, const std::string& text);

/// The strategies a sweep's methods need, collected (or loaded) into the context: the random
/// ones as DIR/NAME<suffix>.csv unless every method is "active", the active ones as
/// DIR/NAME-active<suffix>.csv where a method is "active" (collect --active).
ExperimentContext make_context(const ExperimentOptions& o, bool evaluate, const std::string& suffix,
                               int samples, const std::vector<std::string>& methods = {"learned"});

/// Tracks and per-trial videos, as the flags ask.
void add_outputs(ExperimentContext& ctx, const ExperimentOptions& o);

/// PREFIX.json and PREFIX.md: the trials, and their table under a comment naming the command
/// (and `appendix` after it).
void write_sweep_files(const std::string& prefix, const std::string& kind, const SweepOptions& o,
                       const std::vector<TrialOutcome>& trials, const std::string& command,
                       const SweepRecord& record);

/// Runs `specs` beside a journal (resumable) and writes the sweep's files; the table and
/// learning sweeps list the strategies they used after their table.
void run_sweep(const std::string& kind, const ExperimentOptions& o, const ExperimentContext& ctx,
               const std::vector<TrialSpec>& specs);

/// The context of a sweep over the scene's starts (table, headings), its options checked.
ExperimentContext starts_context(const ExperimentOptions& o,
                                 const std::vector<std::string>& methods = {"learned"});

/// The flags every experiment subcommand has.
void common_options(CLI::App* c, ExperimentOptions& o);

/// The experiment subcommands, one per file; they share one options object.
using SharedOptions = std::shared_ptr<ExperimentOptions>;
void register_table(CLI::App* e, const SharedOptions& o, Action& action);
void register_headings(CLI::App* e, const SharedOptions& o, Action& action);
void register_placement(CLI::App* e, const SharedOptions& o, Action& action);
void register_obstacles(CLI::App* e, const SharedOptions& o, Action& action);
void register_learning(CLI::App* e, const SharedOptions& o, Action& action);
void register_transfer(CLI::App* e, const SharedOptions& o, Action& action);
void register_merge(CLI::App* e, const SharedOptions& o, Action& action);

}  // namespace pushbench::app
