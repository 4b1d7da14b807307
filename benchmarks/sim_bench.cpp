// Physics throughput: steps per second per object, simulated seconds per wall second per push.
#include <benchmark/benchmark.h>

#include "engine/control/scenario.h"

namespace pushbench {
namespace {

const char* const kObjects[] = {"irregular", "irregular-corner", "L-shape", "wire-cutter",
                                "scissors",  "snake-shape",      "disk",    "box"};

/// Box2D step plus ground friction while the robot pushes the object at 5 cm/s.
void BM_PhysicsStep(benchmark::State& state) {
  const Setup setup = load_setup("default", kObjects[state.range(0)]);
  StartPose start = setup.scene.start;
  start.robot = {-0.25, 0.01};
  WorldOptions options;
  options.support_points = static_cast<int>(state.range(1));
  World world(setup.scene, setup.object, start, options);
  const Pose2 robot0 = world.robot_pose(), object0 = world.object_body_pose();
  world.set_robot_command(0.05, 0.0);
  long steps = 0;
  for (auto _ : state) {
    world.step();
    if (++steps % 2400 == 0) {  // every 10 simulated seconds, start the push again
      world.teleport_robot(robot0);
      world.teleport_object(object0);
    }
  }
  state.SetLabel(std::string(kObjects[state.range(0)]) + ", " +
                 std::to_string(world.footprint().points.size()) + " support points");
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.counters["sim_s_per_wall_s"] =
      benchmark::Counter(steps * setup.scene.time_step, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PhysicsStep)->ArgsProduct({benchmark::CreateDenseRange(0, 7, 1), {96}});
// The cost of the support points: scissors with fewer and more of them.
BENCHMARK(BM_PhysicsStep)->ArgsProduct({{4}, {16, 64, 256}});

/// A typical push (spin 20 degrees, forward 8 cm, settle) through the truth tracker.
void BM_TypicalPush(benchmark::State& state) {
  const Setup setup = load_setup("default", kObjects[state.range(0)]);
  double sim = 0.0;
  uint64_t seed = 1;
  for (auto _ : state) {
    state.PauseTiming();
    Rig rig(setup.scene, setup.object, setup.scene.start, seed++);
    const double t0 = rig.time();
    state.ResumeTiming();
    const PushResult r = execute_push(rig, deg2rad(20.0), 0.08);
    benchmark::DoNotOptimize(r.sample);
    sim += rig.time() - t0;
  }
  state.SetLabel(kObjects[state.range(0)]);
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(sim, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_TypicalPush)->Arg(2)->Arg(0)->Arg(6)->Unit(benchmark::kMillisecond);

/// Many pushes in a row (the collection workload): sim seconds per wall second.
void BM_RandomPushes(benchmark::State& state) {
  const Setup setup = load_setup("default", "L-shape");
  double sim = 0.0;
  for (auto _ : state) {
    Rig rig(setup.scene, setup.object, setup.scene.start, 11);
    Rng rng(11);
    random_pushes(rig, 50, rng);
    sim += rig.time();
  }
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(sim, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RandomPushes)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace pushbench
