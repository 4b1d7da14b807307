#include "engine/experiment/experiment.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <mutex>
#include <set>
#include <thread>

#include "engine/core/hash.h"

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

TrialOutcome run_one(const ExperimentContext& ctx, const TrialSpec& spec) {
  TrialOutcome out{spec, {}};
  const ObjectDef& object = ctx.objects.at(spec.object);
  const SceneDef& scene = spec.scene.empty() ? ctx.scene : ctx.scenes.at(spec.scene);
  Rng rng(spec.seed);
  const StartPose named = scene.start_named(spec.start);
  StartPose start = perturbed_start(named, rng);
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
  const Polygon footprint = object.marker_footprint();
  if (spec.method == "dipole") {
    DipoleParams p = ctx.dipole;
    p.object_radius = object.marker_bounding_radius();
    p.record_track = ctx.record_tracks;
    out.result = deliver_dipole(rig, spec.goal, p);
  } else {
    const auto& all = ctx.strategies.at(strategy_key(spec.object, spec.method));
    const size_t n =
        spec.samples > 0 ? std::min(all.size(), static_cast<size_t>(spec.samples)) : all.size();
    KernelRegression reg(std::vector<PushSample>(all.begin(), all.begin() + n),
                         SearchBackend::kKdTree, ctx.delivery.regression);
    DeliveryParams p = ctx.delivery;
    p.object_radius = object.marker_bounding_radius();
    p.record_track = ctx.record_tracks;
    if (spec.method == "pose") p.heading = spec.heading;
    if (spec.method == "planned") {
      PlannedParams pp = ctx.planned;
      pp.delivery = p;
      out.result = deliver_planned(rig, reg, spec.goal, pp, footprint);
    } else {
      out.result = deliver_learned(rig, reg, spec.goal, p, ctx.on_push);
    }
  }
  // Measured by the plant, for the table: how long the object touched an obstacle.
  out.result.touch_time = rig.obstacle_contact_time();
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
  std::atomic<size_t> next{0};
  std::mutex mu;
  int done = 0;
  std::exception_ptr failure;  // the first trial that threw; the others stop taking trials
  auto worker = [&] {
    for (size_t i; (i = next.fetch_add(1)) < specs.size();) {
      std::exception_ptr e;
      try {
        results[i] = run_one(ctx, specs[i]);
      } catch (const InputError& bad) {
        const TrialSpec& t = specs[i];
        e = std::make_exception_ptr(InputError("trial " + t.object + " " + t.start + " " +
                                               t.method + " #" + std::to_string(t.trial) + ": " +
                                               bad.what()));
      } catch (...) {
        e = std::current_exception();
      }
      if (e) {
        std::lock_guard<std::mutex> lock(mu);
        if (!failure) failure = e;
        next = specs.size();
        return;
      }
      std::lock_guard<std::mutex> lock(mu);
      ++done;
      if (on_done) on_done(done, static_cast<int>(specs.size()), results[i]);
    }
  };
  const int n = std::max(1, std::min<int>(ctx.threads, static_cast<int>(specs.size())));
  std::vector<std::thread> pool;
  for (int t = 1; t < n; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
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

namespace {
/// How an object is named in a table: its file's stem when it was given as a path.
std::string label(const std::string& object) {
  if (object.find('/') == std::string::npos && !object.ends_with(".json")) return object;
  std::string stem = object.substr(object.find_last_of('/') + 1);
  if (stem.ends_with(".json")) stem.resize(stem.size() - 5);
  return stem;
}

std::vector<std::string> ordered(const std::vector<TrialOutcome>& trials,
                                 std::string TrialSpec::*field) {
  std::vector<std::string> out;
  for (const auto& t : trials)
    if (std::find(out.begin(), out.end(), t.spec.*field) == out.end()) out.push_back(t.spec.*field);
  return out;
}
std::string percent(int ok, int n) {
  return n == 0 ? "-" : std::to_string(static_cast<int>(std::lround(100.0 * ok / n)));
}
}  // namespace

namespace {
/// Rows = starts, columns = objects x `methods` (method, column title), in blocks of three
/// objects as the paper prints them; each cell the success % of its trials.
std::string per_start_blocks(const std::vector<TrialOutcome>& trials,
                             const std::vector<std::pair<std::string, std::string>>& methods) {
  const auto objects = ordered(trials, &TrialSpec::object);
  auto starts = ordered(trials, &TrialSpec::start);
  std::sort(starts.begin(), starts.end());
  std::string md;
  for (size_t b = 0; b < objects.size(); b += 3) {
    const size_t e = std::min(objects.size(), b + 3);
    md += "| Initial position |";
    for (size_t i = b; i < e; ++i)
      for (const auto& m : methods) md += " " + label(objects[i]) + " " + m.second + " |";
    md += "\n|---|";
    for (size_t i = b; i < e; ++i)
      for (size_t k = 0; k < methods.size(); ++k) md += "---|";
    md += "\n";
    for (const auto& s : starts) {
      md += "| " + s + " |";
      for (size_t i = b; i < e; ++i)
        for (const auto& m : methods) {
          int ok = 0, n = 0;
          for (const auto& t : trials)
            if (t.spec.object == objects[i] && t.spec.start == s && t.spec.method == m.first) {
              ++n;
              ok += t.result.success();
            }
          md += " " + percent(ok, n) + " |";
        }
      md += "\n";
    }
    md += "\n";
  }
  return md;
}
}  // namespace

std::string table_markdown(const std::vector<TrialOutcome>& trials) {
  std::vector<std::pair<std::string, std::string>> methods;
  for (const auto& m : std::vector<std::pair<std::string, std::string>>{
           {"dipole", "dipole"}, {"learned", "ours"}, {"active", "ours, active"}})
    if (std::any_of(trials.begin(), trials.end(),
                    [&](const TrialOutcome& t) { return t.spec.method == m.first; }))
      methods.push_back(m);
  return per_start_blocks(trials, methods);
}

std::string headings_markdown(const std::vector<TrialOutcome>& trials) {
  const auto objects = ordered(trials, &TrialSpec::object);
  auto starts = ordered(trials, &TrialSpec::start);
  std::sort(starts.begin(), starts.end());
  auto cell = [&](const std::string& o, const std::string* s, const char* m) {
    int ok = 0, n = 0;
    for (const auto& t : trials)
      if (t.spec.object == o && (!s || t.spec.start == *s) && t.spec.method == m) {
        ++n;
        ok += t.result.success();
      }
    return std::pair<int, int>{ok, n};
  };
  std::string md = per_start_blocks(trials, {{"learned", "position"}, {"pose", "with heading"}});
  md +=
      "| object | position % | with heading % | worst cell with heading % | mean time position (s) "
      "| mean time with heading (s) | ratio | heading error at success, mean / max (deg) | "
      "turning pushes per success |\n|---|---|---|---|---|---|---|---|---|\n";
  char buf[512];
  for (const auto& o : objects) {
    const auto [okp, np] = cell(o, nullptr, "learned");
    const auto [okh, nh] = cell(o, nullptr, "pose");
    double worst = 100.0;
    for (const auto& s : starts) {
      const auto [ok, n] = cell(o, &s, "pose");
      if (n > 0) worst = std::min(worst, 100.0 * ok / n);
    }
    double tp = 0, th = 0, emean = 0, emax = 0, turns = 0;
    for (const auto& t : trials) {
      if (t.spec.object != o || !t.result.success()) continue;
      if (t.spec.method == "learned") tp += t.result.time;
      if (t.spec.method != "pose") continue;
      th += t.result.time;
      const double e = std::abs(t.result.final_heading_error) * 180.0 / kPi;
      emean += e;
      emax = std::max(emax, e);
      turns += t.result.turns;
    }
    tp /= std::max(1, okp);
    th /= std::max(1, okh);
    std::snprintf(
        buf, sizeof buf, "| %s | %s | %s | %.0f | %.1f | %.1f | %.2f | %.1f / %.1f | %.1f |\n",
        label(o).c_str(), percent(okp, np).c_str(), percent(okh, nh).c_str(), worst, tp, th,
        tp > 0 ? th / tp : 0.0, emean / std::max(1, okh), emax, turns / std::max(1, okh));
    md += buf;
  }
  return md;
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

std::string transfer_markdown(const std::vector<TransferOutcome>& results) {
  size_t n = 0;
  for (const auto& r : results) n = std::max(n, r.adapting.size());
  std::string md = "| object | strategy of | frozen % | adapting % |";
  for (size_t b = 0; b < n; b += 20)
    md += " " + std::to_string(b + 1) + "-" + std::to_string(std::min(n, b + 20)) + " |";
  md += " deliveries to 95 % | samples before / after |\n|---|---|---|---|";
  for (size_t b = 0; b < n; b += 20) md += "---|";
  md += "---|---|\n";
  auto ok = [](const std::vector<TrialOutcome>& v, size_t from, size_t to) {
    int k = 0;
    for (size_t i = from; i < to && i < v.size(); ++i) k += v[i].result.success();
    return k;
  };
  for (const auto& r : results) {
    std::string source = label(r.source);  // a strategy key: "NAME@active" for an active one
    if (source.ends_with("@active")) source = source.substr(0, source.size() - 7) + " (active)";
    md += "| " + label(r.target) + " | " + source + " | " +
          percent(ok(r.frozen, 0, r.frozen.size()), static_cast<int>(r.frozen.size())) + " | " +
          percent(ok(r.adapting, 0, r.adapting.size()), static_cast<int>(r.adapting.size())) + " |";
    for (size_t b = 0; b < n; b += 20) {
      const size_t e = std::min(r.adapting.size(), b + 20);
      md += " " + (b < e ? percent(ok(r.adapting, b, e), static_cast<int>(e - b)) : "-") + " |";
    }
    md += " " +
          (r.to_95 > 0 ? std::to_string(r.to_95)
                       : "not within " + std::to_string(r.adapting.size())) +
          " | " + std::to_string(r.samples_before) + " / " + std::to_string(r.samples_after) +
          " |\n";
  }
  return md;
}

std::vector<HeadingCurve> heading_curves(const std::vector<TrialOutcome>& trials) {
  std::vector<HeadingCurve> out;
  for (const auto& o : ordered(trials, &TrialSpec::object)) {
    std::vector<const std::vector<double>*> runs;
    for (const auto& t : trials)
      if (t.spec.object == o && !t.result.heading_errors.empty())
        runs.push_back(&t.result.heading_errors);
    if (runs.empty()) continue;
    std::vector<size_t> lengths;
    for (const auto* r : runs) lengths.push_back(r->size());
    std::sort(lengths.begin(), lengths.end());
    const size_t end = lengths[std::min(lengths.size() - 1, lengths.size() * 9 / 10)];
    HeadingCurve c{o, {}};
    std::vector<double> at(runs.size());
    for (size_t s = 0; s < end; ++s) {
      for (size_t i = 0; i < runs.size(); ++i)
        at[i] = std::abs((*runs[i])[std::min(s, runs[i]->size() - 1)]);
      // The lower median of an even count: a value some trial had, not a mean of two.
      std::nth_element(at.begin(), at.begin() + (at.size() - 1) / 2, at.end());
      c.median.push_back(at[(at.size() - 1) / 2]);
    }
    out.push_back(std::move(c));
  }
  return out;
}

std::string learning_markdown(const std::vector<TrialOutcome>& trials) {
  const auto objects = ordered(trials, &TrialSpec::object);
  std::set<int> counts;
  for (const auto& t : trials) counts.insert(t.spec.samples);
  // One column per object, or per object and collection when both are there.
  const auto methods = ordered(trials, &TrialSpec::method);
  const bool both = methods.size() > 1;
  std::string md = "| samples |";
  for (const auto& o : objects)
    for (const auto& m : methods)
      md += " " + label(o) + (both ? (m == "active" ? " active" : " random") : "") + " |";
  md += "\n|---|";
  for (size_t i = 0; i < objects.size() * methods.size(); ++i) md += "---|";
  md += "\n";
  for (int c : counts) {
    md += "| " + std::to_string(c) + " |";
    for (const auto& o : objects)
      for (const auto& m : methods) {
        int ok = 0, n = 0;
        for (const auto& t : trials)
          if (t.spec.object == o && t.spec.samples == c && t.spec.method == m) {
            ++n;
            ok += t.result.success();
          }
        md += " " + percent(ok, n) + " |";
      }
    md += "\n";
  }
  return md;
}

namespace {
const char* method_title(const std::string& m) {
  return m == "planned" ? "planned" : m == "learned" ? "straight" : m.c_str();
}
double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1,
                    static_cast<size_t>(q * static_cast<double>(v.size() - 1) + 0.5))];
}
std::string fixed(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}
}  // namespace

std::string obstacles_markdown(const std::vector<TrialOutcome>& trials) {
  const auto scenes = ordered(trials, &TrialSpec::scene);
  const auto objects = ordered(trials, &TrialSpec::object);
  const auto methods = ordered(trials, &TrialSpec::method);
  auto starts = ordered(trials, &TrialSpec::start);
  std::sort(starts.begin(), starts.end());
  std::string md;
  for (const auto& sc : scenes) {
    md += "### " + sc + "\n\nSuccess (%) per start; per object: ";
    for (size_t i = 0; i < methods.size(); ++i)
      md += std::string(i ? " | " : "") + method_title(methods[i]);
    md += ".\n\n";
    for (size_t b = 0; b < objects.size(); b += 3) {
      const size_t e = std::min(objects.size(), b + 3);
      md += "| start |";
      for (size_t i = b; i < e; ++i)
        for (const auto& m : methods) md += " " + label(objects[i]) + " " + method_title(m) + " |";
      md += "\n|---|";
      for (size_t i = b; i < e; ++i)
        for (size_t k = 0; k < methods.size(); ++k) md += "---|";
      md += "\n";
      for (const auto& st : starts) {
        md += "| " + st + " |";
        for (size_t i = b; i < e; ++i)
          for (const auto& m : methods) {
            int ok = 0, n = 0;
            for (const auto& t : trials)
              if (t.spec.scene == sc && t.spec.object == objects[i] && t.spec.start == st &&
                  t.spec.method == m) {
                ++n;
                ok += t.result.success();
              }
            md += " " + percent(ok, n) + " |";
          }
        md += "\n";
      }
      md += "\n";
    }
    md +=
        "| method | trials | success % | worst cell % | success within 480 s % | touching % of "
        "successes | mean time of successes (s) | pushes | re-plans | robot plans | outcomes "
        "other than success | planning p50 / p95 / max (ms) |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& m : methods) {
      int n = 0, ok = 0, ok480 = 0, touching = 0, pushes = 0, replans = 0, robot_plans = 0;
      double time = 0.0;
      std::map<std::string, int> other;
      std::map<std::pair<std::string, std::string>, std::pair<int, int>> cells;
      std::vector<double> ms;
      for (const auto& t : trials) {
        if (t.spec.scene != sc || t.spec.method != m) continue;
        ++n;
        auto& cell = cells[{t.spec.object, t.spec.start}];
        ++cell.second;
        pushes += t.result.pushes;
        replans += t.result.replans;
        robot_plans += t.result.robot_plans;
        ms.insert(ms.end(), t.result.plan_ms.begin(), t.result.plan_ms.end());
        if (t.result.success()) {
          ++ok;
          ++cell.first;
          time += t.result.time;
          ok480 += t.result.time <= 480.0;  // the paper's limit
          touching += t.result.touch_time > 0.0;
        } else {
          ++other[outcome_name(t.result.outcome)];
        }
      }
      int worst = 100;
      for (const auto& [key, c] : cells)
        worst = std::min(worst, static_cast<int>(std::lround(100.0 * c.first / c.second)));
      std::string others;
      for (const auto& [name, count] : other)
        others += (others.empty() ? "" : ", ") + name + " " + std::to_string(count);
      md += "| " + std::string(method_title(m)) + " | " + std::to_string(n) + " | " +
            percent(ok, n) + " | " + std::to_string(worst) + " | " + percent(ok480, n) + " | " +
            percent(touching, ok) + " | " + (ok ? fixed(time / ok, 1) : "-") + " | " +
            fixed(n ? 1.0 * pushes / n : 0, 1) + " | " + fixed(n ? 1.0 * replans / n : 0, 2) +
            " | " + fixed(n ? 1.0 * robot_plans / n : 0, 2) + " | " +
            (others.empty() ? "-" : others) + " | " +
            (ms.empty() ? "-"
                        : fixed(quantile(ms, 0.5), 1) + " / " + fixed(quantile(ms, 0.95), 1) +
                              " / " + fixed(*std::max_element(ms.begin(), ms.end()), 1)) +
            " |\n";
    }
    md += "\n";
  }
  return md;
}

}  // namespace pushbench
