// pushbench collect: learn a pushing strategy (paper Algorithm 1) and write it as CSV.
#include "engine/collect/collect.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <memory>

#include "app/cli.h"
#include "app/hardware.h"
#include "app/render_flags.h"
#include "engine/api/params.h"
#include "engine/control/scenario.h"
#include "engine/core/clock.h"

namespace pushbench::app {

namespace {
struct CollectOptions {
  std::string scene = "default";
  std::string object;
  std::string start;
  std::string out;
  int samples = 400;
  bool evaluate = false;
  bool active = false;
  int consecutive = 10;
  int max_queries = 80;
  uint64_t seed = 1;
  bool json = false;
  bool no_sync = false;
  bool resume = false;  // go on from an existing --out
  bool force = false;   // overwrite an existing --out
  std::string tracker = "truth";
  HardwareFlags hardware;
  RenderFlags render;
};

void check_options(const CollectOptions& o) {
  if (const std::string p = range_problem(param::kSamples, o.samples, "--"); !p.empty())
    throw InputError(p);
  if (o.consecutive < 1) throw InputError("--consecutive: must be at least 1");
  check_tracker(o.tracker);
  check_hardware(o.hardware, o.tracker);
  if (o.hardware.real() && !o.start.empty())
    throw InputError("--start: with --robot the robot and the object start where they are");
  if (o.resume && o.force) throw InputError("--resume and --force: give one of them");
  if (!o.resume && !o.force && std::filesystem::exists(o.out))
    throw InputError("--out: " + o.out +
                     " exists; give --resume to go on from its samples or --force to overwrite it");
}

/// The strategy a run starts from: --out's samples when resuming (checked to be this object's
/// and this kind of collection), else an empty one with its metadata. `params.samples` becomes
/// the count still to collect and `push_seed` the seed of the pushes still to draw.
PushStrategy starting_strategy(const CollectOptions& o, const Setup& setup, CollectParams& params,
                               uint64_t& push_seed) {
  push_seed = o.seed;
  PushStrategy strategy;
  std::error_code ec;
  if (!(o.resume && std::filesystem::exists(o.out, ec))) {
    strategy.meta = strategy_metadata(setup.scene, setup.object, params, o.seed);
    strategy.meta["created"] = utc_now();
    return strategy;
  }
  std::string warning;
  strategy = load_strategy(o.out, &warning);
  if (!warning.empty()) spdlog::warn("{}", warning);
  const auto it = strategy.meta.find("object");
  if (it != strategy.meta.end() && it->second != setup.object.name)
    throw InputError("--resume: " + o.out + " holds a strategy for '" + it->second + "', not '" +
                     setup.object.name + "'");
  const std::string was = collection_of(strategy.meta);
  if (was != (o.active ? "active" : "random"))
    throw InputError("--resume: " + o.out + " was collected with " +
                     (was == "active" ? "--active" : "random pushes") + "; " +
                     (was == "active" ? "give --active" : "leave out --active") +
                     " to go on with it");
  const int have = strategy.initial_count();
  params.samples = std::max(0, o.samples - have);
  // A resumed run draws its pushes from a stream of its own, fixed by the seed and the count.
  push_seed = o.seed + 0x9e3779b97f4a7c15ull * static_cast<uint64_t>(have);
  spdlog::info("resume: {} has {} initial samples, {} to go (push seed {})", o.out, have,
               params.samples, push_seed);
  return strategy;
}

/// Collection progress on stderr: a line rewritten in place on a terminal, every 2 s otherwise.
class ProgressLine {
 public:
  explicit ProgressLine(int target) : target_(target), tty_(::isatty(2)) {}
  void operator()(const CollectProgress& p, bool final) {
    const auto now = std::chrono::steady_clock::now();
    if (!final && now - last_ < std::chrono::milliseconds(tty_ ? 200 : 2000)) return;
    last_ = now;
    const double wall = elapsed();
    std::fprintf(stderr,
                 "%scollect: samples %d/%d + %d supplemental, queries %d (%d in a row), sim %.0f "
                 "s, %.0f pushes/s%s",
                 tty_ ? "\r" : "", p.initial, target_, p.supplemental, p.queries, p.in_a_row,
                 p.sim_time, wall > 0 ? p.pushes / wall : 0.0, tty_ && !final ? "   " : "\n");
  }
  /// Wall s since the start.
  double elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  int target_;
  bool tty_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_ = start_;
};

void print_result(const CollectOptions& o, const Setup& setup, const PushStrategy& strategy,
                  const CollectResult& res, const Coverage& cov, double wall) {
  int last_ok = 0;
  const int last_n = std::min<int>(o.consecutive, res.query_success.size());
  for (int i = 0; i < last_n; ++i) last_ok += res.query_success[res.query_success.size() - 1 - i];
  if (o.json) {
    std::cout << nlohmann::json{{"strategy", o.out},
                                {"object", setup.object.name},
                                {"seed", o.seed},
                                {"samples", strategy.samples.size()},
                                {"initial", strategy.initial_count()},
                                {"supplemental", res.progress.supplemental},
                                {"queries", res.progress.queries},
                                {"converged", res.converged},
                                {"last_queries_succeeded", last_ok},
                                {"last_queries", last_n},
                                {"sim_time", res.progress.sim_time},
                                {"wall_time", wall},
                                {"pushes", res.progress.pushes},
                                {"boundary_resets", res.boundary_resets},
                                {"collection", o.active ? "active" : "random"},
                                {"walks", res.walks},
                                {"refills", res.refills},
                                {"coverage",
                                 {{"filled", cov.control_filled()},
                                  {"motion_filled", cov.motion_filled()},
                                  {"min", cov.control_min()},
                                  {"max", cov.control_max()},
                                  {"bins", cov.control},
                                  {"contact_bins", cov.params.contact_bins},
                                  {"direction_bins", cov.params.direction_bins}}}}
                     .dump(2)
              << "\n";
    return;
  }
  std::printf("wrote %s: %zu samples (%d initial, %d supplemental) for '%s', seed %llu\n",
              o.out.c_str(), strategy.samples.size(), strategy.initial_count(),
              static_cast<int>(strategy.samples.size()) - strategy.initial_count(),
              setup.object.name.c_str(), static_cast<unsigned long long>(o.seed));
  std::printf("simulated collection time %.1f min (%d pushes, %d boundary resets), wall %.2f s\n",
              res.progress.sim_time / 60.0, res.progress.pushes, res.boundary_resets, wall);
  std::printf("%s collection; %s\n%s", o.active ? "active" : "random", cov.summary().c_str(),
              cov.text_map().c_str());
  if (o.evaluate)
    std::printf("evaluation: %d queries, last %d: %d succeeded%s\n", res.progress.queries, last_n,
                last_ok, res.converged ? " (converged)" : " (did NOT converge)");
}

int run_collect(const CollectOptions& o) {
  check_options(o);
  Setup setup = load_setup(o.scene, o.object);
  const StartPose& start = setup.scene.start_named(o.start);
  render::FrameRecorder recorder(recorder_options(o.render));  // fails now on a bad output
  spdlog::info("seed {}", o.seed);
  std::unique_ptr<Rig> rig_ptr =
      o.hardware.real() ? make_hardware_rig(o.hardware, setup.scene, setup.object)
                        : make_rig(o.tracker, setup.scene, setup.object, start, o.seed);
  Rig& rig = *rig_ptr;
  if (o.render.video.size() || o.render.frames.size()) record_rig(rig, recorder);
  CollectParams params = collect_params_for(setup.object);
  params.samples = o.samples;
  params.evaluate = o.evaluate;
  params.active = o.active;
  params.consecutive = o.consecutive;
  params.max_queries = o.max_queries;
  uint64_t push_seed = o.seed;
  PushStrategy strategy = starting_strategy(o, setup, params, push_seed);
  // Every sample reaches the disk as it is made; the final save rewrites it atomically. The
  // file is complete before the first new row, so a kill loses at most the row in flight.
  save_strategy(strategy, o.out);
  const std::unique_ptr<StrategyWriter> writer = StrategyWriter::append_to(o.out, !o.no_sync);
  KernelRegression regression(strategy.samples);
  Rng rng(push_seed);
  ProgressLine progress(o.samples);
  const CollectResult res = collect_strategy(
      rig, regression, params, rng,
      [&](const PushSample& s) {
        writer->append(s);
        strategy.samples.push_back(s);
      },
      [&](const CollectProgress& p) { progress(p, false); });
  progress(res.progress, true);
  const double wall = progress.elapsed();
  const double before = strategy.meta.count("collection_time")
                            ? std::atof(strategy.meta["collection_time"].c_str())
                            : 0.0;
  add_collection_summary(strategy.meta, res, strategy.samples, params.coverage);
  // A resumed run's summary covers the whole file.
  strategy.meta["collection_time"] = std::to_string(before + res.progress.sim_time);
  strategy.meta["samples_initial"] = std::to_string(strategy.initial_count());
  strategy.meta["samples_supplemental"] =
      std::to_string(strategy.samples.size() - strategy.initial_count());
  save_strategy(strategy, o.out);
  rig.set_tick_observer(nullptr);
  recorder.finish();
  for (const std::string& line : recorder.report()) spdlog::info("{}", line);
  print_result(o, setup, strategy, res, coverage_of(strategy.samples, params.coverage), wall);
  const bool ok = strategy.initial_count() >= o.samples && (!o.evaluate || res.converged);
  return ok ? kOk : kJobFailed;
}
}  // namespace

void register_collect(CLI::App& app, Action& action) {
  auto o = std::make_shared<CollectOptions>();
  CLI::App* c = app.add_subcommand("collect",
                                   "Collect a pushing strategy: random pushes (paper Algorithm 1), "
                                   "optionally evaluated on random goal queries.");
  add_scene_option(c, o->scene);
  add_object_option(c, o->object, true);
  add_start_option(c, o->start);
  c->add_option("--samples", o->samples, "Initial samples K (pushes that moved the object)")
      ->capture_default_str();
  c->add_flag("--evaluate", o->evaluate,
              "Then solve random goal queries, adding supplemental samples, "
              "until --consecutive successes in a row");
  c->add_flag("--active", o->active,
              "Choose each initial push to fill the least covered stance x push-direction bin "
              "(and, while evaluating, the region of each failed query) instead of at random");
  c->add_option("--consecutive", o->consecutive, "Successes in a row that end the evaluation")
      ->capture_default_str();
  c->add_option("--max-queries", o->max_queries, "Give up evaluating after this many queries")
      ->capture_default_str();
  add_seed_option(c, o->seed, "Random seed");
  c->add_option("--out", o->out,
                "Strategy CSV to write (appended per sample, then saved atomically)")
      ->required();
  c->add_flag("--resume", o->resume,
              "Go on from the samples already in --out (a killed run): collect only those missing");
  c->add_flag("--force", o->force, "Overwrite --out if it exists");
  c->add_flag("--no-sync", o->no_sync, "Do not fsync after each sample (faster in simulation)");
  c->add_option("--tracker", o->tracker,
                "truth | camera (AprilTag on simulated ceiling-camera frames)")
      ->capture_default_str();
  add_hardware_options(c, o->hardware);
  add_render_flags(c, o->render);
  add_json_flag(c, o->json);
  c->callback([o, &action] { action = [o] { return run_collect(*o); }; });
}

}  // namespace pushbench::app
