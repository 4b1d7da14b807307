// The world refuses what it cannot simulate from the start.
#include "engine/sim/world.h"

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "tests/test_util.h"

namespace pushbench {
namespace {

TEST(Validation, RobotStartOverlappingObjectIsRefused) {
  SceneDef s = test::scene();
  StartPose st = s.start;
  st.robot = {-0.12, 0.0};  // box half-length 0.10 + radius 0.05 > 0.12
  EXPECT_THROW(World(s, test::object("box"), st), InputError);
}

}  // namespace
}  // namespace pushbench
