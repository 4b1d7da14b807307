// Pushing physics against expectations that do not come from the simulator itself.
#include <gtest/gtest.h>

#include "engine/sim/world.h"
#include "tests/test_util.h"

namespace pushbench {
namespace {

constexpr double kSpeed = 0.05;  // m/s

/// World with the object body at the origin and the robot at (x, y) heading +x.
World make_world(const ObjectDef& o, Vec2 robot) {
  const SceneDef s = test::quiet_scene();
  StartPose st;
  st.object = {{0.0, 0.0}, 0.0};
  st.robot = robot;
  st.robot_heading = 0.0;
  return World(s, o, st);
}

/// Drives the robot straight at kSpeed for `distance` (m).
void drive(World& w, double distance) {
  const Vec2 p0 = w.robot_pose().p;
  w.set_robot_command(kSpeed, 0.0);
  while (norm(w.robot_pose().p - p0) < distance) w.step();
  w.set_robot_command(0.0, 0.0);
}

TEST(PushPhysics, CentrePushOfDiskTranslatesWithoutRotation) {
  World w = make_world(test::object("disk"), {-0.20, 0.0});
  drive(w, 0.25);
  const Pose2 X = w.object_body_pose();
  EXPECT_GT(X.p.x, 0.10);  // it was pushed
  EXPECT_LT(std::abs(rad2deg(X.theta)), 1.0);
  EXPECT_LT(std::abs(rad2deg(std::atan2(X.p.y, X.p.x))), 1.0);  // along the push
}

TEST(PushPhysics, OffCentrePushRotatesAwayFromThePusher) {
  // Pushing +x above the centre turns the object clockwise; below, counter-clockwise.
  for (double y : {0.03, -0.03}) {
    World w = make_world(test::object("box"), {-0.16, y});
    drive(w, 0.10);
    const double th = w.object_body_pose().theta;
    EXPECT_GT(std::abs(th), deg2rad(2.0)) << y;
    EXPECT_EQ(th<0.0, y> 0.0) << "y=" << y << " theta=" << th;
  }
}

TEST(PushPhysics, ObjectStopsWithinOneMillimetreOnceRobotStops) {
  for (const char* name : {"box", "L-shape", "irregular"}) {
    const ObjectDef o = test::object(name);
    World w = make_world(o, {-0.25, 0.01});
    drive(w, 0.20);
    ASSERT_GT(norm(w.object_velocity()), 0.01) << name << " was not being pushed";
    const Vec2 at_stop = w.object_com();
    for (int i = 0; i < 240; ++i) w.step();
    EXPECT_LT(norm(w.object_com() - at_stop), 0.001) << name;
    EXPECT_LT(norm(w.object_velocity()), 1e-9) << name;  // at rest up to round-off
    // Quasi-static: travel is close to the analytic stopping distance v^2 / (2 mu g).
    EXPECT_LT(norm(w.object_com() - at_stop), 2 * kSpeed * kSpeed / (2 * o.ground_friction * 9.81));
  }
}

/// Quasi-static sticking-contact solution (docs/DESIGN.md section 4) on an independent fine grid:
/// the rotation rate w (rad/s) for which the ground friction moment about the contact point
/// vanishes while the contact point moves with the pusher.
double analytic_rotation_per_metre(double a, double b, Vec2 contact, double speed) {
  const int nx = 200, ny = 100;
  auto moment = [&](double w) {
    const Vec2 v_com = Vec2{speed, 0.0} - cross(w, contact);  // v_c = v_com + w x (c - com)
    double M = 0.0;
    for (int i = 0; i < nx; ++i)
      for (int j = 0; j < ny; ++j) {
        const Vec2 q{-a / 2 + (i + 0.5) * a / nx, -b / 2 + (j + 0.5) * b / ny};
        const Vec2 u = v_com + cross(w, q);
        const Vec2 f = -normalized(u);
        M += cross(q - contact, f);
      }
    return M;
  };
  double lo = -20.0, hi = 20.0;
  const bool lo_positive = moment(lo) > 0.0;
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    ((moment(mid) > 0.0) == lo_positive ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi) / speed;
}

TEST(PushPhysics, OffCentreBoxPushMatchesQuasiStaticAnalyticWithinFivePercent) {
  const double expected = analytic_rotation_per_metre(0.20, 0.10, {-0.10, 0.03}, kSpeed);
  EXPECT_NEAR(expected, -2.14,
              0.02);  // the founding design's figure, as a check on the oracle itself
  World w = make_world(test::object("box"), {-0.16, 0.03});
  w.set_robot_command(kSpeed, 0.0);
  while (!w.robot_touches_object()) w.step();
  for (int i = 0; i < 6; ++i) w.step();  // let the contact establish
  const double th0 = w.object_body_pose().theta;
  const Vec2 r0 = w.robot_pose().p;
  while (norm(w.robot_pose().p - r0) < 0.01) w.step();
  const double measured = (w.object_body_pose().theta - th0) / norm(w.robot_pose().p - r0);
  std::printf("rotation per metre pushed: simulated %.3f, analytic %.3f rad/m\n", measured,
              expected);
  EXPECT_NEAR(measured, expected, 0.05 * std::abs(expected));
}

}  // namespace
}  // namespace pushbench
