// Planning the object's way (engine/plan) on the planner tests' hand-made cases: wall time per
// query, one core. The count of planner iterations, not time, bounds a query, so each figure is
// the cost of one deterministic answer.
#include <benchmark/benchmark.h>

#include "engine/plan/planner.h"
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

}  // namespace

BENCHMARK(BM_PlanFreeTable)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanDetourRoundABox)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanGapPassableTurned)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanRoundAThinWall)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanNoPath3000Iterations)->Unit(benchmark::kMillisecond);
