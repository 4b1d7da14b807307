#include <gtest/gtest.h>

#include "engine/control/scenario.h"
#include "tests/test_util.h"

namespace pushbench {
namespace {

uint64_t hash_after_random_pushes(uint64_t seed, int pushes, int* moved = nullptr) {
  const Setup setup = load_setup("default", "L-shape");
  Rig rig(setup.scene, setup.object, setup.scene.start, seed);
  Rng rng(seed);
  int n = 0;
  random_pushes(rig, pushes, rng, [&](const PushResult& r) { n += r.object_moved; });
  if (moved) *moved = n;
  return rig.trajectory_hash();
}

TEST(Determinism, SameSeedSameTrajectoryAfter200Pushes) {
  int moved = 0;
  const uint64_t a = hash_after_random_pushes(7, 200, &moved);
  const uint64_t b = hash_after_random_pushes(7, 200);
  const uint64_t c = hash_after_random_pushes(8, 200);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_GT(moved, 100);  // the pushes were real pushes, not misses
}

struct OpenLoopRun {
  uint64_t trajectory;       // fingerprint of the true poses
  std::vector<double> seen;  // tracked robot x, y, heading at every tick
};

// Drives a fixed command sequence, so the true motion depends on the actuation noise alone.
OpenLoopRun open_loop(uint64_t seed, int noise_stream) {
  Setup setup = load_setup("default", "L-shape");
  setup.scene.tracking.noise_stream = noise_stream;
  Rig rig(setup.scene, setup.object, setup.scene.start, seed);
  OpenLoopRun run;
  for (int i = 0; i < 90; ++i) {
    rig.command(0.05, i < 45 ? 0.4 : -0.4);
    rig.tick();
    const Pose2& R = rig.state().X_WR;
    run.seen.insert(run.seen.end(), {R.p.x, R.p.y, R.theta});
  }
  run.trajectory = rig.trajectory_hash();
  return run;
}

TEST(Determinism, NoiseStreamChangesOnlyTheTrackersNoise) {
  const OpenLoopRun base = open_loop(7, 0), again = open_loop(7, 0);
  const OpenLoopRun other = open_loop(7, 1), third = open_loop(7, 2), reseeded = open_loop(8, 0);
  EXPECT_EQ(base.seen, again.seen);
  // Another stream: the same true motion (same actuation noise), other tracking noise.
  EXPECT_EQ(base.trajectory, other.trajectory);
  EXPECT_EQ(base.trajectory, third.trajectory);
  EXPECT_NE(base.seen, other.seen);
  EXPECT_NE(other.seen, third.seen);
  EXPECT_NE(base.trajectory, reseeded.trajectory);  // a new seed changes the actuation noise too
  // Stream 0 is the seed's own split, so results recorded before streams existed still hold.
  Rng master(7);
  const uint64_t world = master.next(), tracker = master.next();
  EXPECT_EQ(split_rig_seed(7, 0).world, world);
  EXPECT_EQ(split_rig_seed(7, 0).tracker, tracker);
  EXPECT_EQ(split_rig_seed(7, 3).world, world);
  EXPECT_NE(split_rig_seed(7, 3).tracker, tracker);
}

}  // namespace
}  // namespace pushbench
