// pushbench experiment table|learning|headings|obstacles|transfer|merge: the sweeps, as JSON
// and Markdown.

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <set>

#include "app/cli.h"
#include "app/jobs.h"
#include "app/render_flags.h"
#include "engine/api/params.h"
#include "engine/core/atomic_file.h"
#include "engine/core/stats.h"
#include "engine/experiment/pool.h"
#include "engine/experiment/provision.h"
#include "engine/experiment/results.h"
#include "engine/experiment/sweep.h"
#include "engine/plan/planner.h"
#include "engine/report/sweeps.h"
#include "engine/scene/assets.h"
#include "engine/scene/random_object.h"
#include "engine/sim/perturb.h"
#include "engine/strategy/strategy.h"

namespace fs = std::filesystem;

namespace pushbench::app {

namespace {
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
  RenderFlags render;
};

/// Writes a result file atomically, creating its directory.
void write_file(const std::string& path, const std::string& text) {
  make_parent_directories(path);
  write_file_atomically(path, text);
}

int threads_of(const ExperimentOptions& o) {
  if (o.threads < 0) throw InputError("--threads: must be >= 0 (0 = all cores)");
  return worker_count(o.threads);
}

/// The strategies a sweep's methods need, collected (or loaded) into the context: the random
/// ones as DIR/NAME<suffix>.csv unless every method is "active", the active ones as
/// DIR/NAME-active<suffix>.csv where a method is "active" (collect --active).
ExperimentContext make_context(const ExperimentOptions& o, bool evaluate, const std::string& suffix,
                               int samples, const std::vector<std::string>& methods = {"learned"}) {
  ExperimentContext ctx;
  if (const std::string p = options_problem({o.k, o.kernel_width, o.offset}, "--"); !p.empty())
    throw InputError(p);
  if (const std::string p = range_problem(param::kSamples, samples, "--"); !p.empty())
    throw InputError(p);
  ctx.options.k = o.k;
  ctx.options.kw = o.kernel_width;
  ctx.options.offset = o.offset;
  ctx.scene = load_scene(resolve_asset(o.scene, "scenes"));
  ctx.threads = threads_of(o);
  std::error_code ec;
  fs::create_directories(o.strategies, ec);
  if (ec) throw InputError(o.strategies + ": cannot create directory: " + ec.message());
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
  provision_strategies(ctx, needs, evaluate, o.seed);
  return ctx;
}

/// Tracks and per-trial videos, as the flags ask.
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

/// PREFIX.json and PREFIX.md: the trials, and their table under a comment naming the command
/// (and `appendix` after it).
void write_sweep_files(const std::string& prefix, const std::string& kind, const SweepOptions& o,
                       const std::vector<TrialOutcome>& trials, const std::string& command,
                       const std::string& appendix = "") {
  save_sweep_results(prefix, kind, o, trials);
  const std::string md = "<!-- " + command + " -->\n" +
                         (kind == "table"       ? table_markdown(trials)
                          : kind == "obstacles" ? obstacles_markdown(trials)
                          : kind == "headings"  ? headings_markdown(trials)
                                                : learning_markdown(trials)) +
                         appendix;
  write_file(prefix + ".md", md);
  std::printf("%s", md.c_str());
  std::printf("wrote %s.json (%zu trials) and %s.md\n", prefix.c_str(), trials.size(),
              prefix.c_str());
}

/// Runs `specs` beside a journal (resumable) and writes the sweep's files; the table and
/// learning sweeps list the strategies they used after their table.
void run_sweep(const std::string& kind, const ExperimentOptions& o, const ExperimentContext& ctx,
               const std::vector<TrialSpec>& specs) {
  const std::string prefix = o.out.empty() ? "out/" + kind : o.out;
  run_journaled(
      kind, o, prefix, o.resume, ctx, specs,
      [&](const std::vector<TrialOutcome>& trials) {
        write_sweep_files(prefix, kind, o, trials, sweep_command(kind, o),
                          kind == "table" || kind == "learning"
                              ? strategies_markdown(ctx.strategies, o.objects)
                              : "");
      },
      progress_printer());
}

/// The context of a sweep over the scene's starts (table, headings), its options checked.
ExperimentContext starts_context(const ExperimentOptions& o,
                                 const std::vector<std::string>& methods = {"learned"}) {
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

int run_table(const ExperimentOptions& o) {
  for (const auto& m : o.methods)
    if (m != "learned" && m != "dipole" && m != "active")
      throw InputError("--methods: 'learned', 'active' or 'dipole', got '" + m + "'");
  if (o.methods.empty()) throw InputError("--methods: give at least one");
  if (!o.perturb.empty()) {  // bad input fails before any strategy is collected
    const Perturbation p = parse_perturbation(o.perturb);
    for (const auto& n : o.objects)
      perturbed_object(load_object(resolve_asset(n, "objects")), p, o.seed);
  }
  ExperimentContext ctx = starts_context(o, o.methods);
  // Strategies were learned on the objects as they are; the trials run on the changed ones.
  for (auto& [name, object] : ctx.objects) apply_perturbation(object, o.perturb, o.seed);
  const Shard shard = parse_shard(o.shard);
  // In the order dipole, learned, active whatever the flag's order, so that a trial's index
  // (its shard) does not depend on how the flag was written.
  std::vector<std::string> methods;
  for (const char* m : {"dipole", "learned", "active"})
    if (std::find(o.methods.begin(), o.methods.end(), m) != o.methods.end()) methods.push_back(m);
  const auto specs =
      table_specs(o.objects, o.starts, o.trials, ctx.scene.goal, o.seed, shard, methods);
  run_sweep("table", o, ctx, specs);
  return kOk;
}

int run_obstacles(const ExperimentOptions& o) {
  if (o.trials < 1) throw InputError("--trials: must be at least 1");
  if (o.scenes.empty()) throw InputError("--scenes: give at least one scene");
  const Shard shard = parse_shard(o.shard);
  for (const auto& m : o.methods)
    if (m != "learned" && m != "dipole" && m != "planned")
      throw InputError("--methods: 'planned', 'learned' or 'dipole', got '" + m + "'");
  spdlog::info("seed {}", o.seed);
  // The scenes first, so that a goal with no room fails before any strategy is collected.
  std::map<std::string, SceneDef> scenes;
  for (const auto& name : o.scenes) {
    SceneDef sc = load_scene(resolve_asset(name, "scenes"));
    for (const auto& st : o.starts) sc.start_named(st);  // fail early on an unknown start
    // A goal where an object has no room is bad input, not a table of no_path.
    for (const auto& oname : o.objects) {
      const ObjectDef obj = load_object(resolve_asset(oname, "objects"));
      for (const auto& st : o.starts)
        if (const std::string why =
                fit_problem(sc, obj, sc.start_named(st), sc.goal, kPlanClearance);
            !why.empty())
          throw InputError(why);
    }
    scenes[name] = std::move(sc);
  }
  if (const std::string p = range_problem(param::kTimeLimit, o.obstacle_time_limit, "--");
      !p.empty())
    throw InputError(p);
  // Strategies come from the collection scene (an empty table, as in the paper); the trials run
  // on the obstacle scenes.
  ExperimentContext ctx = make_context(o, true, "", o.samples);
  add_outputs(ctx, o);
  ctx.plan_seed = static_cast<uint32_t>(o.seed);
  ctx.options.time_limit = o.obstacle_time_limit;
  ctx.scenes = std::move(scenes);
  const auto specs =
      obstacle_specs(ctx.scenes, o.scenes, o.objects, o.starts, o.trials, o.methods, o.seed, shard);
  // The planner's wall time per query: this machine's speed, so beside the results, not in them.
  std::mutex mu;
  std::map<std::string, std::vector<double>> plan_ms;  // by scene
  ctx.planner = [&](const TrialSpec& t, const PlanRequest& r) {
    const auto t0 = std::chrono::steady_clock::now();
    PlanResult p = plan_object_path(r);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::lock_guard<std::mutex> lock(mu);
    plan_ms[t.scene].push_back(ms);
    return p;
  };
  run_sweep("obstacles", o, ctx, specs);
  for (const auto& [scene, ms] : plan_ms)
    std::printf("planning %s: %zu queries, wall time p50 %.1f / p95 %.1f / max %.1f ms\n",
                scene.c_str(), ms.size(), quantile(ms, 0.5), quantile(ms, 0.95), quantile(ms, 1.0));
  return kOk;
}

int run_headings(const ExperimentOptions& o) {
  ExperimentContext ctx = starts_context(o);
  const Shard shard = parse_shard(o.shard);
  run_sweep("headings", o, ctx,
            heading_specs(o.objects, o.starts, o.trials, ctx.scene.goal, o.seed, shard));
  return kOk;
}

int run_learning(const ExperimentOptions& o) {
  if (o.queries < 1) throw InputError("--queries: must be at least 1");
  if (o.counts.empty()) throw InputError("--counts: give at least one sample count");
  for (int c : o.counts)
    if (c < 1) throw InputError("--counts: every count must be at least 1");
  const Shard shard = parse_shard(o.shard);
  spdlog::info("seed {}", o.seed);
  std::vector<std::string> methods;  // the collections, as the trials' methods
  for (const auto& c : o.collections) {
    if (c != "random" && c != "active")
      throw InputError("--collections: 'random' or 'active', got '" + c + "'");
    const std::string m = c == "random" ? "learned" : "active";
    if (std::find(methods.begin(), methods.end(), m) == methods.end()) methods.push_back(m);
  }
  if (methods.empty()) throw InputError("--collections: give at least one");
  const int max_count = *std::max_element(o.counts.begin(), o.counts.end());
  ExperimentContext ctx = make_context(o, false, "-initial", max_count, methods);
  add_outputs(ctx, o);
  const auto specs =
      learning_specs(ctx.scene, o.objects, o.counts, o.queries, o.seed, shard, methods);
  run_sweep("learning", o, ctx, specs);
  return kOk;
}

int run_transfer_cmd(const ExperimentOptions& o) {
  if (o.out.empty()) throw InputError("--out: required");
  if (o.deliveries < 20 || o.deliveries > 10000)
    throw InputError("--deliveries: must be in [20, 10000]");
  if (o.objects.size() < 2 && o.perturb.empty())
    throw InputError("--objects: give at least two (a shape's neighbour)");
  const std::optional<Perturbation> perturb =
      o.perturb.empty() ? std::nullopt : std::optional(parse_perturbation(o.perturb));
  if (o.collections.size() != 1 || (o.collections[0] != "random" && o.collections[0] != "active"))
    throw InputError("--collections: 'random' or 'active' (one of them) for transfer");
  const std::string method = o.collections[0] == "active" ? "active" : "learned";
  if (const std::string p = range_problem(param::kActiveSamples, o.active_samples, "--");
      !p.empty())
    throw InputError(p);
  spdlog::info("seed {}", o.seed);
  ExperimentContext ctx = make_context(o, true, "", o.samples, {method});
  for (const auto& s : o.starts) ctx.scene.start_named(s);  // fail early on an unknown start
  // Each source's strategy on its scaled copies and on the next object of the list; with
  // --perturb, on the same object changed after learning, only.
  std::vector<std::pair<std::string, std::string>> pairs;  // (target, source)
  for (size_t i = 0; i < o.objects.size() && perturb; ++i) {
    ObjectDef changed = ctx.objects.at(o.objects[i]);
    apply_perturbation(changed, o.perturb, o.seed);
    changed.name += "-perturbed";
    ctx.objects[changed.name] = changed;
    pairs.push_back({changed.name, strategy_key(o.objects[i], method)});
  }
  for (size_t i = 0; i < o.objects.size() && !perturb; ++i) {
    const std::string& src = o.objects[i];
    for (double k : o.scales) {
      const ObjectDef copy = scaled_object(ctx.objects.at(src), k);
      ctx.objects[copy.name] = copy;
      pairs.push_back({copy.name, strategy_key(src, method)});
    }
    pairs.push_back({o.objects[(i + 1) % o.objects.size()], strategy_key(src, method)});
  }
  std::vector<TransferPair> work;
  for (const auto& [target, source] : pairs) {
    // A start where the copy would lie on the robot is left out for that copy (logged).
    std::vector<std::string> starts;
    for (const auto& s : o.starts) {
      const std::string why =
          start_problem(ctx.scene, ctx.objects.at(target), ctx.scene.start_named(s));
      if (why.empty())
        starts.push_back(s);
      else
        spdlog::warn("{}: start {} left out: {}", target, s, why);
    }
    if (starts.empty()) throw InputError(target + ": no start of the scene fits it");
    work.push_back({target, source, starts});
  }
  const std::vector<TransferOutcome> results =
      run_transfers(ctx, work, o.deliveries, o.seed, [&](int done, const TransferOutcome& r) {
        int f = 0, a = 0;
        for (const auto& t : r.frozen) f += t.result.success();
        for (const auto& t : r.adapting) a += t.result.success();
        std::printf("pair %d/%zu  %s with the strategy of %s: frozen %d/%d, adapting %d/%d\n", done,
                    work.size(), r.target.c_str(), r.source.c_str(), f, o.deliveries, a,
                    o.deliveries);
        std::fflush(stdout);
      });
  nlohmann::json j{{"kind", "transfer"},
                   {"scene", o.scene},
                   {"seed", o.seed},
                   {"deliveries", o.deliveries},
                   {"pairs", nlohmann::json::array()}};
  auto outcomes = [](const std::vector<TrialOutcome>& v) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& t : v)
      a.push_back({{"start", t.spec.start},
                   {"trial", t.spec.trial},
                   {"outcome", outcome_name(t.result.outcome)},
                   {"time", t.result.time}});
    return a;
  };
  for (const auto& r : results)
    j["pairs"].push_back({{"target", r.target},
                          {"source", r.source},
                          {"samples_before", r.samples_before},
                          {"samples_after", r.samples_after},
                          {"to_95", r.to_95},
                          {"frozen", outcomes(r.frozen)},
                          {"adapting", outcomes(r.adapting)}});
  if (perturb) j["perturb"] = o.perturb;
  const std::string md = "<!-- pushbench experiment transfer --scene " + o.scene + " --seed " +
                         std::to_string(o.seed) +
                         (perturb ? " --perturb " + o.perturb : std::string()) + " -->\n" +
                         transfer_markdown(results);
  write_file(o.out + ".json", j.dump(1) + "\n");
  write_file(o.out + ".md", md);
  std::printf("%s", md.c_str());
  std::printf("wrote %s.json (%zu pairs) and %s.md\n", o.out.c_str(), results.size(),
              o.out.c_str());
  return kOk;
}

int run_merge(const ExperimentOptions& o) {
  if (o.out.empty()) throw InputError("--out: required for merge");
  std::string kind;
  std::vector<TrialOutcome> all;
  std::set<std::tuple<std::string, std::string, std::string, std::string, int, int>> seen;
  ExperimentOptions meta = o;
  for (const auto& f : o.inputs) {
    const ResultsFile r = load_results(f);
    if (!kind.empty() && r.kind != kind)
      throw InputError(f + ": kind '" + r.kind + "' differs from '" + kind + "'");
    kind = r.kind;
    meta.scene = r.scene;
    meta.seed = r.meta.value("seed", meta.seed);
    if (r.meta.contains("scenes")) meta.scenes = r.meta["scenes"].get<std::vector<std::string>>();
    for (const TrialOutcome& t : r.trials)
      if (seen.insert({t.spec.scene, t.spec.object, t.spec.start, t.spec.method, t.spec.trial,
                       t.spec.samples})
              .second)
        all.push_back(t);
  }
  std::sort(all.begin(), all.end(), [](const TrialOutcome& a, const TrialOutcome& b) {
    return std::tie(a.spec.scene, a.spec.object, a.spec.samples, a.spec.start, a.spec.trial,
                    a.spec.method) < std::tie(b.spec.scene, b.spec.object, b.spec.samples,
                                              b.spec.start, b.spec.trial, b.spec.method);
  });
  meta.shard = "merged";
  write_sweep_files(o.out, kind, meta, all,
                    "pushbench experiment merge of " + std::to_string(o.inputs.size()) + " files");
  return kOk;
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
  c->add_flag("--tracks", o.tracks,
              "Keep each trial's robot and object tracks in the JSON (for figure trajectories)");
  c->add_flag("--resume", o.resume,
              "Continue an interrupted sweep from PREFIX.partial.jsonl, running only the trials "
              "it lacks (the same options are required)");
  c->add_option("--tracker", o.tracker,
                "truth | camera (AprilTag on simulated ceiling-camera frames)")
      ->capture_default_str();
  add_render_flags(c, o.render, true);
}

}  // namespace

void register_experiment(CLI::App& app, Action& action) {
  auto o = std::make_shared<ExperimentOptions>();
  CLI::App* e = app.add_subcommand(
      "experiment",
      "The paper's experiments: table (Fig. 11), learning (Fig. 9); headings; obstacles; merge.");
  e->require_subcommand(1);
  CLI::App* t =
      e->add_subcommand("table", "Fig. 11: every object x starts x trials, learned vs dipole.");
  common_options(t, *o);
  t->add_option("--starts", o->starts, "Named starts of the scene")
      ->delimiter(',')
      ->capture_default_str();
  t->add_option("--trials", o->trials, "Trials per cell")->capture_default_str();
  t->add_option("--methods", o->methods,
                "Methods to run: dipole, learned (a strategy collected at random, as in the "
                "paper), active (one collected with collect --active)")
      ->delimiter(',')
      ->capture_default_str();
  t->add_option("--samples", o->samples, "Initial samples when a strategy must be collected")
      ->capture_default_str();
  t->add_option("--active-samples", o->active_samples,
                "Initial samples of the active strategies (0 = --samples)")
      ->capture_default_str();
  add_perturb_option(
      t, o->perturb,
      "Deliver objects changed after their strategies were learned, e.g. ground=0.7, "
      "contact=2, com=0.02 (see deliver --help)");
  t->callback([o, &action] { action = [o] { return run_table(*o); }; });
  CLI::App* h = e->add_subcommand(
      "headings",
      "Goals with an orientation: every object x starts x trials, the learned method to the goal's "
      "position only against the same to the goal with a heading (0, 90, 180, 270 degrees in "
      "turn; success within 2.2 cm and 10 degrees).");
  common_options(h, *o);
  h->add_option("--starts", o->starts, "Named starts of the scene")
      ->delimiter(',')
      ->capture_default_str();
  h->add_option("--trials", o->trials, "Trials per cell")->capture_default_str();
  h->add_option("--samples", o->samples, "Initial samples when a strategy must be collected")
      ->capture_default_str();
  h->callback([o, &action] { action = [o] { return run_headings(*o); }; });
  CLI::App* ob = e->add_subcommand(
      "obstacles",
      "Among obstacles: scenes x objects x starts x trials, planned vs learned straight to the "
      "goal vs dipole (strategies collected on --collect-scene).");
  common_options(ob, *o);
  ob->remove_option(ob->get_option("--scene"));
  ob->add_option("--collect-scene", o->scene,
                 "Scene the strategies are collected on (an empty table, as in the paper)")
      ->capture_default_str();
  ob->add_option("--scenes", o->scenes, "Obstacle scenes")->delimiter(',')->capture_default_str();
  ob->add_option("--starts", o->starts, "Named starts of the scenes")
      ->delimiter(',')
      ->capture_default_str();
  ob->add_option("--trials", o->trials, "Trials per cell")->capture_default_str();
  ob->add_option("--methods", o->obstacle_methods, "planned | learned (straight) | dipole")
      ->delimiter(',')
      ->capture_default_str();
  ob->add_option("--samples", o->samples, "Initial samples when a strategy must be collected")
      ->capture_default_str();
  ob->add_option("--time-limit", o->obstacle_time_limit, "Simulated time per trial (s)")
      ->capture_default_str();
  ob->callback([o, &action] {
    action = [o] {
      ExperimentOptions x = *o;
      x.methods = x.obstacle_methods;
      return run_obstacles(x);
    };
  });
  CLI::App* l = e->add_subcommand(
      "learning", "Fig. 9: success on the same goal queries against the number of samples.");
  common_options(l, *o);
  l->add_option("--counts", o->counts, "Sample counts")->delimiter(',')->capture_default_str();
  l->add_option("--queries", o->queries, "Goal queries per count")->capture_default_str();
  l->add_option("--collections", o->collections,
                "random (the paper's initial pushes) and/or active (collect --active), side by "
                "side on the same queries")
      ->delimiter(',')
      ->capture_default_str();
  l->callback([o, &action] { action = [o] { return run_learning(*o); }; });
  CLI::App* tr = e->add_subcommand(
      "transfer",
      "A strategy learned on one object, started on another: each object's strategy on its "
      "scaled copies (--scales) and on the next object of --objects, as it is (frozen) and "
      "adapting (each delivery's supplemental samples kept for the next).");
  common_options(tr, *o);
  tr->remove_option(tr->get_option("--shard"));
  tr->remove_option(tr->get_option("--resume"));
  tr->add_option("--starts", o->starts, "Named starts, in turn")
      ->delimiter(',')
      ->capture_default_str();
  tr->add_option("--scales", o->scales, "Scaled copies of each object")
      ->delimiter(',')
      ->capture_default_str();
  tr->add_option("--deliveries", o->deliveries, "Deliveries per pair, frozen and adapting")
      ->capture_default_str();
  tr->add_option("--samples", o->samples, "Initial samples when a strategy must be collected")
      ->capture_default_str();
  tr->add_option("--collections", o->collections,
                 "The strategies' collection: random (the paper's) or active (collect --active)")
      ->capture_default_str();
  tr->add_option("--active-samples", o->active_samples,
                 "Initial samples of the active strategies (0 = --samples)")
      ->capture_default_str();
  add_perturb_option(tr, o->perturb,
                     "Instead: each object's strategy on the object changed after learning (see "
                     "deliver --help), frozen and adapting");
  tr->callback([o, &action] { action = [o] { return run_transfer_cmd(*o); }; });
  CLI::App* m = e->add_subcommand("merge", "Merge shard results (JSON) into one result and table.");
  m->add_option("files", o->inputs, "Result JSON files of the shards")->required();
  m->add_option("--out", o->out, "Output prefix")->required();
  m->callback([o, &action] { action = [o] { return run_merge(*o); }; });
}

}  // namespace pushbench::app
