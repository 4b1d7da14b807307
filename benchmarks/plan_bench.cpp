// Planning the object's way (engine/plan) on the planner tests' hand-made cases: wall time per
// query, one core. The count of planner iterations, not time, bounds a query, so each figure is
// the cost of one deterministic answer.
#include <benchmark/benchmark.h>

#include "engine/plan/planner.h"

namespace {

using namespace pushbench;

Polygon rect(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

PlanRequest base(Polygon footprint, Pose2 start, Vec2 goal, std::vector<Polygon> obstacles) {
  PlanRequest r;
  r.footprint = std::move(footprint);
  r.start = start;
  r.goal = goal;
  r.obstacles = std::move(obstacles);
  r.clearance = 0.02;
  return r;
}

void run(benchmark::State& state, const PlanRequest& r) {
  PlanStatus last = PlanStatus::kNoPath;
  for (auto _ : state) last = plan_object_path(r).status;
  state.SetLabel(plan_status_name(last));
}

void BM_PlanFreeTable(benchmark::State& s) {
  run(s, base(rect(-0.05, -0.05, 0.05, 0.05), {{-0.5, -0.3}, 0.0}, {0.5, 0.3}, {}));
}
void BM_PlanDetourRoundABox(benchmark::State& s) {
  run(s, base(rect(-0.05, -0.05, 0.05, 0.05), {{-0.5, 0.0}, 0.0}, {0.5, 0.0},
              {rect(-0.15, -0.15, 0.15, 0.15)}));
}
void BM_PlanGapPassableTurned(benchmark::State& s) {
  run(s, base(rect(-0.15, -0.03, 0.15, 0.03), {{-0.5, 0.0}, 0.5 * kPi}, {0.5, 0.0},
              {rect(-0.01, -0.65, 0.01, -0.07), rect(-0.01, 0.07, 0.01, 0.65)}));
}
void BM_PlanRoundAThinWall(benchmark::State& s) {
  run(s, base(rect(-0.03, -0.03, 0.03, 0.03), {{-0.3, 0.0}, 0.0}, {0.3, 0.0},
              {rect(-0.002, -0.45, 0.002, 0.65)}));
}
void BM_PlanNoPath3000Iterations(benchmark::State& s) {
  PlanRequest r = base(rect(-0.06, -0.06, 0.06, 0.06), {{-0.5, 0.0}, 0.0}, {0.5, 0.0},
                       {rect(-0.01, -0.65, 0.01, -0.07), rect(-0.01, 0.07, 0.01, 0.65)});
  r.iterations = 3000;
  run(s, r);
}

}  // namespace

BENCHMARK(BM_PlanFreeTable)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanDetourRoundABox)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanGapPassableTurned)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanRoundAThinWall)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanNoPath3000Iterations)->Unit(benchmark::kMillisecond);
