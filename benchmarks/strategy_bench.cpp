// Regression query latency (brute force vs KD-tree), collection throughput, one delivery.
#include <benchmark/benchmark.h>

#include <chrono>

#include "engine/collect/collect.h"
#include "engine/control/scenario.h"
#include "engine/deliver/planned.h"
#include "engine/scene/assets.h"
#include "engine/strategy/regression.h"

namespace pushbench {
namespace {

std::vector<PushSample> random_samples(int n, uint64_t seed) {
  Rng rng(seed);
  std::vector<PushSample> d(n);
  for (auto& s : d) {
    s.p = {rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3)};
    s.r = {rng.uniform(-0.08, 0.08), rng.uniform(-0.08, 0.08)};
    s.s = {rng.uniform(-0.04, 0.04), rng.uniform(-0.04, 0.04)};
    s.dtheta = rng.uniform(-0.3, 0.3);
  }
  return d;
}

/// General-case query (k = 5 in (px, py, sx, sy)); argument: strategy size, backend.
void BM_GeneralQuery(benchmark::State& state) {
  const auto backend = state.range(1) ? SearchBackend::kKdTree : SearchBackend::kBruteForce;
  KernelRegression reg(random_samples(static_cast<int>(state.range(0)), 1), backend);
  Rng rng(2);
  std::vector<std::pair<Vec2, Vec2>> queries(1024);
  for (auto& q : queries)
    q = {{rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3)},
         {rng.uniform(-0.04, 0.04), rng.uniform(-0.04, 0.04)}};
  reg.general(queries[0].first, queries[0].second);  // build the index outside the loop
  size_t i = 0;
  for (auto _ : state) {
    const auto& q = queries[i++ & 1023];
    benchmark::DoNotOptimize(reg.general(q.first, q.second));
  }
  state.SetLabel(state.range(1) ? "kd-tree" : "brute force");
}
BENCHMARK(BM_GeneralQuery)
    ->ArgsProduct({{100, 1000, 10000, 100000, 1000000}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);

/// Special-case query (k = 5 in (sx, sy)).
void BM_SpecialQuery(benchmark::State& state) {
  const auto backend = state.range(1) ? SearchBackend::kKdTree : SearchBackend::kBruteForce;
  KernelRegression reg(random_samples(static_cast<int>(state.range(0)), 1), backend);
  Rng rng(3);
  reg.special({0.01, 0.0});
  for (auto _ : state)
    benchmark::DoNotOptimize(reg.special({rng.uniform(-0.04, 0.04), rng.uniform(-0.04, 0.04)}));
  state.SetLabel(state.range(1) ? "kd-tree" : "brute force");
}
BENCHMARK(BM_SpecialQuery)->ArgsProduct({{1000, 1000000}, {0, 1}})->Unit(benchmark::kMicrosecond);

/// Queries of a goal with a heading: the general case in (px, py, sx, sy, w dtheta) and the
/// special case in (sx, sy, w dtheta); argument: strategy size, backend.
void BM_TurnQuery(benchmark::State& state) {
  const auto backend = state.range(1) ? SearchBackend::kKdTree : SearchBackend::kBruteForce;
  KernelRegression reg(random_samples(static_cast<int>(state.range(0)), 1), backend);
  Rng rng(4);
  reg.general_turn({0, 0}, {0.01, 0}, 0.1);  // build both indexes outside the loop
  reg.special_turn({0.01, 0}, 0.1);
  for (auto _ : state) {
    const Vec2 p{rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3)},
        s{rng.uniform(-0.04, 0.04), rng.uniform(-0.04, 0.04)};
    const double dt = rng.uniform(-0.3, 0.3);
    benchmark::DoNotOptimize(reg.general_turn(p, s, dt));
    benchmark::DoNotOptimize(reg.special_turn(s, dt));
  }
  state.SetLabel(state.range(1) ? "kd-tree, general + special" : "brute force, general + special");
}
BENCHMARK(BM_TurnQuery)->ArgsProduct({{1000, 1000000}, {0, 1}})->Unit(benchmark::kMicrosecond);

/// 400 initial samples (Algorithm 1) of the setup's object from its default start.
/// The stepping a benchmark's second argument names: 0 Box2D every step at 240 Hz (before issue
/// 17), 1 free steps at 240 Hz, 2 free steps at 120 Hz (the lowest rate that keeps the fidelity
/// bounds, docs/RESULTS.md).
struct Stepping {
  double time_step;
  bool free;
  const char* label;
};
Stepping stepping(int64_t mode) {
  switch (mode) {
    case 0:
      return {1.0 / 240.0, false, "240 Hz, Box2D every step"};
    case 1:
      return {1.0 / 240.0, true, "240 Hz, free steps"};
    default:
      return {1.0 / 120.0, true, "120 Hz, free steps"};
  }
}
Setup with_stepping(Setup setup, const Stepping& st) {
  setup.scene.time_step = st.time_step;
  return setup;
}

CollectResult collect400(const Setup& setup_in, KernelRegression& reg, CollectParams& P,
                         bool active = false, int64_t mode = 1) {
  const Stepping st = stepping(mode);
  const Setup setup = with_stepping(setup_in, st);
  Rig rig(setup.scene, setup.object, setup.scene.start, 5,
          WorldOptions{.skip_free_steps = st.free});
  P = collect_params_for(setup.object);
  P.samples = 400;
  P.active = active;
  Rng rng(5);
  return collect_strategy(rig, reg, P, rng);
}

/// A 400-sample initial collection of the L-shape with the truth tracker.
/// First arg 1: the same with collect --active, whose walks to each chosen stance cost simulated
/// time per sample (on the real robot, time the operator waits). Second arg: the stepping.
void BM_Collect400(benchmark::State& state) {
  const Setup setup = load_setup("default", "L-shape");
  double sim = 0.0;
  int samples = 0;
  for (auto _ : state) {
    KernelRegression reg({});
    CollectParams P;
    const CollectResult r = collect400(setup, reg, P, state.range(0) != 0, state.range(1));
    sim += r.progress.sim_time;
    samples += r.progress.initial;
  }
  state.counters["samples_per_wall_s"] = benchmark::Counter(samples, benchmark::Counter::kIsRate);
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(sim, benchmark::Counter::kIsRate);
  state.counters["sim_s_per_sample"] = sim / std::max(1, samples);
  state.SetLabel(std::string(state.range(0) ? "active, " : "random, ") +
                 stepping(state.range(1)).label);
}
BENCHMARK(BM_Collect400)->ArgsProduct({{0, 1}, {0, 1, 2}})->Unit(benchmark::kSecond)->Iterations(2);

/// One learned delivery (fig10 start A to the goal) with a 400-sample strategy collected at the
/// same stepping (the arg, as BM_Collect400's second).
void BM_Delivery(benchmark::State& state) {
  const Stepping st = stepping(state.range(0));
  const Setup setup = with_stepping(load_setup("fig10", "L-shape"), st);
  KernelRegression strategy({});
  CollectParams P;
  collect400(setup, strategy, P, false, state.range(0));
  double sim = 0.0;
  int ok = 0;
  uint64_t seed = 1;
  for (auto _ : state) {
    state.PauseTiming();
    Rig rig(setup.scene, setup.object, setup.scene.start_named("A"), seed++,
            WorldOptions{.skip_free_steps = st.free});
    KernelRegression reg(strategy.samples());
    state.ResumeTiming();
    DeliveryRequest request = delivery_to(setup.scene.goal);
    request.object_radius = P.object_radius;
    const DeliveryResult r = deliver_learned(rig, reg, request);
    sim += r.time;
    ok += r.success();
  }
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(sim, benchmark::Counter::kIsRate);
  state.counters["success"] = benchmark::Counter(ok, benchmark::Counter::kAvgIterations);
  state.SetLabel(st.label);
}
BENCHMARK(BM_Delivery)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(10);

/// The same strategy delivered along the planner's way through the corridor scene's gap (start
/// C), against BM_Delivery/2 on the empty table in the same run: the planner's share of a
/// delivery's wall time (plans, re-plans, corridor checks every tick).
void BM_DeliveryPlannedCorridor(benchmark::State& state) {
  const Setup setup = load_setup("fig10", "L-shape");
  const SceneDef corridor = load_scene(resolve_asset("corridor", "scenes"));
  KernelRegression strategy({});
  CollectParams P;
  collect400(setup, strategy, P, false, 2);  // the scenes' stepping: 120 Hz, free steps
  double sim = 0.0, plan_ms = 0.0;
  int ok = 0;
  uint64_t seed = 1;
  for (auto _ : state) {
    state.PauseTiming();
    Rig rig(corridor, setup.object, corridor.start_named("C"), seed++);
    KernelRegression reg(strategy.samples());
    DeliveryRequest request = delivery_to(corridor.goal);
    request.object_radius = P.object_radius;
    request.options.time_limit = 1200.0;
    PlannedInputs in;
    in.footprint = setup.object.marker_footprint();
    in.planner = [&plan_ms](const PlanRequest& q) {
      const auto t0 = std::chrono::steady_clock::now();
      PlanResult p = plan_object_path(q);
      plan_ms +=
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      return p;
    };
    state.ResumeTiming();
    const DeliveryResult r = deliver_planned(rig, reg, request, in);
    sim += r.time;
    ok += r.success();
  }
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(sim, benchmark::Counter::kIsRate);
  state.counters["success"] = benchmark::Counter(ok, benchmark::Counter::kAvgIterations);
  state.counters["plan_ms_per_delivery"] =
      benchmark::Counter(plan_ms, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_DeliveryPlannedCorridor)->Unit(benchmark::kMillisecond)->Iterations(10);

}  // namespace
}  // namespace pushbench
