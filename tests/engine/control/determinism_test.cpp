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

}  // namespace
}  // namespace pushbench
