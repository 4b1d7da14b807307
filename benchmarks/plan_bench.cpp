// Planning the object's way (engine/plan) on the planner tests' hand-made cases: wall time per
// query, one core. The count of planner iterations, not time, bounds a query, so each figure is
// the cost of one deterministic answer.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>

#include "engine/deliver/planned.h"
#include "engine/plan/planner.h"
#include "engine/scene/assets.h"
#include "tests/engine/plan/plan_cases.h"

namespace {

using namespace pushbench;

using namespace plan_cases;

void run(benchmark::State& state, const PlanRequest& r) {
  PlanStatus last = PlanStatus::kNoPath;
  for (auto _ : state) last = plan_object_path(r).status;
  state.SetLabel(plan_status_name(last));
}

void BM_PlanFreeTable(benchmark::State& s) { run(s, free_table()); }
void BM_PlanDetourRoundABox(benchmark::State& s) { run(s, detour()); }
void BM_PlanGapPassableTurned(benchmark::State& s) { run(s, gap_passable_turned()); }
void BM_PlanRoundAThinWall(benchmark::State& s) { run(s, thin_wall()); }
void BM_PlanNoPath3000Iterations(benchmark::State& s) {
  PlanRequest r = gap_too_narrow();
  r.iterations = 3000;
  run(s, r);
}

/// The obstacle scenes' queries as a delivery asks them first: each paper object from each of
/// the starts A-F to the goal, with the planned delivery's clearances. Counters: the wall time
/// of a query, p50, p95 and max over the 36 (ms), and the queries that found a way. With
/// `spin`, as the delivery asks: first with the spin clearance in a quarter of the budget, then
/// (where that finds none) with the tight spin clearance in another quarter, then plainly, each
/// a query of its own.
void BM_PlanScene(benchmark::State& state, const char* scene_name, bool spin) {
  const SceneDef scene = load_scene(resolve_asset(scene_name, "scenes"));
  std::vector<PlanRequest> queries;
  for (const char* o :
       {"irregular", "irregular-corner", "L-shape", "wire-cutter", "scissors", "snake-shape"})
    for (const auto& [name, start] : scene.starts) {
      PlanRequest r;
      r.start = start.object * load_object(resolve_asset(o, "objects")).X_BO();
      r.goal = scene.goal;
      r.footprint = load_object(resolve_asset(o, "objects")).marker_footprint();
      r.table_size = scene.table_size;
      r.obstacles = scene.obstacles;
      r.start_ramp = kStartRamp;
      queries.push_back(r);
    }
  std::vector<double> ms;
  int found = 0, spun = 0, tight = 0;
  auto timed = [&ms](const PlanRequest& r) {
    const auto t0 = std::chrono::steady_clock::now();
    const bool ok = plan_object_path(r).found();
    ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    return ok;
  };
  for (auto _ : state) {
    ms.clear();
    found = spun = tight = 0;
    for (const PlanRequest& r : queries) {
      if (spin) {
        PlanRequest s = r;
        s.spin_clearance = kSpinClearance;
        s.iterations = r.iterations / 4;
        if (timed(s)) {
          ++found, ++spun;
          continue;
        }
        s.spin_clearance = kSpinClearanceTight;
        if (timed(s)) {
          ++found, ++tight;
          continue;
        }
      }
      found += timed(r);
    }
  }
  std::sort(ms.begin(), ms.end());
  auto at = [&](double q) { return ms[static_cast<size_t>(q * (ms.size() - 1) + 0.5)]; };
  state.counters["p50_ms"] = at(0.5);
  state.counters["p95_ms"] = at(0.95);
  state.counters["max_ms"] = ms.back();
  state.counters["found"] = found;
  if (spin) state.counters["spin_found"] = spun;
  if (spin) state.counters["tight_found"] = tight;
  state.counters["queries"] = static_cast<double>(queries.size());
}

}  // namespace

BENCHMARK_CAPTURE(BM_PlanScene, corridor, "corridor", false)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_PlanScene, l_turn, "l-turn", false)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_PlanScene, clutter, "clutter", false)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_PlanScene, narrow, "narrow", false)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_PlanScene, corridor_spin, "corridor", true)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_PlanScene, l_turn_spin, "l-turn", true)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_PlanScene, clutter_spin, "clutter", true)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_PlanScene, narrow_spin, "narrow", true)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK(BM_PlanFreeTable)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanDetourRoundABox)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanGapPassableTurned)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanRoundAThinWall)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanNoPath3000Iterations)->Unit(benchmark::kMillisecond);
