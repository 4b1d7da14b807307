#include "engine/plan/planner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "engine/scene/object_def.h"
#include "tests/engine/plan/plan_cases.h"
#include "tests/test_util.h"

namespace pushbench {
namespace {

using namespace plan_cases;

/// Every pose along the path, at 2 mm, is valid: no wall was stepped over.
void expect_valid_all_along(const PlanRequest& r, const PlanResult& p) {
  ASSERT_GE(p.path.size(), 2u);
  for (size_t i = 0; i + 1 < p.path.size(); ++i) {
    const Pose2 a = p.path[i], b = p.path[i + 1];
    const int n = std::max(2, static_cast<int>(norm(b.p - a.p) / 0.002));
    for (int k = 0; k <= n; ++k) {
      const double t = static_cast<double>(k) / n;
      const Pose2 X{a.p + (b.p - a.p) * t, a.theta + wrap_angle(b.theta - a.theta) * t};
      ASSERT_TRUE(footprint_valid(r, X)) << "segment " << i << " at t = " << t;
    }
  }
  EXPECT_LT(norm(p.path.back().p - r.goal), 1e-9);
  EXPECT_LT(norm(p.path.front().p - r.start.p), 1e-9);
}

TEST(Planner, AFreeTableGivesTheStraightWay) {
  const PlanRequest r = free_table();
  const PlanResult p = plan_object_path(r);
  ASSERT_TRUE(p.found()) << p.why;
  EXPECT_NEAR(p.length, norm(r.goal - r.start.p), 1e-6);  // simplified to one segment
  expect_valid_all_along(r, p);
}

TEST(Planner, ABoxInTheWayIsGoneRoundWithTheClearance) {
  const PlanRequest r = detour();
  const PlanResult p = plan_object_path(r);
  ASSERT_TRUE(p.found()) << p.why;
  EXPECT_GT(p.length, 1.0 + 0.01);  // longer than the blocked straight metre
  EXPECT_LT(p.length, 1.6);         // and not a wander round the table
  EXPECT_GE(p.min_clearance, r.clearance - 1e-9);
  expect_valid_all_along(r, p);
}

TEST(Planner, AGapTooNarrowForAnyHeadingIsNoPath) {
  PlanRequest quick = gap_too_narrow();
  quick.iterations = 3000;
  const PlanResult p = plan_object_path(quick);
  EXPECT_EQ(p.status, PlanStatus::kNoPath) << plan_status_name(p.status);
  EXPECT_NE(p.why.find("3000 planner iterations"), std::string::npos) << p.why;
}

TEST(Planner, AGapPassableOnlyWhenTurnedIsPassedTurned) {
  // A 30 x 6 cm bar, started across the gap's direction: 6 cm + 2 x 2 cm fits the 14 cm gap only
  // with the bar along x.
  const PlanRequest r = gap_passable_turned();
  const PlanResult p = plan_object_path(r);
  ASSERT_TRUE(p.found()) << p.why;
  expect_valid_all_along(r, p);
  // Where the bar's centre crosses the wall it lies near x: its cut across the gap is
  // 6 cm / cos(a) + 2 cm x tan(a) (the wall's thickness), which with 2 x 2 cm of clearance fits
  // 14 cm only for headings a within about 43 degrees of x. It started at 90.
  for (size_t i = 0; i + 1 < p.path.size(); ++i) {
    const Pose2 a = p.path[i], b = p.path[i + 1];
    if ((a.p.x < 0.0) == (b.p.x < 0.0)) continue;
    const double t = -a.p.x / (b.p.x - a.p.x);
    const double heading = a.theta + wrap_angle(b.theta - a.theta) * t;
    EXPECT_LT(std::abs(std::sin(heading)), std::sin(deg2rad(45.0))) << "heading " << heading;
  }
}

TEST(Planner, AThinWallIsNotSteppedOver) {
  // A 4 mm wall with no gap but a long way round; the motion check's step stays below it.
  const PlanRequest r = thin_wall();
  const PlanResult p = plan_object_path(r);
  ASSERT_TRUE(p.found()) << p.why;
  EXPECT_LE(p.resolution, 0.002 + 1e-12);
  expect_valid_all_along(r, p);
  EXPECT_GT(p.length, 0.9);  // round the wall's open end at y = -0.45, not through it
}

TEST(Planner, BlockedStartsAndGoalsAreSaidSo) {
  const Polygon box = rect(-0.05, -0.05, 0.05, 0.05);
  const std::vector<Polygon> obstacle = {rect(0.3, -0.1, 0.5, 0.1)};
  PlanResult p = plan_object_path(request(box, {{-0.5, 0.0}, 0.0}, {0.4, 0.0}, obstacle));
  EXPECT_EQ(p.status, PlanStatus::kGoalBlocked);
  EXPECT_NE(p.why.find("does not fit at the goal"), std::string::npos) << p.why;
  p = plan_object_path(request(box, {{0.4, 0.0}, 0.0}, {-0.5, 0.0}, obstacle));
  EXPECT_EQ(p.status, PlanStatus::kStartBlocked);
  p = plan_object_path(request(box, {{0.0, 0.0}, 0.0}, {0.88, 0.0}, {}));  // off the table
  EXPECT_EQ(p.status, PlanStatus::kGoalBlocked);
}

TEST(Planner, ClearanceIsZeroWhenOverlappingAndExactOtherwise) {
  PlanRequest r = request(rect(-0.05, -0.05, 0.05, 0.05), {}, {}, {rect(0.1, -0.05, 0.2, 0.05)});
  EXPECT_NEAR(footprint_clearance(r, {{0.0, 0.0}, 0.0}), 0.05, 1e-12);
  EXPECT_EQ(footprint_clearance(r, {{0.1, 0.0}, 0.0}), 0.0);
  EXPECT_EQ(footprint_clearance(r, {{0.15, 0.0}, 0.3}), 0.0);  // inside: no edge crossing
  // Crossed like a plus sign: no vertex of either inside the other, only edges crossing.
  PlanRequest bar = request(rect(-0.2, -0.01, 0.2, 0.01), {}, {}, {rect(-0.01, -0.2, 0.01, 0.2)});
  EXPECT_EQ(footprint_clearance(bar, {{0.0, 0.0}, 0.0}), 0.0);
  // Vertex to edge both ways: the obstacle's corner nearest the footprint's edge, and a turned
  // footprint's corner nearest the obstacle's edge.
  EXPECT_NEAR(footprint_clearance(r, {{0.0, 0.2}, 0.0}), std::hypot(0.05, 0.1), 1e-12);
  EXPECT_NEAR(footprint_clearance(r, {{0.0, 0.0}, 0.25 * kPi}), 0.1 - 0.05 * std::sqrt(2.0), 1e-12);
  EXPECT_TRUE(std::isinf(footprint_clearance(request(r.footprint, {}, {}, {}), {})));
}

TEST(Planner, AnObjectAgainstAWallIsLedOffItWithTheRamp) {
  // The box touches the wall's face; without a ramp its start lacks the clearance.
  const std::vector<Polygon> wall = {rect(0.0, -0.65, 0.02, 0.3)};
  PlanRequest r = request(rect(-0.05, -0.05, 0.05, 0.05), {{-0.05, 0.0}, 0.0}, {0.4, 0.0}, wall);
  r.clearance = 0.1;
  EXPECT_EQ(plan_object_path(r).status, PlanStatus::kStartBlocked);
  r.start_ramp = 0.5;
  const PlanResult p = plan_object_path(r);
  ASSERT_TRUE(p.found()) << p.why;
  // Away from the wall first: by 20 cm of the way the full clearance holds again.
  for (size_t i = 1; i < p.path.size(); ++i)
    if (norm(p.path[i].p - r.start.p) > 0.2) {
      EXPECT_GE(footprint_clearance(r, p.path[i]), r.clearance - 1e-9) << "pose " << i;
    }
  EXPECT_GT(p.path.back().p.x, 0.02);  // and round the wall's end to the goal beyond it
}

TEST(Planner, AGoalBesideAWallIsApproachedWithTheGoalClearanceAndTheWayKeepsItsOwn) {
  // A 10 cm box to lie 4 cm from a wall's face, with 10 cm of clearance asked of the way.
  const std::vector<Polygon> wall = {rect(0.3, -0.4, 0.34, 0.4)};
  PlanRequest r = request(rect(-0.05, -0.05, 0.05, 0.05), {{-0.5, 0.0}, 0.0}, {0.21, 0.0}, wall);
  r.clearance = 0.10;
  r.edge_clearance = 0.10;
  EXPECT_FALSE(goal_relaxed(r));  // none asked for
  EXPECT_EQ(plan_object_path(r).status, PlanStatus::kGoalBlocked);
  r.goal_clearance = 0.02;
  EXPECT_TRUE(goal_relaxed(r));
  const PlanResult p = plan_object_path(r);
  ASSERT_TRUE(p.found()) << p.why;
  EXPECT_LT(norm(p.path.back().p - r.goal), 1e-9);
  EXPECT_NEAR(footprint_clearance(r, p.path.back()), 0.04, 1e-9);  // 0.3 - 0.21 - 0.05
  // The ramp: what is asked grows by 0.5 m per m from the goal's 2 cm, so that 16 cm from the
  // goal the whole 10 cm holds; densely checked along the way.
  for (size_t i = 0; i + 1 < p.path.size(); ++i)
    for (int k = 0; k <= 50; ++k) {
      const Pose2 a = p.path[i], b = p.path[i + 1];
      const Pose2 X{a.p + (b.p - a.p) * (k / 50.0),
                    a.theta + wrap_angle(b.theta - a.theta) * k / 50.0};
      const double asked = std::min(r.clearance, 0.02 + 0.5 * norm(X.p - r.goal));
      EXPECT_GE(footprint_clearance(r, X), asked - 1e-6) << "segment " << i << " at " << k;
    }
  // A goal with room keeps the full clearance everywhere: the relaxation is not asked.
  r.goal = {0.0, 0.0};
  EXPECT_FALSE(goal_relaxed(r));
  // And a goal with less than the goal clearance is still blocked, saying with how much.
  r.goal = {0.24, 0.0};  // 1 cm from the wall
  const PlanResult q = plan_object_path(r);
  EXPECT_EQ(q.status, PlanStatus::kGoalBlocked);
  EXPECT_NE(q.why.find("20 mm clear of the walls, boxes and the table's edge"), std::string::npos)
      << q.why;
}

TEST(Planner, ADeadEndBetweenTheStartAndTheGoalIsGoneRound) {
  // A U of walls open towards the start, the goal behind its closed end: the straight way leads
  // into the pocket, the way must leave it and go round its outside.
  const std::vector<Polygon> u = {rect(-0.1, -0.3, 0.3, -0.26), rect(-0.1, 0.26, 0.3, 0.3),
                                  rect(0.26, -0.3, 0.3, 0.3)};
  PlanRequest r = request(rect(-0.05, -0.05, 0.05, 0.05), {{-0.6, 0.0}, 0.0}, {0.6, 0.0}, u);
  r.clearance = 0.06;
  r.edge_clearance = 0.06;
  r.iterations = 50000;
  const PlanResult p = plan_object_path(r);
  ASSERT_TRUE(p.found()) << p.why;
  expect_valid_all_along(r, p);
  // Round the U's outside: somewhere the way passes beyond its side walls.
  double widest = 0.0;  // m, |y| reached
  for (const Pose2& X : p.path) widest = std::max(widest, std::abs(X.p.y));
  EXPECT_GT(widest, 0.3 + 0.05 + r.clearance - 1e-6);
  EXPECT_LT(p.length, 2.2);  // not a wander round the table
}

TEST(Planner, TheSameRequestGivesTheSamePathWhateverRanBefore) {
  const PlanRequest r = detour();
  const PlanResult a = plan_object_path(r);
  // Other queries in between, in another thread, draw from OMPL's process-wide generators.
  std::thread other([] {
    for (int i = 0; i < 3; ++i) plan_object_path(gap_passable_turned());
  });
  other.join();
  const PlanResult b = plan_object_path(r);
  ASSERT_TRUE(a.found());
  ASSERT_EQ(a.path.size(), b.path.size());
  for (size_t i = 0; i < a.path.size(); ++i) {
    EXPECT_EQ(a.path[i].p.x, b.path[i].p.x);
    EXPECT_EQ(a.path[i].p.y, b.path[i].p.y);
    EXPECT_EQ(a.path[i].theta, b.path[i].theta);
  }
  PlanRequest other_seed = r;
  other_seed.seed = 2;
  EXPECT_NE(plan_object_path(other_seed).path[1].p.x, a.path[1].p.x);  // the seed matters
}

TEST(Planner, TheTablesEdgeKeepsItsOwnClearance) {
  PlanRequest r = request(rect(-0.05, -0.05, 0.05, 0.05), {}, {}, {});
  r.edge_clearance = 0.1;
  EXPECT_FALSE(footprint_valid(r, {{0.0, 0.55}, 0.0}));  // 5 cm from the edge at y = 0.65
  EXPECT_TRUE(footprint_valid(r, {{0.0, 0.49}, 0.0}));   // 11 cm
  EXPECT_NEAR(footprint_edge_margin(r, {{0.0, 0.55}, 0.0}), 0.05, 1e-12);
  EXPECT_NEAR(footprint_edge_margin(r, {{0.86, 0.0}, 0.0}), -0.01, 1e-12);  // overhangs 1 cm
}

TEST(Planner, ASpinClearanceKeepsTheObjectClearAtAnyHeading) {
  // A 30 x 6 cm bar along x passes 7 cm above a long box: clear at its planned heading, but
  // turned it would sweep 15 cm about its centre, into the box.
  PlanRequest r = request(rect(-0.15, -0.03, 0.15, 0.03), {{-0.55, 0.0}, 0.0}, {0.55, 0.0},
                          {rect(-0.3, -0.15, 0.3, -0.10)});
  const double disk = std::hypot(0.15, 0.03) + 0.02;  // radius about the centre, plus 2 cm
  auto least_centre_clearance = [&](const PlanResult& p) {
    double least = 1e9;
    for (size_t i = 0; i + 1 < p.path.size(); ++i) {
      const Pose2 a = p.path[i], b = p.path[i + 1];
      for (int k = 0; k <= 200; ++k) {
        const double t = k / 200.0;
        const Pose2 X{a.p + (b.p - a.p) * t, a.theta + wrap_angle(b.theta - a.theta) * t};
        least = std::min(least, boundary_distance(r.obstacles[0], X.transform({0.0, 0.0})));
      }
    }
    return least;
  };
  const PlanResult plain = plan_object_path(r);
  ASSERT_TRUE(plain.found()) << plain.why;
  EXPECT_LT(least_centre_clearance(plain), disk - 0.03);  // the straight way, 10 cm above
  r.spin_clearance = 0.02;
  const PlanResult spun = plan_object_path(r);
  ASSERT_TRUE(spun.found()) << spun.why;
  EXPECT_GE(least_centre_clearance(spun), disk - 0.005);  // checked at the motion resolution
  expect_valid_all_along(r, spun);
  // A 20 cm gap, which the bar passes along x but its spin disk (35 cm across) does not: no way
  // with the spin clearance, the way through without it.
  r.obstacles = wall_with_gap(0.20);
  r.start = {{-0.5, 0.0}, 0.0};
  r.goal = {0.5, 0.0};
  r.iterations = 3000;
  EXPECT_EQ(plan_object_path(r).status, PlanStatus::kNoPath);
  r.spin_clearance = 0.0;
  EXPECT_TRUE(plan_object_path(r).found());  // the bar alone fits the 20 cm gap along x
}

TEST(RobotPlanner, TheRobotGoesRoundAWallAndKeepsItsMargin) {
  RobotPlanRequest r;
  r.start = {-0.3, 0.0};
  r.goal = {0.3, 0.0};
  r.obstacles = {rect(-0.01, -0.65, 0.01, 0.3)};  // open above y = 0.3
  r.object_centre = {0.0, 0.5};
  r.object_radius = 0.05;  // an object sitting in the way round: kept out of as well
  const RobotPlanResult p = plan_robot_path(r);
  ASSERT_TRUE(p.found) << p.why;
  double length = 0.0;
  for (size_t i = 0; i + 1 < p.path.size(); ++i) {
    EXPECT_TRUE(robot_segment_free(r, p.path[i], p.path[i + 1])) << "segment " << i;
    for (int k = 0; k <= 50; ++k) {
      const Vec2 q = p.path[i] + (p.path[i + 1] - p.path[i]) * (k / 50.0);
      EXPECT_GE(norm(q - r.object_centre), r.object_radius - 1e-9);
    }
    length += norm(p.path[i + 1] - p.path[i]);
  }
  EXPECT_GT(length, 2.0 * std::hypot(0.3, 0.36) - 0.05);  // over the wall's end at y = 0.3
  EXPECT_LT(length, 2.2);
  EXPECT_LT(norm(p.path.back() - r.goal), 1e-9);
}

TEST(RobotPlanner, StartsInsideTheObjectsDiskAreAllowedAndBlockedGoalsAreNot) {
  RobotPlanRequest r;
  r.start = {0.0, 0.1};
  r.goal = {0.0, -0.4};
  r.object_centre = {0.0, 0.0};
  r.object_radius = 0.2;  // the robot stands inside it, about to push
  const RobotPlanResult p = plan_robot_path(r);
  ASSERT_TRUE(p.found) << p.why;
  r.obstacles = {rect(-0.1, -0.5, 0.1, -0.3)};  // the goal inside a box
  const RobotPlanResult q = plan_robot_path(r);
  EXPECT_FALSE(q.found);
  EXPECT_NE(q.why.find("goal"), std::string::npos) << q.why;
  EXPECT_FALSE(robot_point_free(r, {0.0, 0.64}));  // the robot would hang over the edge
}

TEST(RobotPlanner, AGivenOutlineIsKeptOutOfWhereTheShrunkDiskWouldCutAcrossIt) {
  // A long object lying along x from its marker: the robot stands behind the marker, its goal
  // lies past the far end. Inside the object's disk, the disk shrinks to the start's distance
  // (8 cm) and the way round it cuts across the body; with the outline it does not.
  RobotPlanRequest r;
  r.start = {-0.08, 0.0};
  r.goal = {0.42, 0.0};
  r.object_centre = {0.0, 0.0};
  r.object_radius = 0.40;
  const Polygon body = rect(-0.02, -0.06, 0.35, 0.06);
  const RobotPlanResult disk = plan_robot_path(r);
  ASSERT_TRUE(disk.found) << disk.why;
  bool across = false;
  for (size_t i = 0; i + 1 < disk.path.size(); ++i)
    for (int k = 0; k <= 100; ++k)
      across |= contains(body, disk.path[i] + (disk.path[i + 1] - disk.path[i]) * (k / 100.0));
  EXPECT_TRUE(across);
  r.object_outline = body;
  const RobotPlanResult p = plan_robot_path(r);
  ASSERT_TRUE(p.found) << p.why;
  // Every point of the way keeps the robot's radius and margin from the outline, less only
  // where the start (6 cm from it) is nearer.
  const double keep = std::min(r.radius + r.margin, 0.06) - 1e-3;
  double length = 0.0;
  for (size_t i = 0; i + 1 < p.path.size(); ++i) {
    for (int k = 0; k <= 100; ++k) {
      const Vec2 q = p.path[i] + (p.path[i + 1] - p.path[i]) * (k / 100.0);
      EXPECT_FALSE(contains(r.object_outline, q));
      EXPECT_GE(boundary_distance(r.object_outline, q), keep - 1e-3) << "segment " << i;
    }
    length += norm(p.path[i + 1] - p.path[i]);
  }
  EXPECT_GT(length, 0.5 + 0.05);  // round the object, not across it
  EXPECT_LT(norm(p.path.back() - r.goal), 1e-9);
}

}  // namespace
}  // namespace pushbench
