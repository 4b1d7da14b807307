#include "engine/control/motion.h"

#include <gtest/gtest.h>

#include "tests/test_util.h"

namespace pushbench {
namespace {

TEST(Motion, ForwardTenCentimetresWithinTwoMillimetresUnderNoise) {
  const SceneDef s = test::scene();  // default tracking and actuation noise
  ASSERT_GT(s.tracking.position_noise, 0.0);
  ASSERT_GT(s.robot.actuation_noise, 0.0);
  const ObjectDef o = test::object("box");
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    Rig rig(s, o, s.start, seed);
    const Pose2 X0 = rig.world().robot_pose();
    const MoveResult m = move_forward(rig, -0.10);  // backward, away from the object
    const Pose2 X1 = rig.world().robot_pose();
    const double travelled = dot(X1.p - X0.p, unit(X0.theta));
    EXPECT_TRUE(m.reached) << seed;
    EXPECT_NEAR(travelled, -0.10, 0.002) << "seed " << seed;
    const MoveResult f = move_forward(rig, 0.10);
    EXPECT_TRUE(f.reached);
    EXPECT_NEAR(dot(rig.world().robot_pose().p - X1.p, unit(X1.theta)), 0.10, 0.002) << seed;
  }
}

TEST(Motion, AGuardStopsTheMoveShortOfItsTarget) {
  const SceneDef s = test::scene();
  const ObjectDef o = test::object("box");
  Rig rig(s, o, s.start, 3);
  const Pose2 X0 = rig.world().robot_pose();
  MotionParams p;
  int asked = 0;
  p.stop_if = [&] {
    ++asked;
    return dot(rig.state().X_WR.p - X0.p, unit(X0.theta)) < -0.04;
  };
  const MoveResult m = move_forward(rig, -0.15, p);  // backward, away from the object
  const double travelled = dot(rig.world().robot_pose().p - X0.p, unit(X0.theta));
  EXPECT_FALSE(m.reached);
  EXPECT_GT(asked, 10);  // every tick
  // Stopped within a tick or two (5 cm/s, 30 Hz, the tracking's delay) of the guard's 4 cm.
  EXPECT_LT(travelled, -0.04);
  EXPECT_GT(travelled, -0.055);
  EXPECT_NEAR(m.error, -0.15 - travelled, 0.003);
}

TEST(Motion, SpinNinetyDegreesWithinOneDegreeUnderNoise) {
  const SceneDef s = test::scene();
  const ObjectDef o = test::object("box");
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    Rig rig(s, o, s.start, seed);
    for (double target : {90.0, -90.0, 200.0}) {
      const double th0 = rig.world().robot_pose().theta;
      const MoveResult m = spin(rig, deg2rad(target));
      const double turned =
          rad2deg(wrap_angle(rig.world().robot_pose().theta - th0 - deg2rad(target)));
      EXPECT_TRUE(m.reached) << seed;
      EXPECT_NEAR(turned, 0.0, 1.0) << "seed " << seed << " target " << target;
    }
  }
}

TEST(Motion, OvershootIsCorrectedByMovingBack) {
  // Latency of 0.3 s and no prediction headroom at full speed: the coarse move overshoots and
  // the fine level has to come back.
  SceneDef s = test::quiet_scene();
  s.tracking.latency = 0.3;
  Rig rig(s, test::object("box"), s.start, 3);
  const Pose2 X0 = rig.world().robot_pose();
  MotionParams p;
  p.coarse_band = 0.0;  // stay at full speed until the target
  const MoveResult m = move_forward(rig, -0.20, p);
  EXPECT_TRUE(m.reached);
  EXPECT_NEAR(dot(rig.world().robot_pose().p - X0.p, unit(X0.theta)), -0.20, 0.002);
}

TEST(Motion, BlockedMoveTimesOutInsteadOfHanging) {
  SceneDef s = test::quiet_scene();
  s.obstacles.push_back({{-0.45, -0.2}, {-0.40, -0.2}, {-0.40, 0.2}, {-0.45, 0.2}});
  Rig rig(s, test::object("box"), s.start, 1);
  const double t0 = rig.time();
  const MoveResult m = move_forward(rig, -0.30);  // the wall is 5 cm behind the bumper
  EXPECT_FALSE(m.reached);
  EXPECT_GT(std::abs(m.error), 0.2);
  EXPECT_LT(rig.time() - t0, 0.30 / s.robot.fine_speed + 10.0);
}

}  // namespace
}  // namespace pushbench

namespace pushbench {
namespace {

TEST(Motion, StopHaltsAtOnceAndTheSettledPoseIsTheTruth) {
  const SceneDef s = test::scene();
  Rig rig(s, test::object("box"), s.start, 9);
  rig.command(-0.05, 0.0);
  for (int i = 0; i < 15; ++i) rig.tick();
  stop(rig);
  const Pose2 at_stop = rig.world().robot_pose();
  for (int i = 0; i < 10; ++i) rig.tick();
  EXPECT_EQ(norm(rig.world().robot_pose().p - at_stop.p), 0.0);
  EXPECT_LT(norm(rig.settle().X_WR.p - at_stop.p), 0.001);  // averaged noisy frames
}

}  // namespace
}  // namespace pushbench
