// pushbench experiment table|learning|merge: the paper's Fig. 11 and Fig. 9, as JSON + Markdown.
#include "engine/experiment/experiment.h"

#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

#include "app/cli.h"
#include "app/jobs.h"
#include "app/render_flags.h"
#include "engine/core/atomic_file.h"
#include "engine/core/hash.h"
#include "engine/experiment/journal.h"
#include "engine/experiment/results.h"
#include "engine/plan/planner.h"
#include "engine/scene/assets.h"
#include "engine/scene/random_object.h"
#include "engine/sim/perturb.h"
#include "engine/strategy/strategy.h"

namespace fs = std::filesystem;

namespace pushbench::app {

namespace {
const std::vector<std::string> kPaperObjects = {"irregular",   "irregular-corner", "L-shape",
                                                "wire-cutter", "scissors",         "snake-shape"};

struct ExperimentOptions {
  std::string scene = "fig10";
  std::vector<std::string> objects = kPaperObjects;
  std::vector<std::string> starts = {"A", "B", "C", "D", "E", "F"};
  std::vector<int> counts = {25, 50, 100, 200, 400};
  int trials = 10;
  int queries = 10;
  int samples = 400;
  int active_samples = 0;  // initial samples of an active strategy (table); 0 = --samples
  std::vector<std::string> collections = {"random"};  // learning: random and/or active
  std::string perturb;  // table: the objects changed after their strategies were learned
  uint64_t seed = 1;
  int threads = 0;
  std::string shard = "0/1";
  std::string strategies = "out/strategies";
  std::string out;
  std::vector<std::string> inputs;  // merge
  std::vector<std::string> methods = {"dipole", "learned"};
  std::vector<std::string> scenes = {"corridor", "l-turn", "clutter", "narrow"};  // obstacles
  std::vector<std::string> obstacle_methods = {"dipole", "learned", "planned"};
  // The obstacle sweep's ways are 2-3 times Fig. 10's (0.8 m): 2.5 times the paper's 8 minutes.
  double obstacle_time_limit = 1200.0;  // s
  int k = 5;
  double kernel_width = 0.018;
  double offset = 0.0;  // m; 0 = the 90th percentile of the strategy's |s|
  bool tracks = false;
  bool resume = false;
  std::string tracker = "truth";
  std::vector<double> scales = {0.8, 1.25};  // transfer
  int deliveries = 120;                      // transfer
  RenderFlags render;
};

/// Writes a result file atomically, creating its directory.
void write_file(const std::string& path, const std::string& text) {
  const fs::path p(path);
  if (p.has_parent_path()) {
    std::error_code ec;
    fs::create_directories(p.parent_path(), ec);
  }
  write_file_atomically(path, text);
}

int threads_of(const ExperimentOptions& o) {
  if (o.threads < 0) throw InputError("--threads: must be >= 0 (0 = all cores)");
  return o.threads > 0 ? o.threads : std::max(1u, std::thread::hardware_concurrency());
}

/// The strategies a sweep's methods need, collected (or loaded) into the context: the random
/// ones as DIR/NAME<suffix>.csv unless every method is "active", the active ones as
/// DIR/NAME-active<suffix>.csv where a method is "active" (collect --active).
ExperimentContext make_context(const ExperimentOptions& o, bool evaluate, const std::string& suffix,
                               int samples, const std::vector<std::string>& methods = {"learned"}) {
  ExperimentContext ctx;
  if (o.k < 1 || o.k > 15) throw InputError("--k: must be in [1, 15]");
  if (!(o.kernel_width > 0.0 && o.kernel_width <= 0.5))
    throw InputError("--kw: must be in (0, 0.5] m");
  if (samples < 1 || samples > 1000000) throw InputError("--samples: must be in [1, 1000000]");
  ctx.delivery.regression.k = o.k;
  ctx.delivery.regression.kernel_width = o.kernel_width;
  if (!(o.offset >= 0.0 && o.offset <= 0.5))  // NaN fails too
    throw InputError(
        "--offset: must be in [0, 0.5] m (0 = the 90th percentile of the strategy's |s|)");
  ctx.delivery.offset = o.offset;
  ctx.scene = load_scene(resolve_asset(o.scene, "scenes"));
  ctx.threads = threads_of(o);
  std::error_code ec;
  fs::create_directories(o.strategies, ec);
  if (ec) throw InputError(o.strategies + ": cannot create directory: " + ec.message());
  for (const auto& n : o.objects) ctx.objects[n] = load_object(resolve_asset(n, "objects"));
  const bool random = std::any_of(methods.begin(), methods.end(),
                                  [](const std::string& m) { return m != "active"; });
  const bool active = std::find(methods.begin(), methods.end(), "active") != methods.end();
  struct Job {
    std::string object;
    bool active;
  };
  std::vector<Job> jobs;
  for (const auto& n : o.objects) {
    if (random) jobs.push_back({n, false});
    if (active) jobs.push_back({n, true});
  }
  // Collect (or load) the strategies in parallel, one per worker.
  std::mutex mu;
  std::vector<std::thread> pool;
  std::atomic<size_t> next{0};
  std::exception_ptr error;
  auto worker = [&] {
    for (size_t i; (i = next.fetch_add(1)) < jobs.size();) {
      try {
        const Job& job = jobs[i];
        const ObjectDef& obj = ctx.objects.at(job.object);
        const std::string file =
            o.strategies + "/" + obj.name + (job.active ? "-active" : "") + suffix + ".csv";
        const int n = job.active && o.active_samples > 0 && evaluate ? o.active_samples : samples;
        auto samples_of = load_or_collect(ctx.scene, obj, file, evaluate, n, o.seed, job.active);
        std::lock_guard<std::mutex> lock(mu);
        ctx.strategies[strategy_key(job.object, job.active ? "active" : "learned")] =
            std::move(samples_of);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!error) error = std::current_exception();
      }
    }
  };
  for (int t = 0; t < std::min<int>(ctx.threads, jobs.size()); ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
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

/// The strategies a table or learning sweep used: samples, and what they cover.
std::string strategies_markdown(const ExperimentContext& ctx,
                                const std::vector<std::string>& objects) {
  std::string md =
      "| strategy | collection | samples (supplemental) | stance x direction bins filled | "
      "samples per bin | object motion directions |\n|---|---|---|---|---|---|\n";
  char b[256];
  std::vector<std::string> keys;  // in the objects' order, random before active
  for (const auto& n : objects)
    for (const std::string& key : {strategy_key(n, "learned"), strategy_key(n, "active")})
      if (ctx.strategies.count(key)) keys.push_back(key);
  for (const std::string& key : keys) {
    const auto& samples = ctx.strategies.at(key);
    const Coverage c = coverage_of(samples);
    int supplemental = 0;
    for (const auto& smp : samples) supplemental += smp.source == SampleSource::kSupplemental;
    const bool active = key.ends_with("@active");
    std::snprintf(b, sizeof b, "| %s | %s | %zu (%d) | %.0f %% | %d-%d | %.0f %% |\n",
                  active ? key.substr(0, key.size() - 7).c_str() : key.c_str(),
                  active ? "active" : "random", samples.size(), supplemental,
                  100.0 * c.control_filled(), c.control_min(), c.control_max(),
                  100.0 * c.motion_filled());
    md += b;
  }
  return md;
}

void write_results(const std::string& prefix, const std::string& kind, const ExperimentOptions& o,
                   const std::vector<TrialOutcome>& trials, const std::string& command,
                   const std::string& appendix = "") {
  nlohmann::json j = {{"kind", kind},
                      {"scene", o.scene},
                      {"seed", o.seed},
                      {"shard", o.shard},
                      {"trials", nlohmann::json::array()}};
  for (const auto& t : trials) j["trials"].push_back(trial_json(t));
  if (kind == "obstacles") j["scenes"] = o.scenes;
  const std::string md = "<!-- " + command + " -->\n" +
                         (kind == "table"       ? table_markdown(trials)
                          : kind == "obstacles" ? obstacles_markdown(trials)
                          : kind == "headings"  ? headings_markdown(trials)
                                                : learning_markdown(trials)) +
                         appendix;
  write_file(prefix + ".json", j.dump(1) + "\n");
  write_file(prefix + ".md", md);
  std::printf("%s", md.c_str());
  std::printf("wrote %s.json (%zu trials) and %s.md\n", prefix.c_str(), trials.size(),
              prefix.c_str());
}

std::string command_line(const std::string& kind, const ExperimentOptions& o) {
  auto joined = [](const std::vector<std::string>& v) {
    std::string out;
    for (const auto& x : v) out += (out.empty() ? "" : ",") + x;
    return out;
  };
  std::string extra;
  if (kind == "table") {
    extra = " --methods " + joined(o.methods) + " --samples " + std::to_string(o.samples);
    if (o.active_samples > 0) extra += " --active-samples " + std::to_string(o.active_samples);
    if (!o.perturb.empty()) extra += " --perturb " + o.perturb;
  }
  if (kind == "learning") extra = " --collections " + joined(o.collections);
  return "pushbench experiment " + kind +
         (kind == "obstacles" ? " --scenes " + joined(o.scenes) + " --collect-scene "
                              : " --scene ") +
         o.scene + " --seed " + std::to_string(o.seed) + " --shard " + o.shard + extra;
}

/// Fingerprint of the scene and object files: an edited scene (its noise stream, say) makes other
/// trials under the same options.
uint64_t input_files_hash(const std::string& kind, const ExperimentOptions& o) {
  Fnv1a h;
  auto add = [&](const std::string& path) {
    const std::string text = read_text_file(path);
    h.add(text.data(), text.size());
  };
  add(resolve_asset(o.scene, "scenes"));
  for (const auto& n : o.objects) add(resolve_asset(n, "objects"));
  if (kind == "obstacles")
    for (const auto& sc : o.scenes) add(resolve_asset(sc, "scenes"));
  return h.value() & 0x7fffffffffffffffull;  // fits a JSON integer everywhere
}

/// What makes a sweep's trials what they are; a journal is resumed only under the same.
nlohmann::json sweep_options(const std::string& kind, const ExperimentOptions& o) {
  nlohmann::json j = {{"kind", kind},
                      {"scene", o.scene},
                      {"objects", o.objects},
                      {"seed", o.seed},
                      {"shard", o.shard},
                      {"methods", o.methods},
                      {"k", o.k},
                      {"kw", o.kernel_width},
                      {"offset", o.offset},
                      {"tracker", o.tracker},
                      {"tracks", o.tracks},
                      {"samples", o.samples},
                      {"active_samples", o.active_samples},
                      {"collections", o.collections},
                      {"perturb", o.perturb},
                      {"input_files", input_files_hash(kind, o)}};
  if (kind == "table" || kind == "obstacles" || kind == "headings") {
    j["starts"] = o.starts;
    j["trials"] = o.trials;
    if (kind == "obstacles") {
      j["scenes"] = o.scenes;
      j["time_limit"] = o.obstacle_time_limit;
    }
  } else {
    j["counts"] = o.counts;
    j["queries"] = o.queries;
  }
  return j;
}

/// Runs `specs` with a journal beside the results (PREFIX.partial.jsonl), so that an
/// interrupted sweep can be resumed; writes the results and then drops the journal.
void run_journaled(const std::string& kind, const ExperimentOptions& o,
                   const ExperimentContext& ctx, const std::vector<TrialSpec>& specs) {
  const std::string prefix = o.out.empty() ? "out/" + kind : o.out;
  if (const fs::path dir = fs::path(prefix).parent_path(); !dir.empty()) {
    std::error_code ec;
    fs::create_directories(dir, ec);
  }
  SweepJournal journal(prefix + ".partial.jsonl", sweep_options(kind, o), specs, o.resume);
  if (journal.resumed() > 0)
    spdlog::info("resuming {}: {} of {} trials were done", journal.path(), journal.resumed(),
                 specs.size());
  auto progress = progress_printer();
  const int before = journal.resumed();
  const auto fresh =
      run_trials(ctx, journal.remaining(), [&](int done, int total, const TrialOutcome& t) {
        journal.record(t);
        progress(before + done, before + total, t);
      });
  write_results(prefix, kind, o, journal.all(fresh), command_line(kind, o),
                kind == "table" || kind == "learning" ? strategies_markdown(ctx, o.objects) : "");
  journal.remove();
}

/// The context of a sweep over the scene's starts (table, headings), its options checked.
ExperimentContext starts_context(const ExperimentOptions& o,
                                 const std::vector<std::string>& methods = {"learned"}) {
  if (o.trials < 1) throw InputError("--trials: must be at least 1");
  parse_shard(o.shard);
  if (o.active_samples < 0 || o.active_samples > 1000000)
    throw InputError("--active-samples: must be in [0, 1000000] (0 = --samples)");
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
  run_journaled("table", o, ctx, specs);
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
  const PlannedParams planned;
  for (const auto& name : o.scenes) {
    SceneDef sc = load_scene(resolve_asset(name, "scenes"));
    for (const auto& st : o.starts) sc.start_named(st);  // fail early on an unknown start
    // A goal where an object has no room is bad input, not a table of no_path.
    for (const auto& oname : o.objects) {
      const ObjectDef obj = load_object(resolve_asset(oname, "objects"));
      for (const auto& st : o.starts)
        if (const std::string why =
                fit_problem(sc, obj, sc.start_named(st), sc.goal, planned.clearance);
            !why.empty())
          throw InputError(why);
    }
    scenes[name] = std::move(sc);
  }
  if (!(o.obstacle_time_limit > 0.0 && o.obstacle_time_limit <= 86400.0))
    throw InputError("--time-limit: must be in (0, 86400] s");
  // Strategies come from the collection scene (an empty table, as in the paper); the trials run
  // on the obstacle scenes.
  ExperimentContext ctx = make_context(o, true, "", o.samples);
  add_outputs(ctx, o);
  ctx.planned = planned;
  ctx.planned.seed = static_cast<uint32_t>(o.seed);
  ctx.delivery.time_limit = ctx.dipole.time_limit = o.obstacle_time_limit;
  ctx.scenes = std::move(scenes);
  const auto specs =
      obstacle_specs(ctx.scenes, o.scenes, o.objects, o.starts, o.trials, o.methods, o.seed, shard);
  run_journaled("obstacles", o, ctx, specs);
  return kOk;
}

int run_headings(const ExperimentOptions& o) {
  ExperimentContext ctx = starts_context(o);
  const Shard shard = parse_shard(o.shard);
  run_journaled("headings", o, ctx,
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
  run_journaled("learning", o, ctx, specs);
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
  if (o.active_samples < 0 || o.active_samples > 1000000)
    throw InputError("--active-samples: must be in [0, 1000000] (0 = --samples)");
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
  const int threads = ctx.threads;
  ctx.threads = 1;  // one pair per worker: the adapting run is sequential anyway
  std::vector<TransferOutcome> results(pairs.size());
  std::atomic<size_t> next{0};
  std::mutex mu;
  std::exception_ptr error;
  int done = 0;
  auto worker = [&] {
    for (size_t i; (i = next.fetch_add(1)) < pairs.size();) {
      try {
        // A start where the copy would lie on the robot is left out for that copy (logged).
        std::vector<std::string> starts;
        for (const auto& s : o.starts) {
          const std::string why =
              start_problem(ctx.scene, ctx.objects.at(pairs[i].first), ctx.scene.start_named(s));
          if (why.empty())
            starts.push_back(s);
          else
            spdlog::warn("{}: start {} left out: {}", pairs[i].first, s, why);
        }
        if (starts.empty()) throw InputError(pairs[i].first + ": no start of the scene fits it");
        results[i] =
            run_transfer(ctx, pairs[i].first, pairs[i].second, starts, o.deliveries, o.seed);
        std::lock_guard<std::mutex> lock(mu);
        int f = 0, a = 0;
        for (const auto& t : results[i].frozen) f += t.result.success();
        for (const auto& t : results[i].adapting) a += t.result.success();
        std::printf("pair %d/%zu  %s with the strategy of %s: frozen %d/%d, adapting %d/%d\n",
                    ++done, pairs.size(), pairs[i].first.c_str(), pairs[i].second.c_str(), f,
                    o.deliveries, a, o.deliveries);
        std::fflush(stdout);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!error) error = std::current_exception();
        next = pairs.size();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::min<int>(threads, pairs.size()); ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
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
  write_results(o.out, kind, meta, all,
                "pushbench experiment merge of " + std::to_string(o.inputs.size()) + " files");
  return kOk;
}

void common_options(CLI::App* c, ExperimentOptions& o) {
  c->add_option("--scene", o.scene, "Scene asset name or path")->capture_default_str();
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
  c->add_option("--k", o.k, "Neighbours of the kernel regression")->capture_default_str();
  c->add_option("--kw", o.kernel_width, "Kernel width Kw (m)")->capture_default_str();
  c->add_option(
       "--offset", o.offset,
       "Length of the query displacement s (m); 0 = the 90th percentile of the strategy's |s|")
      ->capture_default_str();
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
