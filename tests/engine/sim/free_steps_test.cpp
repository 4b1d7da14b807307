// Steps where the robot drives alone (no Box2D step, WorldOptions::skip_free_steps) against the
// same runs stepped through Box2D every time.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "engine/sim/world.h"
#include "tests/test_util.h"

namespace pushbench {
namespace {

struct Trace {
  std::vector<Pose2> robot, object;  // after every step
  long steps = 0, free_steps = 0;
};

/// Steps a world built with or without free steps through `commands(step)` (v, omega) for
/// `n` steps, recording both bodies' poses.
Trace run(const SceneDef& scene, const ObjectDef& o, const StartPose& st, bool skip, int n,
          const std::function<std::pair<double, double>(int)>& commands) {
  WorldOptions wo;
  wo.skip_free_steps = skip;
  World w(scene, o, st, wo);
  Trace r;
  for (int i = 0; i < n; ++i) {
    if (i % 8 == 0) {
      const auto [v, om] = commands(i);
      w.set_robot_command(v, om);
    }
    w.step();
    r.robot.push_back(w.robot_pose());
    r.object.push_back(w.object_body_pose());
  }
  r.steps = w.steps();
  r.free_steps = w.free_steps();
  return r;
}

StartPose start(Vec2 robot, double heading) {
  StartPose st;
  st.object = {{0.0, 0.0}, 0.0};
  st.robot = robot;
  st.robot_heading = heading;
  return st;
}

TEST(FreeSteps, TheRobotAloneMovesBitForBitAsBox2DMovesIt) {
  const SceneDef s = test::quiet_scene();
  const ObjectDef o = test::object("L-shape");
  // Circles and turns on the spot half a metre from the object: never near it.
  auto cmd = [](int i) { return std::pair{0.05 * std::sin(0.01 * i), 1.5 * std::cos(0.013 * i)}; };
  const Trace a = run(s, o, start({0.5, 0.0}, 0.3), false, 4000, cmd);
  const Trace b = run(s, o, start({0.5, 0.0}, 0.3), true, 4000, cmd);
  EXPECT_EQ(a.free_steps, 0);
  EXPECT_GT(b.free_steps, 3900);  // all but the few before the object comes to rest
  for (size_t i = 0; i < a.robot.size(); ++i) {
    ASSERT_EQ(a.robot[i].p.x, b.robot[i].p.x) << "step " << i;
    ASSERT_EQ(a.robot[i].p.y, b.robot[i].p.y) << "step " << i;
    ASSERT_EQ(a.robot[i].theta, b.robot[i].theta) << "step " << i;
    ASSERT_EQ(a.object[i].p.x, b.object[i].p.x) << "step " << i;
  }
}

TEST(FreeSteps, APushAfterAFreeApproachMatchesBox2DAndTheLeaveIsFreeAgain) {
  const SceneDef s = test::quiet_scene();
  const ObjectDef o = test::object("box");
  const int hz = static_cast<int>(std::lround(1.0 / s.time_step));  // steps per second
  // 20 cm away, drive at the object for 8 s (4 cm of push), back off for 4 s, wait 2 s.
  auto cmd = [hz](int i) {
    return i < hz * 8    ? std::pair{0.05, 0.0}
           : i < hz * 12 ? std::pair{-0.05, 0.0}
                         : std::pair{0.0, 0.0};
  };
  double left = 1e9;
  for (Vec2 q : o.outline) left = std::min(left, q.x);
  const StartPose st = start({left - s.robot.radius - 0.2, 0.01}, 0.0);
  const Trace a = run(s, o, st, false, hz * 14, cmd);
  const Trace b = run(s, o, st, true, hz * 14, cmd);
  // The object was pushed, then rested: the free steps are the approach, the leave and the wait.
  ASSERT_GT(a.object.back().p.x, 0.03);
  EXPECT_GT(b.free_steps, hz * 6);
  // Identical but for the resting object's residual twist (under 1e-4 m/s) set to zero.
  for (size_t i = 0; i < a.robot.size(); ++i) {
    ASSERT_NEAR(a.robot[i].p.x, b.robot[i].p.x, 1e-6) << "step " << i;
    ASSERT_NEAR(a.robot[i].p.y, b.robot[i].p.y, 1e-6) << "step " << i;
    ASSERT_NEAR(a.object[i].p.x, b.object[i].p.x, 1e-6) << "step " << i;
    ASSERT_NEAR(a.object[i].p.y, b.object[i].p.y, 1e-6) << "step " << i;
    ASSERT_NEAR(a.object[i].theta, b.object[i].theta, 1e-5) << "step " << i;
  }
}

TEST(FreeSteps, TheRobotStopsAtAnObstacleAsItDoesInBox2D) {
  SceneDef s = test::quiet_scene();
  // A wall across the robot's way, 30 cm from its start.
  s.obstacles.push_back({{0.6, -0.3}, {0.65, -0.3}, {0.65, 0.3}, {0.6, 0.3}});
  const ObjectDef o = test::object("disk");
  auto cmd = [](int) { return std::pair{0.05, 0.0}; };
  const StartPose st = start({0.3, 0.0}, 0.0);
  const int hz = static_cast<int>(std::lround(1.0 / s.time_step));  // steps per second
  const Trace a = run(s, o, st, false, hz * 10, cmd);
  const Trace b = run(s, o, st, true, hz * 10, cmd);
  // 25 cm to the wall at 5 cm/s: 5 s, free but for the last few millimetres.
  EXPECT_GT(b.free_steps, hz * 4);
  // Pressed against the wall at the end, in both.
  EXPECT_LT(b.robot.back().p.x, 0.6 - s.robot.radius + 0.002);
  EXPECT_NEAR(a.robot.back().p.x, b.robot.back().p.x, 1e-5);
}

TEST(FreeSteps, ATorqueOnARestingObjectIsStillApplied) {
  const SceneDef s = test::quiet_scene();
  const ObjectDef o = test::object("box");
  World w(s, o, start({0.5, 0.0}, 0.0));
  for (int i = 0; i < 10; ++i) w.step();
  w.apply_object_torque(0.5);
  w.step();
  EXPECT_GT(std::abs(w.object_angular_velocity()), 0.0);
}

}  // namespace
}  // namespace pushbench
