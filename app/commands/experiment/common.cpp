#include "app/commands/experiment/common.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "app/jobs.h"
#include "engine/api/params.h"
#include "engine/core/atomic_file.h"
#include "engine/experiment/pool.h"
#include "engine/experiment/progress.h"
#include "engine/experiment/provision.h"
#include "engine/experiment/results.h"
#include "engine/report/sweeps.h"
#include "engine/scene/assets.h"

namespace fs = std::filesystem;

namespace pushbench::app {

double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

void write_file(const std::string& path, const std::string& text) {
  make_parent_directories(path);
  write_file_atomically(path, text);
}

namespace {

int threads_of(const ExperimentOptions& o) {
  if (o.threads < 0) throw InputError("--threads: must be >= 0 (0 = all cores)");
  return worker_count(o.threads);
}

}  // namespace

ExperimentContext make_context(const ExperimentOptions& o, bool evaluate, const std::string& suffix,
                               int samples, const std::vector<std::string>& methods) {
  check_slurm_flags(o);
  ExperimentContext ctx;
  if (const std::string p = options_problem({o.k, o.kernel_width, o.offset}, "--"); !p.empty())
    throw InputError(p);
  if (const std::string p = range_problem(param::kSamples, samples, "--"); !p.empty())
    throw InputError(p);
  // Every sweep's goals: the position (and with a heading the heading, or the coverage).
  ctx.tolerance = parse_tolerance({o.tolerance, o.goal_coverage}, true);
  ctx.options.k = o.k;
  ctx.options.kw = o.kernel_width;
  ctx.options.offset = o.offset;
  ctx.scene = load_scene(resolve_asset(o.scene, "scenes"));
  ctx.threads = threads_of(o);
  for (const auto& n : o.objects) ctx.objects[n] = load_object(resolve_asset(n, "objects"));
  const bool random = std::any_of(methods.begin(), methods.end(),
                                  [](const std::string& m) { return m != "active"; });
  const bool active = std::find(methods.begin(), methods.end(), "active") != methods.end();
  std::vector<StrategyNeed> needs;
  for (const auto& n : o.objects)
    for (const bool a : {false, true})
      if (a ? active : random) {
        const ObjectDef& obj = ctx.objects.at(n);
        needs.push_back({n, a,
                         o.strategies + "/" + obj.name + (a ? "-active" : "") + suffix + ".csv",
                         a && o.active_samples > 0 && evaluate ? o.active_samples : samples});
      }
  ctx.wall_clock = wall_seconds;
  if (o.slurm > 0) {
    // Submitting: the collection job provisions them; the trials are only counted here.
    for (const StrategyNeed& n : needs)
      ctx.strategies[strategy_key(n.object, n.active ? "active" : "learned")] = {};
    return ctx;
  }
  std::error_code ec;
  fs::create_directories(o.strategies, ec);
  if (ec) throw InputError(o.strategies + ": cannot create directory: " + ec.message());
  provision_strategies(ctx, needs, evaluate, o.seed);
  return ctx;
}

void add_outputs(ExperimentContext& ctx, const ExperimentOptions& o) {
  ctx.record_tracks = o.tracks;
  ctx.observer = trial_recorders(o.render);
  check_tracker(o.tracker);
  if (o.tracker != "truth") {
    const std::string tracker = o.tracker;
    ctx.make_rig = [tracker](const SceneDef& s, const ObjectDef& obj, const StartPose& st,
                             uint64_t seed) { return make_rig(tracker, s, obj, st, seed); };
  }
}

namespace {

std::function<void(int, int, const TrialOutcome&)> progress_printer() {
  auto t0 =
      std::make_shared<std::chrono::steady_clock::time_point>(std::chrono::steady_clock::now());
  return [t0](int done, int total, const TrialOutcome& t) {
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - *t0).count();
    std::fprintf(stderr, "trial %d/%d  %s %s %s #%d: %s in %.0f s (wall %.0f s)\n", done, total,
                 t.spec.object.c_str(), t.spec.start.c_str(), t.spec.method.c_str(), t.spec.trial,
                 outcome_name(t.result.outcome), t.result.time, wall);
  };
}

}  // namespace

void write_sweep_files(const std::string& prefix, const std::string& kind, const SweepOptions& o,
                       const std::vector<TrialOutcome>& trials, const std::string& command,
                       const SweepRecord& record) {
  save_sweep_results(prefix, kind, o, trials, record);
  const std::string& appendix = record.appendix;
  const std::string md = "<!-- " + command + " -->\n" +
                         (kind == "table"       ? table_markdown(trials)
                          : kind == "obstacles" ? obstacles_markdown(trials)
                          : kind == "headings"  ? headings_markdown(trials)
                          : kind == "placement" ? placement_markdown(trials, o.coverage)
                                                : learning_markdown(trials)) +
                         appendix;
  write_file(prefix + ".md", md);
  std::printf("%s", md.c_str());
  std::printf("wrote %s.json (%zu trials) and %s.md\n", prefix.c_str(), trials.size(),
              prefix.c_str());
}

std::string sweep_prefix(const std::string& kind, const ExperimentOptions& o) {
  if (!o.out.empty()) return o.out;
  const Shard shard = parse_shard(o.shard);
  return shard.count == 1 ? "out/" + kind : shard_prefix("out/" + kind, shard.index, shard.count);
}

void run_sweep(const std::string& kind, const ExperimentOptions& o, const ExperimentContext& ctx,
               const std::vector<TrialSpec>& specs) {
  if (o.collect_only) {
    std::printf("the strategies of the sweep are in %s (%zu); its %zu trials did not run\n",
                o.strategies.c_str(), ctx.strategies.size(), specs.size());
    return;
  }
  if (o.slurm > 0) {
    submit_slurm(kind, o, specs);
    return;
  }
  const std::string prefix = sweep_prefix(kind, o);
  run_journaled(
      kind, o, prefix, o.resume, ctx, specs,
      [&](const std::vector<TrialOutcome>& trials) {
        const std::string appendix = kind == "table" || kind == "learning" || kind == "placement"
                                         ? strategies_markdown(ctx.strategies, o.objects)
                                         : "";
        write_sweep_files(prefix, kind, o, trials, sweep_command(kind, o),
                          sweep_record(kind, o, appendix));
      },
      progress_printer());
}

ExperimentContext starts_context(const ExperimentOptions& o,
                                 const std::vector<std::string>& methods) {
  if (o.trials < 1) throw InputError("--trials: must be at least 1");
  parse_shard(o.shard);
  if (const std::string p = range_problem(param::kActiveSamples, o.active_samples, "--");
      !p.empty())
    throw InputError(p);
  spdlog::info("seed {}", o.seed);
  ExperimentContext ctx = make_context(o, true, "", o.samples, methods);
  add_outputs(ctx, o);
  for (const auto& s : o.starts) ctx.scene.start_named(s);  // fail early on an unknown start
  return ctx;
}

void common_options(CLI::App* c, ExperimentOptions& o) {
  add_scene_option(c, o.scene);
  c->add_option("--objects", o.objects, "Objects (asset names)")
      ->delimiter(',')
      ->capture_default_str();
  add_seed_option(c, o.seed, "Base seed; each trial derives its own");
  c->add_option("--threads", o.threads, "Worker threads (0 = all cores)")->capture_default_str();
  c->add_option("--shard", o.shard, "Run only trials with index % n == i, as i/n")
      ->capture_default_str();
  c->add_option("--strategies", o.strategies,
                "Directory of strategies (reused if valid, else collected)")
      ->capture_default_str();
  c->add_option("--out", o.out, "Output prefix: writes PREFIX.json and PREFIX.md");
  add_regression_options(c, o.k, o.kernel_width, o.offset);
  c->add_option(
      "--tolerance", o.tolerance,
      "How near counts as there: POS_M,ANGLE_DEG, the marker's distance (m) and, for goals "
      "with a heading, the heading (degrees); default 0.022,10 (the paper's rule)");
  c->add_flag("--tracks", o.tracks,
              "Keep each trial's robot and object tracks in the JSON (for figure trajectories)");
  c->add_flag("--resume", o.resume,
              "Continue an interrupted sweep from PREFIX.partial.jsonl, running only the trials "
              "it lacks (the same options are required)");
  c->add_option("--slurm", o.slurm,
                "Submit the sweep to Slurm as N array tasks (task i runs --shard i/N --resume "
                "into PREFIX.shard-I-of-N), after a job that collects its strategies once and "
                "before a merge into PREFIX; prints the job ids (see experiment status)");
  c->add_flag("--slurm-dry-run", o.slurm_dry_run,
              "With --slurm: print the job scripts and the sbatch commands, submit nothing");
  c->add_option("--slurm-args", o.slurm_args,
                "With --slurm: sbatch's flags for every job, e.g. \"--partition=short "
                "--account=lab --time=2:00:00 --mem=4G\"");
  c->add_flag("--collect-only", o.collect_only,
              "Collect (or check) the strategies the sweep needs, then stop (the Slurm "
              "collection job)");
  c->add_option("--tracker", o.tracker,
                "truth | camera (AprilTag on simulated ceiling-camera frames)")
      ->capture_default_str();
  add_render_flags(c, o.render, true);
}

}  // namespace pushbench::app
