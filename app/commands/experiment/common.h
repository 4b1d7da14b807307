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
  std::string goals;  // obstacles: "random:N" (empty: the scenes' goals); placement: anywhere, edge
  bool trials_given = false;  // obstacles: --trials was on the command line
  bool resume = false;
  std::vector<double> scales = {0.8, 1.25};  // transfer
  int deliveries = 120;                      // transfer
  int placement_trials = 100;                // placement: trials per object
  RenderFlags render;
  // Spread over a Slurm cluster: as many array tasks (0: run here), the scripts printed
  // instead of submitted, sbatch's own flags for every job (partition, account, time, memory).
  int slurm = 0;
  bool slurm_dry_run = false;
  std::string slurm_args;
  bool collect_only = false;      // collect (or check) the strategies, then stop
  std::vector<std::string> argv;  // the command line, handed on to the Slurm tasks
  bool watch = false;             // status: until the results are written
  double watch_interval = 2.0;    // status --watch: between reads (s)
};

/// The prefix of a sweep's files: --out, else out/KIND (a shard's: out/KIND.shard-I-of-N).
std::string sweep_prefix(const std::string& kind, const ExperimentOptions& o);

/// Submits the sweep (its whole `specs`) to Slurm as o.slurm array tasks after a collection job
/// and before a merge job, or with o.slurm_dry_run prints their scripts; app/commands/
/// experiment/slurm.cpp.
void submit_slurm(const std::string& kind, const ExperimentOptions& o,
                  const std::vector<TrialSpec>& specs);
/// What a program that was run wrote, and how it ended.
struct ProgramOutput {
  int status = -1;  // the exit status (128 + signal); -1: it did not start
  std::string out, err;
};
/// Runs `argv` (found on PATH) without a shell and collects what it writes (sbatch, scancel,
/// squeue).
ProgramOutput run_program(const std::vector<std::string>& argv);

/// Refuses --slurm's flags where they do not go together (before anything is loaded).
void check_slurm_flags(const ExperimentOptions& o);

/// Wall time, s since the epoch: what a journal stamps its trials with and the progress view
/// reads them against.
double wall_seconds();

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
/// learning sweeps list the strategies they used after their table. With --collect-only it
/// stops once the strategies are there; with --slurm it submits the sweep instead.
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
void register_status(CLI::App* e, const SharedOptions& o, Action& action);

}  // namespace pushbench::app
