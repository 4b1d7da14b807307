#include "engine/control/manoeuvre.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "engine/core/polygon.h"
#include "tests/test_util.h"

namespace pushbench {
namespace {

/// Walks round `c` to `target` (rad) as the delivery walks; how far (m) the robot's centre came
/// past the table's edge at most, every tick; none when the walk failed.
std::optional<double> walk_past_edge(Rig& rig, const BoundAllCircle& c, double target) {
  const Vec2 half = rig.scene().table_size * 0.5;
  double beyond = -1.0;
  rig.set_tick_observer([&](const Rig& r) {
    const Vec2 p = r.world().robot_pose().p;
    beyond = std::max(beyond, std::max(std::abs(p.x) - half.x, std::abs(p.y) - half.y));
  });
  WalkOptions walk;
  walk.separate_step_out = walk.exact_end = false;
  const bool walked = walk_bound_all_circle(rig, c, target, walk);
  rig.set_tick_observer(nullptr);
  if (!walked) return std::nullopt;
  return beyond;
}

// The bound-all circle as the delivery draws it (robot radius + object radius + 3 cm).
BoundAllCircle circle_of(const SceneDef& scene, const ObjectDef& o, Vec2 marker_W) {
  return {marker_W, scene.robot.radius + o.marker_bounding_radius() + 0.03};
}

TEST(Manoeuvre, TheWalkRadiusIsTheCirclesWhereItIsOnTheTableAndTheEdgesWhereItIsNot) {
  const SceneDef scene = test::scene("fig10");  // 1.8 x 1.3 m
  const Rig rig(scene, test::object("L-shape"), scene.start, 1);
  const BoundAllCircle c{{0.40, -0.50}, 0.30};
  // Up and left the circle is on the table.
  EXPECT_DOUBLE_EQ(walk_radius(rig, c, 0.5 * kPi), 0.30);
  EXPECT_DOUBLE_EQ(walk_radius(rig, c, kPi), 0.30);
  // Straight down it would be 15 cm past the edge: the walk keeps 2 cm inside it.
  const double keep = kOnTable + kWalkSpare;
  EXPECT_NEAR(keep, 0.02, 1e-12);
  EXPECT_NEAR(walk_radius(rig, c, -0.5 * kPi), 0.15 - keep, 1e-12);
  // Down and to the left, along the same edge line.
  EXPECT_NEAR(walk_radius(rig, c, -0.75 * kPi), (0.15 - keep) * std::sqrt(2.0), 1e-12);
  // A centre by the edge: never less than the robot's radius.
  EXPECT_DOUBLE_EQ(walk_radius(rig, {{0.0, -0.63}, 0.3}, -0.5 * kPi), scene.robot.radius);
}

// Placement with the camera, seed 9, L-shape #9 (and scissors #5 the same way): the object 14
// cm from the bottom edge, the robot on its left, the stance below and left of it on the table
// but its point on the bound-all circle 11 cm past the edge. The walk round the circle took the
// robot there, out of the camera's view, and the trial ended tracking_lost.
TEST(Manoeuvre, TheWalkRoundTheCircleKeepsToTheTableWhereTheCircleLeavesIt) {
  const SceneDef scene = test::scene("fig10");
  const ObjectDef o = test::object("L-shape");
  const Pose2 X_WO{{0.419, -0.513}, 0.0};  // the marker as the trial had it, its arm up
  const BoundAllCircle c = circle_of(scene, o, X_WO.p);
  StartPose start;
  start.object = X_WO * o.X_BO().inverse();
  start.robot = c.centre + unit(0.95 * kPi) * c.radius;
  Rig rig(scene, o, start, 9);
  const double target = std::atan2(-0.243, -0.185);  // rad: where the trial's walk went
  const Vec2 half = scene.table_size * 0.5;
  ASSERT_LT(c.centre.y + std::sin(target) * c.radius, -half.y - 0.05);  // 5 cm past the edge
  const std::optional<double> past = walk_past_edge(rig, c, target);
  ASSERT_TRUE(past);
  const double beyond = *past;  // m the robot's centre came past the edge, at most
  const SettledPoses s = rig.settle();
  EXPECT_LT(beyond, 0.0) << "the robot's centre was " << beyond << " m past the edge";
  // It ended by the edge on the ray through its target. Between the object and the edge the
  // walk may touch the object (its outline is not known, only its bounding radius), but only
  // to push it away from the edge.
  const Vec2 end = c.centre + unit(target) * walk_radius(rig, c, target);
  EXPECT_LT(norm(s.X_WR.p - end), 0.03);
  auto edge_gap = [&](const Pose2& X) {  // m from the outline to the table's edge
    double gap = 1e9;
    for (Vec2 v : transformed(o.marker_footprint(), X)) gap = std::min(gap, scene.inside_table(v));
    return gap;
  };
  EXPECT_GE(edge_gap(s.X_WO), edge_gap(X_WO) - 0.002);
}

// A robot well outside the circle where the circle runs off the table's edge: the steering
// closes on the circle slowly (5 per metre), and drove on past the edge along its tangent
// before it got there. Nothing of the wanted heading may carry it further past the keep line.
TEST(Manoeuvre, ARobotClosingOnTheCircleFromOutsideIsKeptToTheTable) {
  const SceneDef scene = test::scene("fig10");  // 1.8 x 1.3 m
  const ObjectDef o = test::object("L-shape");
  const Vec2 half = scene.table_size * 0.5;
  for (const double out : {0.03, 0.06, 0.09, 0.12}) {  // m outside the circle at the start
    const BoundAllCircle c{{0.0, -0.45}, 0.25};
    ASSERT_LT(c.centre.y - c.radius, -half.y);  // the circle runs off the bottom edge
    StartPose start;
    start.object = Pose2{{0.0, -0.45}, 0.0} * o.X_BO().inverse();
    start.robot = c.centre + unit(-0.15 * kPi) * (c.radius + out);
    Rig rig(scene, o, start, 3);
    const std::optional<double> past = walk_past_edge(rig, c, -0.85 * kPi);
    ASSERT_TRUE(past);
    const double beyond = *past;  // m the robot's centre came past the edge, at most
    // Its centre keeps kOnTable inside the edge, as at its stances.
    EXPECT_LT(beyond, -kOnTable) << "from " << out << " m outside: " << beyond
                                 << " m past the edge";
    // And it got round: below and left of the centre.
    const Vec2 end = rig.settle().X_WR.p;
    EXPECT_LT(end.x, c.centre.x - 0.1) << out;
  }
}

}  // namespace
}  // namespace pushbench
