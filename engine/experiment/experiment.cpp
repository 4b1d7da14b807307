#include "engine/experiment/experiment.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <set>

#include "engine/core/hash.h"
#include "engine/experiment/pool.h"

namespace pushbench {

Shard parse_shard(const std::string& text) {
  int i = -1, n = -1;
  char extra = 0;
  if (std::sscanf(text.c_str(), "%d/%d%c", &i, &n, &extra) != 2 || n < 1 || i < 0 || i >= n)
    throw InputError("--shard: expected i/n with 0 <= i < n, got '" + text + "'");
  return {i, n};
}

StartPose perturbed_start(const StartPose& s, Rng& rng) {
  StartPose p = s;
  p.object.p += Vec2{rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01)};
  p.object.theta = wrap_angle(p.object.theta + deg2rad(rng.uniform(-5.0, 5.0)));
  p.robot += Vec2{rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01)};
  return p;
}

Pose2 random_marker_pose(const SceneDef& scene, double object_radius, Rng& rng) {
  const Vec2 half = scene.table_size * 0.5 - Vec2{1.0, 1.0} * (object_radius + kKeepOff);
  if (half.x <= 0.0 || half.y <= 0.0)
    throw InputError("scene " + scene.name + ": the table has no room for an object of radius " +
                     std::to_string(object_radius) + " m");
  const double x = rng.uniform(-half.x, half.x), y = rng.uniform(-half.y, half.y);
  return {{x, y}, rng.uniform(-kPi, kPi)};
}

Pose2 edge_goal_pose(const SceneDef& scene, double object_radius, Rng& rng) {
  // The marker's centre within the band, the circle a side of the band's: along an edge it
  // keeps as far from the corners as a random goal keeps from every edge.
  const Vec2 half = scene.table_size * 0.5 - Vec2{1.0, 1.0} * (object_radius + kKeepOff);
  if (half.x <= kEdgeBand || half.y <= kEdgeBand)
    throw InputError("scene " + scene.name + ": the table has no room for an object of radius " +
                     std::to_string(object_radius) + " m");
  const double in = rng.uniform(0.0, kEdgeBand);  // m inside the innermost place a goal may be
  const double along_x = half.x / (half.x + half.y);
  const bool horizontal = rng.uniform(0.0, 1.0) < along_x;  // an edge along x (top or bottom)
  const double side = rng.uniform(0.0, 1.0) < 0.5 ? -1.0 : 1.0;
  Vec2 p;
  if (horizontal)
    p = {rng.uniform(-half.x, half.x), side * (half.y - in)};
  else
    p = {side * (half.x - in), rng.uniform(-half.y, half.y)};
  return {p, rng.uniform(-kPi, kPi)};
}

StartPose random_start(const SceneDef& scene, const ObjectDef& object, Rng& rng) {
  const double r = object.marker_bounding_radius();
  const Vec2 half = scene.table_size * 0.5 - Vec2{1.0, 1.0} * (scene.robot.radius + kKeepOff);
  for (int tries = 0; tries < 1000; ++tries) {
    StartPose s;
    s.object = random_marker_pose(scene, r, rng) * object.X_BO().inverse();
    s.robot = {rng.uniform(-half.x, half.x), rng.uniform(-half.y, half.y)};
    if (start_problem(scene, object, s).empty()) return s;
  }
  throw InputError("scene " + scene.name + ": no random start found for '" + object.name + "'");
}

namespace {

uint64_t trial_seed(uint64_t seed, const std::string& object, const std::string& start, int trial) {
  Fnv1a h;
  h.add(&seed, sizeof seed);
  h.add(object.data(), object.size());
  h.add(start.data(), start.size());
  h.add(&trial, sizeof trial);
  return h.value() & 0x7fffffffffffffffull;  // fits a JSON integer everywhere
}

/// Keeps the points at least `step` (m) apart, and the last one.
std::vector<Vec2> thinned(const std::vector<Vec2>& track, double step) {
  std::vector<Vec2> out;
  for (size_t i = 0; i < track.size(); ++i)
    if (out.empty() || norm(track[i] - out.back()) >= step || i + 1 == track.size())
      out.push_back(track[i]);
  return out;
}

/// The one rule's answer for an obstacle trial's goal from its start, and the time limit that
/// follows its way; on a table without obstacles, admitted.
Admission admit_trial(const ExperimentContext& ctx, const TrialSpec& spec, const SceneDef& scene,
                      const ObjectDef& object, const StartPose& start, DeliveryRequest& request) {
  if (spec.scene.empty()) return {};
  Admission a = admit(scene, object, start.object * object.X_BO(), request.goal,
                      {kAdmitIterations, ctx.plan_seed});
  if (ctx.way_time_limit) request.options.time_limit = way_time_limit(a.way_length());
  return a;
}

TrialOutcome run_one(const ExperimentContext& ctx, const TrialSpec& spec) {
  TrialOutcome out{spec, {}};
  const ObjectDef& object = ctx.objects.at(spec.object);
  const SceneDef& scene = spec.scene.empty() ? ctx.scene : ctx.scenes.at(spec.scene);
  Rng rng(spec.seed);
  const bool random = spec.start == "random";
  const StartPose named = random ? random_start(scene, object, rng) : scene.start_named(spec.start);
  StartPose start = random ? named : perturbed_start(named, rng);
  // A perturbation that puts the robot on the object is drawn again (from the same stream, so
  // the trial stays deterministic); a start that no perturbation frees is bad input.
  for (int tries = 1; !start_problem(scene, object, start).empty(); ++tries) {
    if (tries == 100) {
      std::string why =
          start_problem(scene, object, named);  // the start itself, else its last draw
      if (why.empty()) why = start_problem(scene, object, start);
      throw InputError("start " + spec.start + " of scene " + scene.name + ": " + why);
    }
    start = perturbed_start(named, rng);
  }
  const uint64_t rig_seed = rng.next();
  std::unique_ptr<Rig> rig_ptr = ctx.make_rig
                                     ? ctx.make_rig(scene, object, start, rig_seed)
                                     : std::make_unique<Rig>(scene, object, start, rig_seed);
  Rig& rig = *rig_ptr;
  rig.tracker().set_goal(spec.goal);
  std::unique_ptr<TrialObserver> observer = ctx.observer ? ctx.observer(spec) : nullptr;
  if (observer) observer->attach(rig);
  DeliveryRequest request;
  // A coverage judges the goals with a heading only; the others keep the position tolerance.
  const bool posed = spec.method == "pose" || spec.method == "place" ||
                     (!spec.scene.empty() && spec.heading.has_value());
  GoalTolerance tolerance = ctx.tolerance;
  if (!posed) tolerance.coverage.reset();
  request.goal = make_goal(spec.goal, posed ? spec.heading : std::nullopt, tolerance,
                           object.marker_footprint());
  request.options = ctx.options;
  request.object_radius = object.marker_bounding_radius();
  request.record_track = ctx.record_tracks;
  // Among obstacles, every method's trial is measured against the way a planned delivery would
  // take from this start (and, by default, given time in proportion to it); a goal the one rule
  // refuses from it is not run.
  const Admission admitted = admit_trial(ctx, spec, scene, object, start, request);
  if (!admitted.admitted()) {
    out.result.outcome = Outcome::kNoPath;
    out.result.why = admitted.why;
    out.result.refused = verdict_name(admitted.verdict);
    record_end(request.goal, start.object * object.X_BO(), out.result);
  } else if (spec.method == "dipole") {
    out.result = deliver_dipole(rig, request);
  } else {
    const auto& all = ctx.strategies.at(strategy_key(spec.object, spec.method));
    const size_t n =
        spec.samples > 0 ? std::min(all.size(), static_cast<size_t>(spec.samples)) : all.size();
    KernelRegression reg(std::vector<PushSample>(all.begin(), all.begin() + n),
                         SearchBackend::kKdTree, regression_params(ctx.options));
    if (spec.method == "planned") {
      PlannedInputs in;
      in.footprint = object.marker_footprint();
      in.seed = ctx.plan_seed;
      in.admitted_way = admitted.way;
      if (ctx.planner) in.planner = [&](const PlanRequest& r) { return ctx.planner(spec, r); };
      out.result = deliver_planned(rig, reg, request, in);
    } else {
      out.result = deliver_learned(rig, reg, request, ctx.on_push);
    }
  }
  // Measured by the plant, for the table: how long the object touched an obstacle.
  out.result.touch_time = rig.obstacle_contact_time();
  out.result.way_length = admitted.way_length();
  out.result.time_limit = request.options.time_limit;
  out.result.robot_track = thinned(out.result.robot_track, 0.005);
  out.result.object_track = thinned(out.result.object_track, 0.005);
  if (observer) observer->finish(out);
  return out;
}
}  // namespace

std::string strategy_key(const std::string& object, const std::string& method) {
  return method == "active" ? object + "@active" : object;
}

std::vector<TrialOutcome> run_trials(
    const ExperimentContext& ctx, const std::vector<TrialSpec>& specs,
    const std::function<void(int, int, const TrialOutcome&)>& on_done) {
  std::vector<TrialOutcome> results(specs.size());
  std::mutex mu;
  int done = 0;
  parallel_for(specs.size(), ctx.threads, [&](size_t i) {
    const TrialSpec& t = specs[i];
    try {
      results[i] = run_one(ctx, t);
    } catch (const InputError& bad) {
      throw InputError("trial " + t.object + " " + t.start + " " + t.method + " #" +
                       std::to_string(t.trial) + ": " + bad.what());
    }
    std::lock_guard<std::mutex> lock(mu);
    ++done;
    if (on_done) on_done(done, static_cast<int>(specs.size()), results[i]);
  });
  return results;
}

namespace {
/// objects x starts x trials x the two methods, both methods of a trial with its seed.
std::vector<TrialSpec> paired_specs(const std::vector<std::string>& objects,
                                    const std::vector<std::string>& starts, int trials, Vec2 goal,
                                    uint64_t seed, const Shard& shard,
                                    const std::vector<std::string>& methods) {
  std::vector<TrialSpec> specs;
  size_t index = 0;
  for (const auto& o : objects)
    for (const auto& s : starts)
      for (int t = 0; t < trials; ++t)
        for (const auto& m : methods)
          if (shard.owns(index++))
            specs.push_back({"", o, s, m, t, 0, goal, trial_seed(seed, o, s, t), {}});
  return specs;
}
}  // namespace

std::vector<TrialSpec> table_specs(const std::vector<std::string>& objects,
                                   const std::vector<std::string>& starts, int trials, Vec2 goal,
                                   uint64_t seed, const Shard& shard,
                                   const std::vector<std::string>& methods) {
  return paired_specs(objects, starts, trials, goal, seed, shard, methods);
}

std::vector<TrialSpec> heading_specs(const std::vector<std::string>& objects,
                                     const std::vector<std::string>& starts, int trials, Vec2 goal,
                                     uint64_t seed, const Shard& shard) {
  auto specs = paired_specs(objects, starts, trials, goal, seed, shard, {"learned", "pose"});
  for (TrialSpec& spec : specs)
    if (spec.method == "pose") spec.heading = wrap_angle(0.5 * kPi * (spec.trial % 4));
  return specs;
}

std::vector<TrialSpec> placement_specs(const SceneDef& scene,
                                       const std::map<std::string, ObjectDef>& objects,
                                       const std::vector<std::string>& order, int trials,
                                       uint64_t seed, const Shard& shard, bool edge) {
  std::vector<TrialSpec> specs;
  size_t index = 0;
  for (const auto& o : order)
    for (int t = 0; t < trials; ++t) {
      if (!shard.owns(index++)) continue;
      const uint64_t s = trial_seed(seed, o, "random", t);
      // The goal from a stream of its own: the start is drawn from the trial's seed in run_one.
      Rng goal_rng(s ^ 0x9e3779b97f4a7c15ull);
      const double radius = objects.at(o).marker_bounding_radius();
      const Pose2 goal = edge ? edge_goal_pose(scene, radius, goal_rng)
                              : random_marker_pose(scene, radius, goal_rng);
      specs.push_back({"", o, "random", "place", t, 0, goal.p, s, goal.theta});
    }
  return specs;
}

std::vector<TrialSpec> obstacle_specs(const std::map<std::string, SceneDef>& scenes,
                                      const std::vector<std::string>& scene_order,
                                      const std::vector<std::string>& objects,
                                      const std::vector<std::string>& starts, int trials,
                                      const std::vector<std::string>& methods, uint64_t seed,
                                      const Shard& shard) {
  std::vector<TrialSpec> specs;
  size_t index = 0;
  for (const auto& sc : scene_order)
    for (const auto& o : objects)
      for (const auto& s : starts)
        for (int t = 0; t < trials; ++t)
          for (const auto& m : methods)
            if (shard.owns(index++))
              specs.push_back({sc,
                               o,
                               s,
                               m,
                               t,
                               0,
                               scenes.at(sc).goal,
                               trial_seed(seed, sc + "/" + o, s, t),
                               {}});
  return specs;
}

std::vector<TrialSpec> random_goal_specs(const std::map<std::string, SceneDef>& scenes,
                                         const std::vector<std::string>& scene_order,
                                         const std::vector<std::string>& objects,
                                         const std::vector<std::string>& starts, int goals,
                                         const std::vector<std::string>& methods, uint64_t seed,
                                         const Shard& shard) {
  std::vector<TrialSpec> specs;
  size_t index = 0;
  for (const auto& sc : scene_order) {
    const Vec2 half = scenes.at(sc).table_size * 0.5;
    for (const auto& o : objects)
      for (const auto& s : starts)
        for (int t = 0; t < goals; ++t) {
          const uint64_t trial = trial_seed(seed, sc + "/" + o, s, t);
          // The goal from a stream of its own: the start's perturbation draws from the trial's.
          Rng rng(trial ^ 0x6a09e667f3bcc909ull);
          const Vec2 goal{rng.uniform(-half.x, half.x), rng.uniform(-half.y, half.y)};
          const double heading = rng.uniform(-kPi, kPi);
          for (const auto& m : methods)
            if (shard.owns(index++))
              specs.push_back(
                  {sc, o, s, m, t, 0, goal, trial,
                   t % 2 == 1 && m != "dipole" ? std::optional(heading) : std::nullopt});
        }
  }
  return specs;
}

std::vector<TrialSpec> learning_specs(const SceneDef& scene,
                                      const std::vector<std::string>& objects,
                                      const std::vector<int>& counts, int queries, uint64_t seed,
                                      const Shard& shard, const std::vector<std::string>& methods) {
  // The same queries for every object and sample count: goals drawn once from the seed.
  Rng rng(seed);
  const Vec2 half = scene.table_size * 0.5 - Vec2{0.3, 0.3};
  std::vector<Vec2> goals;
  while (static_cast<int>(goals.size()) < queries) {
    const Vec2 g{rng.uniform(-half.x, half.x), rng.uniform(-half.y, half.y)};
    if (norm(g - scene.start.object.p) >= 0.3) goals.push_back(g);
  }
  std::vector<TrialSpec> specs;
  size_t index = 0;
  for (const auto& o : objects)
    for (const auto& m : methods)
      for (int n : counts)
        for (int q = 0; q < queries; ++q)
          if (shard.owns(index++))
            specs.push_back(
                {"", o, "default", m, q, n, goals[q], trial_seed(seed, o, "learning", q), {}});
  return specs;
}

TransferOutcome run_transfer(const ExperimentContext& ctx, const std::string& target,
                             const std::string& source, const std::vector<std::string>& starts,
                             int deliveries, uint64_t seed) {
  TransferOutcome out{target, source, {}, {}, 0, 0, -1};
  std::vector<TrialSpec> specs;
  for (int i = 0; i < deliveries; ++i) {
    const std::string& s = starts[i % starts.size()];
    const int t = i / static_cast<int>(starts.size());
    specs.push_back(
        {"", target, s, "learned", t, 0, ctx.scene.goal, trial_seed(seed, target, s, t), {}});
  }
  ExperimentContext c = ctx;
  c.strategies[target] = ctx.strategies.at(source);
  c.on_push = nullptr;
  out.samples_before = c.strategies[target].size();
  out.frozen = run_trials(c, specs);
  std::vector<PushSample> added;
  c.on_push = [&](const PushSample& smp) { added.push_back(smp); };
  c.threads = 1;
  int ok_window = 0;
  for (size_t i = 0; i < specs.size(); ++i) {
    added.clear();
    out.adapting.push_back(run_one(c, specs[i]));
    auto& strategy = c.strategies[target];
    strategy.insert(strategy.end(), added.begin(), added.end());
    ok_window += out.adapting.back().result.success();
    if (i >= 20) ok_window -= out.adapting[i - 20].result.success();
    if (out.to_95 < 0 && i + 1 >= 20 && ok_window >= 19) out.to_95 = static_cast<int>(i + 1);
  }
  out.samples_after = c.strategies[target].size();
  return out;
}

std::vector<TransferOutcome> run_transfers(
    const ExperimentContext& ctx, const std::vector<TransferPair>& pairs, int deliveries,
    uint64_t seed, const std::function<void(int, const TransferOutcome&)>& on_pair) {
  ExperimentContext c = ctx;
  c.threads = 1;  // one pair per worker: the adapting run is sequential anyway
  std::vector<TransferOutcome> results(pairs.size());
  std::mutex mu;
  int done = 0;
  parallel_for(pairs.size(), ctx.threads, [&](size_t i) {
    results[i] =
        run_transfer(c, pairs[i].target, pairs[i].source, pairs[i].starts, deliveries, seed);
    std::lock_guard<std::mutex> lock(mu);
    if (on_pair) on_pair(++done, results[i]);
  });
  return results;
}

}  // namespace pushbench
