#include "engine/deliver/planned.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <functional>

#include "engine/collect/collect.h"
#include "engine/control/reposition.h"
#include "engine/deliver/dipole.h"
#include "engine/experiment/experiment.h"
#include "engine/plan/planner.h"
#include "tests/scenarios/collected.h"
#include "tests/test_util.h"

namespace pushbench {
namespace {

Polygon rect(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

TEST(PlannedPath, SubGoalsAreSpacedAlongThePathAndEndAtItsEnd) {
  const std::vector<Vec2> path = {{0.0, 0.0}, {0.25, 0.0}, {0.25, 0.32}};
  const std::vector<Vec2> g = sub_goals(path, 0.1);
  // 0.57 m of path: at 0.1, 0.2, (0.3 = 0.25, 0.05), 0.4, 0.5 and the end (0.57).
  ASSERT_EQ(g.size(), 6u);
  EXPECT_NEAR(norm(g[0] - Vec2{0.1, 0.0}), 0.0, 1e-12);
  EXPECT_NEAR(norm(g[2] - Vec2{0.25, 0.05}), 0.0, 1e-12);
  EXPECT_NEAR(norm(g.back() - path.back()), 0.0, 1e-12);
  // A last sub-goal closer than half the spacing to the end is dropped for the end itself.
  EXPECT_EQ(sub_goals({{0.0, 0.0}, {0.23, 0.0}}, 0.1).size(), 2u);
  EXPECT_EQ(sub_goals({{0.0, 0.0}, {0.05, 0.0}}, 0.1).size(), 1u);
}

TEST(PlannedPath, TheWaysHeadingIsInterpolatedAlongItsLength) {
  // 0.2 m turning from 0 to 0.4 rad, a turn on the spot to 2.0 rad, then 0.1 m across the wrap
  // from 3.0 to -3.0 rad (0.28 rad the short way).
  const std::vector<Pose2> way = {{{0.0, 0.0}, 0.0},
                                  {{0.2, 0.0}, 0.4},
                                  {{0.2, 0.0}, 2.0},
                                  {{0.2, 0.1}, 3.0},
                                  {{0.2, 0.2}, -3.0}};
  EXPECT_NEAR(heading_along(way, 0.0), 0.0, 1e-12);
  EXPECT_NEAR(heading_along(way, 0.1), 0.2, 1e-12);
  // Past the turn on the spot, its heading counts.
  EXPECT_NEAR(heading_along(way, 0.2), 2.0, 1e-12);
  EXPECT_NEAR(heading_along(way, 0.25), 2.5, 1e-12);
  // Half way across the wrap: pi, not 0.
  EXPECT_NEAR(std::abs(wrap_angle(heading_along(way, 0.35) - kPi)), 0.0, 1e-12);
  // Beyond the end, the last pose's.
  EXPECT_NEAR(heading_along(way, 9.0), -3.0, 1e-12);
  EXPECT_EQ(heading_along({}, 0.1), 0.0);
}

TEST(PlannedPath, ProjectionGivesTheDistanceAndTheArcLength) {
  const std::vector<Vec2> path = {{0.0, 0.0}, {0.4, 0.0}, {0.4, 0.3}};
  PathProjection p = project_on_path(path, {0.2, 0.05});
  EXPECT_NEAR(p.distance, 0.05, 1e-12);
  EXPECT_NEAR(p.along, 0.2, 1e-12);
  p = project_on_path(path, {0.5, 0.1});
  EXPECT_NEAR(p.distance, 0.1, 1e-12);
  EXPECT_NEAR(p.along, 0.5, 1e-12);
}

TEST(PlannedPath, TheWayAheadStartsWhereTheObjectIsAndKeepsTheRestOfTheWay) {
  PlanResult way;
  way.status = PlanStatus::kFound;
  way.path = {{{0.0, 0.0}, 0.0}, {{0.4, 0.0}, 0.5}, {{0.4, 0.3}, 1.0}};
  way.length = 0.7;
  // Stopped 5 cm beside the first segment, 0.2 m along: on from there, the rest of the way.
  const Pose2 X{{0.2, 0.05}, 0.3};
  const PlanResult ahead = way_ahead(way, X);
  ASSERT_EQ(ahead.path.size(), 3u);
  EXPECT_EQ(ahead.path[0].p, X.p);
  EXPECT_EQ(ahead.path[0].theta, X.theta);
  EXPECT_EQ(ahead.path[1].p, (Vec2{0.4, 0.0}));
  EXPECT_EQ(ahead.path[2].p, (Vec2{0.4, 0.3}));
  EXPECT_NEAR(ahead.length, std::hypot(0.2, 0.05) + 0.3, 1e-12);
  EXPECT_TRUE(ahead.found());
  // Past the last corner: straight on to the end; beyond the end: the end itself.
  EXPECT_EQ(way_ahead(way, {{0.45, 0.1}, 0.0}).path.size(), 2u);
  const PlanResult end = way_ahead(way, {{0.4, 0.5}, 0.0});
  ASSERT_EQ(end.path.size(), 2u);
  EXPECT_EQ(end.path[1].p, (Vec2{0.4, 0.3}));
}

TEST(Dipole, TheRepulsiveFieldPointsAwayAndEndsAtItsRange) {
  const std::vector<Polygon> wall = {rect(0.0, -0.5, 0.02, 0.5)};
  const Vec2 near = repulsion(wall, {-0.1, 0.0}, 0.05, 0.15, 0.05);  // a gap of 5 cm
  EXPECT_LT(near.x, 0.0);
  EXPECT_NEAR(near.y, 0.0, 1e-12);
  EXPECT_NEAR(near.x, -0.05 * (1.0 / 0.05 - 1.0 / 0.15), 1e-9);
  EXPECT_EQ(norm(repulsion(wall, {-0.25, 0.0}, 0.05, 0.15, 0.05)), 0.0);  // a gap of 20 cm
  EXPECT_GT(repulsion(wall, {0.01, 0.0}, 0.0, 0.15, 0.05).x, 0.0);  // inside: out the near side
  EXPECT_GT(norm(repulsion(wall, {0.01, 0.0}, 0.0, 0.15, 0.05)), 5.0);
}

TEST(Stall, NoProgressInTheWindowIsAStallAndProgressStartsItAgain) {
  StallWatch w(300.0, 0.01);
  EXPECT_FALSE(w.stalled(0.0, 1.0));
  EXPECT_FALSE(w.stalled(200.0, 0.995));  // 5 mm nearer: not progress
  EXPECT_FALSE(w.stalled(250.0, 0.98));   // 2 cm nearer: the window starts again here
  EXPECT_FALSE(w.stalled(540.0, 0.975));
  EXPECT_TRUE(w.stalled(551.0, 0.975));
}

TEST(Dipole, AmongObstaclesAFieldThatMakesNoHeadwayEndsAsStuckBeforeTheLimit) {
  // Round the corner of l-turn the dipole's field sits in front of the wall.
  const SceneDef scene = test::scene("l-turn");
  const ObjectDef o = test::object("L-shape");
  Rig rig(scene, o, scene.start_named("C"), 12);
  DeliveryRequest P = delivery_to(scene.goal);
  P.object_radius = o.marker_bounding_radius();
  P.options.time_limit = 1200.0;
  const DeliveryResult r = deliver_dipole(rig, P);
  EXPECT_EQ(r.outcome, Outcome::kStuck) << outcome_name(r.outcome);
  EXPECT_GE(r.time, 300.0);  // no 1 cm nearer in 300 s
  EXPECT_LT(r.time, P.options.time_limit);
}

/// The L-shape's on the default table, once for the suite.
const std::vector<PushSample>& l_shape_strategy() {
  static const std::vector<PushSample> samples =
      test::collected(test::scene(), test::object("L-shape"), 22);
  return samples;
}

/// A planned delivery of `o` to `goal` within 900 s.
DeliveryResult deliver_planned_to(Rig& rig, KernelRegression& reg, const ObjectDef& o, Vec2 goal,
                                  std::function<std::vector<Polygon>()> obstacles = nullptr) {
  DeliveryRequest request = delivery_to(goal);
  request.object_radius = o.marker_bounding_radius();
  request.options.time_limit = 900.0;
  PlannedInputs in;
  in.footprint = o.marker_footprint();
  in.obstacles = std::move(obstacles);
  return deliver_planned(rig, reg, request, in);
}

TEST(Reposition, NearTheTablesEdgeTheRobotGoesRoundTheOutlineNotThroughIt) {
  // Corridor start C as the sweep perturbs it: irregular-corner's marker is at its left end, the
  // robot behind it, the table's edge 27 cm away, so the bound-all circle is cut and the robot
  // cannot step out to it. The stance is past the body's far end: the way there must go round.
  const SceneDef scene = test::scene("corridor");
  const ObjectDef o = test::object("irregular-corner");
  Rig rig(scene, o, scene.start_named("C"), 11);
  const Pose2 X0 = rig.settle().X_WO;
  const BoundAllCircle c = bound_all(rig, X0.p, o.marker_bounding_radius());
  ASSERT_LT(X0.p.x - c.radius, -0.5 * scene.table_size.x);      // the circle is cut by the edge
  const Vec2 stance = X0.transform({-(c.radius - 0.02), 0.0});  // beyond the far end
  const Polygon outline = transformed(o.marker_footprint(), X0);
  ASSERT_GT(boundary_distance(outline, stance), scene.robot.radius);
  RepositionStats stats;
  ASSERT_TRUE(reposition(rig, c, stance, kCircleMargin, WalkOptions{}, &stats, outline));
  const SettledPoses s = rig.settle();
  EXPECT_LT(norm(s.X_WR.p - stance), 0.01);
  // The object was not driven through: it is where it was.
  EXPECT_LT(norm(s.X_WO.p - X0.p), 0.005);
  EXPECT_LT(std::abs(wrap_angle(s.X_WO.theta - X0.theta)), 0.02);
  // The way round the outline's grown hull stays on the table: no way needs planning.
  EXPECT_EQ(stats.planned, 0);
}

// The robot behind the L-shape, the stance beyond its far end: with the outline known the way
// goes round the outline (its hull grown by the robot's radius and margin), not round the
// bound-all circle, which bounds the object at every heading; on the empty table and among
// obstacles alike. The robot never touches the object on the way.
TEST(Reposition, WithTheOutlineKnownTheWayGoesRoundItAndIsShorterThanRoundTheCircle) {
  for (const char* name : {"fig10", "clutter"}) {
    const SceneDef scene = test::scene(name);
    const ObjectDef o = test::object("L-shape");
    const Pose2 X_WO{{-0.05, 0.0}, 0.3};  // in the open, in both scenes
    // The robot just behind the body's near end, the stance just beyond its far end.
    double lo = 1e9, hi = -1e9;
    for (Vec2 v : o.marker_footprint()) lo = std::min(lo, v.x), hi = std::max(hi, v.x);
    const double r = scene.robot.radius;
    StartPose start;
    start.object = X_WO * o.X_BO().inverse();
    start.robot = X_WO.transform({lo - r - 0.003, 0.0});
    Rig rig(scene, o, start, 4);
    const Pose2 X0 = rig.settle().X_WO;
    const Polygon outline = transformed(o.marker_footprint(), X0);
    const Vec2 stance = X0.transform({hi + r + 0.005, 0.0});
    ASSERT_FALSE(contains(outline, stance));
    ASSERT_GT(boundary_distance(outline, stance), r) << name;
    ASSERT_TRUE(stance_free(rig, stance)) << name;
    const BoundAllCircle c = bound_all(rig, X0.p, o.marker_bounding_radius());
    // Round the circle: the 2 cm back, out to it, half way round, and in.
    const Vec2 at = rig.settle().X_WR.p;
    const double arc =
        std::abs(wrap_angle(std::atan2((stance - c.centre).y, (stance - c.centre).x) -
                            std::atan2((at - c.centre).y, (at - c.centre).x)));
    const double circle = (c.radius - norm(at - c.centre)) + arc * c.radius +
                          (c.radius - norm(stance - c.centre));  // m
    double path = 0.0, nearest = 1e9;  // m; m from the robot's centre to the outline, least
    Vec2 last = rig.world().robot_pose().p;
    rig.set_tick_observer([&](const Rig& g) {
      const Vec2 p = g.world().robot_pose().p;
      path += norm(p - last);
      last = p;
      const Polygon now = transformed(o.marker_footprint(), g.world().object_marker_pose());
      nearest = std::min(nearest, contains(now, p) ? 0.0 : boundary_distance(now, p));
    });
    RepositionStats stats;
    rig.activity().has_circle = true;  // as the delivery shows it when a walk begins
    ASSERT_TRUE(reposition(rig, c, stance, kCircleMargin, WalkOptions{}, &stats, outline)) << name;
    // The view drew no circle the robot did not walk.
    EXPECT_FALSE(rig.activity().has_circle) << name;
    const SettledPoses s = rig.settle();
    EXPECT_LT(norm(s.X_WR.p - stance), 0.01) << name;
    EXPECT_LT(norm(s.X_WO.p - X0.p), 0.003) << name;  // the object was not pushed
    EXPECT_GE(nearest, r - 0.002) << name << ": the robot came within its radius of the object";
    EXPECT_EQ(stats.planned, 0) << name;
    EXPECT_LT(path, 0.6 * circle) << name << ": round the outline " << path
                                  << " m, round the circle " << circle << " m";
  }
}

TEST(Reposition, AStanceWithAWallBetweenItAndItsCirclePointIsApproachedFromItsOwnSide) {
  // corridor / L-shape / E, trial 29 of the 30-trial sweep: the object lay 20 cm west of the
  // wall, the stance between them, and the stance's point on the bound-all circle beyond the
  // wall. The robot's way went round to that point and then straight in, into the wall, where
  // it stayed: no way is planned from a start against a wall, and the 40 plans ran out.
  const SceneDef scene = test::scene("corridor");
  const ObjectDef o = test::object("L-shape");
  StartPose start;
  start.object = Pose2{{-0.20, -0.40}, kPi} * o.X_BO().inverse();  // the marker at (-0.20, -0.40)
  start.robot = {-0.65, -0.40};
  Rig rig(scene, o, start, 3);
  const Pose2 X0 = rig.settle().X_WO;
  const BoundAllCircle c = bound_all(rig, X0.p, o.marker_bounding_radius());
  const Polygon outline = transformed(o.marker_footprint(), X0);
  // The stance: east of the outline, 6 cm clear of the wall (x -0.02..0.02).
  const Vec2 stance{-0.085, X0.p.y};
  ASSERT_GT(boundary_distance(outline, stance), scene.robot.radius + 0.005);
  ASSERT_FALSE(contains(outline, stance));
  ASSERT_TRUE(stance_free(rig, stance));
  ASSERT_GT(X0.p.x + c.radius, 0.02 + scene.robot.radius);  // its circle point is past the wall
  RepositionStats stats;
  ASSERT_TRUE(reposition(rig, c, stance, kCircleMargin, WalkOptions{}, &stats, outline));
  const SettledPoses s = rig.settle();
  EXPECT_LT(norm(s.X_WR.p - stance), 0.01);
  EXPECT_LT(norm(s.X_WO.p - X0.p), 0.005);  // and the object was not driven through
}

TEST(PlannedDelivery, CorridorIsDeliveredThroughTheGap) {
  const SceneDef scene = test::scene("corridor");
  const ObjectDef o = test::object("L-shape");
  Rig rig(scene, o, scene.start_named("C"), 7);
  KernelRegression reg(l_shape_strategy());
  const DeliveryResult r = deliver_planned_to(rig, reg, o, scene.goal);
  ASSERT_TRUE(r.success()) << outcome_name(r.outcome) << " after " << r.time << " s";
  EXPECT_LT(norm(rig.world().object_marker_pose().p - scene.goal), 0.025);
  // It came within the paper's rule (its tolerance) on its last leg, before it ended.
  EXPECT_GT(r.time_to_paper, 0.0);
  EXPECT_LE(r.time_to_paper, r.time);
  EXPECT_EQ(r.time_to_tolerance, r.time_to_paper);
  // The planned way and the object both crossed the wall at x = 0 inside the gap.
  ASSERT_GE(r.planned_path.size(), 2u);
  bool crossed = false;
  for (size_t i = 1; i < r.object_track.size(); ++i)
    if (r.object_track[i - 1].x < 0.0 && r.object_track[i].x >= 0.0) {
      crossed = true;
      EXPECT_GT(r.object_track[i].y, -0.16);
      EXPECT_LT(r.object_track[i].y, 0.36);
    }
  EXPECT_TRUE(crossed);
  // It may rub along a wall on the way, but not for most of it.
  EXPECT_LT(r.touch_time, 0.3 * r.time);
}

/// The obstacle sweep's context as `experiment obstacles` makes it for one object and scene:
/// its strategy collected on fig10 with seed 1, the planner's seed 1, the 1200 s limit.
ExperimentContext sweep_context(const std::string& object, const std::string& scene) {
  const SceneDef fig10 = test::scene("fig10");
  const ObjectDef o = test::object(object);
  ExperimentContext ctx;
  ctx.scene = fig10;
  ctx.objects[o.name] = o;
  ctx.strategies[strategy_key(o.name, "planned")] = test::collected(fig10, o, 1);
  ctx.scenes[scene] = test::scene(scene);
  ctx.plan_seed = 1;
  ctx.options.time_limit = 1200.0;
  ctx.threads = 2;
  return ctx;
}

TEST(PlannedDelivery, TheGuardStopsAPushClosingOnAnObstacleOrTheEdge) {
  // Within 2 cm of an obstacle and 3 mm nearer than when the leg began: stop.
  EXPECT_TRUE(closing_in(0.019, 0.05, 1.0, 1.0));
  EXPECT_FALSE(closing_in(0.021, 0.05, 1.0, 1.0));   // not yet within 2 cm
  EXPECT_FALSE(closing_in(0.015, 0.017, 1.0, 1.0));  // began there: may push it off again
  EXPECT_TRUE(closing_in(0.015, 0.0181, 1.0, 1.0));  // 3.1 mm nearer
  // The marker within 5 cm of the table's edge and 3 mm nearer than it began: stop.
  EXPECT_TRUE(closing_in(1.0, 1.0, 0.049, 0.10));
  EXPECT_FALSE(closing_in(1.0, 1.0, 0.051, 0.10));
  EXPECT_FALSE(closing_in(1.0, 1.0, 0.04, 0.042));
}

TEST(PlannedDelivery, APushClosingOnAnObstacleStopsShortAndTheObjectIsLedOff) {
  // The obstacle sweep's cell corridor / irregular-corner / F, as `experiment obstacles` runs
  // it, where without the guard the robot's pushes swung the object's far corner onto the wall's
  // end, 7 of 10 trials touching (docs/RESULTS.md): with it, its ten trials are delivered and at
  // most one touches on the way.
  const ExperimentContext ctx = sweep_context("irregular-corner", "corridor");
  const auto specs =
      obstacle_specs(ctx.scenes, {"corridor"}, {"irregular-corner"}, {"F"}, 10, {"planned"}, 1);
  int successes = 0, touched = 0;
  for (const TrialOutcome& t : run_trials(ctx, specs)) {
    successes += t.result.success();
    touched += t.result.success() && t.result.touch_time > 0.0;
  }
  EXPECT_GE(successes, 9);
  EXPECT_LE(touched, 1);  // the sweep's target: at most 5 % of successes touch
}

TEST(PlannedDelivery, EveryRoundAdvancesTimeSoEveryTrialEndsByItsLimit) {
  // clutter / irregular-corner / A: at 345 s of trial 25 the special case once chose a stance
  // whose push could not be made (it would carry the robot off the table or into a box), and
  // chose it again at once, for ever, the simulated clock standing still. A stance whose push
  // cannot be made is passed over and a tick passes: with a 400 s limit, past that point, every
  // one of trials 20-25 ends by its limit (a hang would never return).
  ExperimentContext ctx = sweep_context("irregular-corner", "clutter");
  ctx.options.time_limit = 400.0;
  const auto specs =
      obstacle_specs(ctx.scenes, {"clutter"}, {"irregular-corner"}, {"A"}, 26, {"planned"}, 1);
  std::vector<TrialSpec> late(specs.begin() + 20, specs.end());
  ASSERT_EQ(late.size(), 6u);
  for (const TrialOutcome& t : run_trials(ctx, late))
    EXPECT_LE(t.result.time, 400.0 + 1.0 / 30.0) << t.spec.trial;
}

/// The outcomes of clutter's `trials` of `object` from `start`, as the sweep runs them.
std::vector<Outcome> clutter_trials(const std::string& object, const std::string& start,
                                    const std::vector<int>& trials) {
  const ExperimentContext ctx = sweep_context(object, "clutter");
  std::vector<TrialSpec> specs;
  for (int t : trials)  // of t + 1 trials, the one with index t
    for (const TrialSpec& s : obstacle_specs(ctx.scenes, {"clutter"}, {object}, {start}, t + 1,
                                             {"planned"}, 1, {t, t + 1}))
      specs.push_back(s);
  std::vector<Outcome> out;
  for (const TrialOutcome& t : run_trials(ctx, specs)) {
    out.push_back(t.result.outcome);
    std::printf("clutter %s %s #%d: %s in %.0f s\n", object.c_str(), start.c_str(), t.spec.trial,
                outcome_name(t.result.outcome), t.result.time);
  }
  return out;
}

int count_of(const std::vector<Outcome>& v, Outcome o) {
  return static_cast<int>(std::count(v.begin(), v.end(), o));
}

TEST(PlannedDelivery, AStanceOutOfReachRulesOutItsNeighboursWhileTheObjectLiesThere) {
  // The rule: within 4 cm of a stance the robot could not get to, no stance is usable while the
  // object lies within 1 cm and 0.1 rad of where it was then.
  UnreachedStances u;
  const Pose2 X{{0.3, 0.2}, 0.5};
  u.add({0.5, 0.2}, X);
  EXPECT_TRUE(u.rules_out({0.53, 0.2}));
  EXPECT_FALSE(u.rules_out({0.55, 0.2}));
  u.forget_if_moved({{0.305, 0.2}, 0.55});  // moved 5 mm, turned 0.05 rad: still there
  EXPECT_TRUE(u.rules_out({0.5, 0.22}));
  u.forget_if_moved({{0.32, 0.2}, 0.5});  // moved 2 cm: forgotten
  EXPECT_FALSE(u.rules_out({0.5, 0.2}));
  // Its effect on the cell it was found on: clutter / L-shape / A, where the special case once
  // chose a stance free as a point but closed off (between the object and the table's edge, or
  // a box) again and again, 40 plans over. Of trials 5-9, at least four are delivered and none
  // ends stuck.
  const auto r = clutter_trials("L-shape", "A", {5, 6, 7, 8, 9});
  ASSERT_EQ(r.size(), 5u);
  EXPECT_GE(count_of(r, Outcome::kSuccess), 4);
  EXPECT_EQ(count_of(r, Outcome::kStuck), 0);
}

TEST(PlannedDelivery, AStancePassedOverIsNotTakenAgainAsThePushMostNearlyTheWayWanted) {
  // clutter / irregular-corner / B trial 4 and C trial 9: where the stance of the push wanted
  // could not be had, the push most nearly the way wanted was taken from a stance already passed
  // over (its push could not be made), again and again, a tick each time, until the limit
  // (timeouts at 1,632 and 1,488 s, the object 1.19 and 0.20 m short). The nearest usable push
  // passes over the same stances as the special case: both are delivered.
  const auto b = clutter_trials("irregular-corner", "B", {4});
  const auto c = clutter_trials("irregular-corner", "C", {9});
  ASSERT_EQ(b.size() + c.size(), 2u);
  EXPECT_EQ(b[0], Outcome::kSuccess) << outcome_name(b[0]);
  EXPECT_EQ(c[0], Outcome::kSuccess) << outcome_name(c[0]);
}

TEST(PlannedDelivery, SteeringStopsShortOfTheTablesEdge) {
  // clutter / L-shape / E: the general case once steered the robot on past the goal's pocket and
  // off the table's edge (trial 25). Steering that would carry its centre within 1 cm of the
  // edge hands over to the special case: none of trials 20-29 goes off the table.
  const auto r = clutter_trials("L-shape", "E", {20, 21, 22, 23, 24, 25, 26, 27, 28, 29});
  ASSERT_EQ(r.size(), 10u);
  EXPECT_EQ(count_of(r, Outcome::kOutOfBounds), 0);
  EXPECT_GE(count_of(r, Outcome::kSuccess), 9);
}

TEST(PlannedDelivery, APushTowardTheTablesEdgeStopsShort) {
  // clutter / irregular-corner / F, where the way runs 10 cm inside the table's edge below a box
  // and a push once drove the marker over it (trial 0): the guard stops a push when the marker
  // comes within 5 cm of the edge. None of trials 0-9 goes off the table.
  const auto r = clutter_trials("irregular-corner", "F", {0, 1, 2, 3, 4, 5, 6, 7, 8, 9});
  ASSERT_EQ(r.size(), 10u);
  EXPECT_EQ(count_of(r, Outcome::kOutOfBounds), 0);
  EXPECT_GE(count_of(r, Outcome::kSuccess), 9);
}

TEST(PlannedDelivery, ALegThatMakesNoHeadwayIsPlannedAgain) {
  // clutter / scissors / F: the object once lay against a box's face and the pushes took it to
  // and fro along it, one leg for 700 s, until the 1200 s ran out (trials 7 and 8). A leg that
  // brings the object no 1 cm nearer its sub-goal in 150 s ends (Stall above), and a new way is
  // planned: none of trials 0-9 times out.
  const auto r = clutter_trials("scissors", "F", {0, 1, 2, 3, 4, 5, 6, 7, 8, 9});
  ASSERT_EQ(r.size(), 10u);
  EXPECT_EQ(count_of(r, Outcome::kTimeout), 0);
  EXPECT_GE(count_of(r, Outcome::kSuccess), 9);
}

TEST(PlannedDelivery, NearTheGoalWhereNoWayIsFoundTheStraightWayIsTaken) {
  // The rule: the straight way counts where the object moved along it as it lies would touch
  // nothing; a box across it rules it out.
  const ObjectDef o = test::object("irregular-corner");
  PlanRequest r;
  r.footprint = o.marker_footprint();
  r.table_size = {2.4, 1.8};
  EXPECT_TRUE(straight_way_free(r, {{0.0, 0.0}, 0.0}, {0.15, 0.0}));
  r.obstacles = {rect(0.25, -0.3, 0.29, 0.3)};
  EXPECT_FALSE(straight_way_free(r, {{0.0, 0.0}, 0.0}, {0.5, 0.0}));
  // Its effect on the cell it was found on: clutter / irregular-corner / C, where the object was
  // once pushed into the goal's pocket by the table's edge and the delivery ended no_path 10 cm
  // from the goal (trial 19). None of trials 15-19 ends no_path.
  const auto out = clutter_trials("irregular-corner", "C", {15, 16, 17, 18, 19});
  ASSERT_EQ(out.size(), 5u);
  EXPECT_EQ(count_of(out, Outcome::kNoPath), 0);
  EXPECT_GE(count_of(out, Outcome::kSuccess), 4);
}

TEST(PlannedDelivery, AnObjectKnockedOffItsWayIsPlannedForAgain) {
  const SceneDef scene = test::scene("corridor");
  const ObjectDef o = test::object("L-shape");
  Rig rig(scene, o, scene.start_named("C"), 8);
  KernelRegression reg(l_shape_strategy());
  bool knocked = false;
  // 30 s in, something knocks the object to the table's far corner, 60 cm off the way from
  // start C (bottom left) to the gap.
  rig.set_tick_observer([&](const Rig&) {
    if (knocked || rig.time() < 30.0) return;
    knocked = true;
    const Pose2 X_WO{{-0.55, 0.4}, 0.0};
    rig.world().teleport_object(X_WO * o.X_BO().inverse());
  });
  const DeliveryResult r = deliver_planned_to(rig, reg, o, scene.goal);
  ASSERT_TRUE(knocked);
  EXPECT_GE(r.replans, 1);
  EXPECT_TRUE(r.success()) << outcome_name(r.outcome) << " after " << r.time << " s";
}

TEST(PlannedDelivery, ANewObstacleOnTheWayIsPlannedRound) {
  const SceneDef scene = test::scene();  // an empty table
  const ObjectDef o = test::object("L-shape");
  StartPose from;
  from.object = {{-0.45, 0.0}, 0.0};
  from.robot = {-0.75, 0.0};
  Rig rig(scene, o, from, 9);
  KernelRegression reg(l_shape_strategy());
  // Once the object has moved 2 cm, a box appears on its straight way to the goal; the delivery
  // is told of it (the world does not have it, so only the plan can keep off it). The delivery
  // asks between legs, and the first may carry the object 10 cm: the box is far enough for the
  // L-shape (radius 23 cm about its marker) not to overlap it by then, since no way leaves an
  // overlap; and far enough from the goal for the object to fit there at any heading with the
  // clearance (a goal it fits only at some headings made single runs end on either side).
  const Polygon box = rect(0.0, -0.08, 0.08, 0.08);
  const Vec2 goal{0.5, 0.0};
  bool told = false;
  const Vec2 start = rig.state().X_WO.p;
  const auto obstacles = [&] {
    if (norm(rig.state().X_WO.p - start) > 0.02) told = true;
    return told ? std::vector<Polygon>{box} : std::vector<Polygon>{};
  };
  const DeliveryResult r = deliver_planned_to(rig, reg, o, goal, obstacles);
  ASSERT_TRUE(told);
  EXPECT_GE(r.replans, 1);
  EXPECT_TRUE(r.success()) << outcome_name(r.outcome) << " after " << r.time << " s";
  // The marker never entered the new box.
  for (Vec2 q : r.object_track) EXPECT_FALSE(contains(box, q)) << q.x << ", " << q.y;
}

TEST(PlannedDelivery, AnAdmittedGoalIsNotGivenUpWhenTheDeliverysOwnPlansFindNoWay) {
  // The delivery's plans have smaller budgets than the rule's: where they find nothing, it goes
  // along the way the goal was admitted with. A planner that never finds a way shows it.
  const SceneDef scene = test::scene("corridor");
  const ObjectDef o = test::object("L-shape");
  Goal goal;
  goal.position = scene.goal;
  const StartPose start = scene.start_named("C");
  const Admission a = admit(scene, o, start.object * o.X_BO(), goal);
  ASSERT_TRUE(a.admitted()) << a.why;
  KernelRegression reg(l_shape_strategy());
  auto run = [&](const PlanResult& admitted) {
    Rig rig(scene, o, start, 12);
    DeliveryRequest request = delivery_to(scene.goal);
    request.object_radius = o.marker_bounding_radius();
    request.options.time_limit = 60.0;
    PlannedInputs in;
    in.footprint = o.marker_footprint();
    in.planner = [](const PlanRequest&) { return PlanResult{}; };  // kNoPath, always
    in.admitted_way = admitted;
    return deliver_planned(rig, reg, request, in);
  };
  const DeliveryResult along = run(a.way);
  EXPECT_NE(along.outcome, Outcome::kNoPath);
  EXPECT_GT(along.pushes, 0);
  EXPECT_LT(norm(along.final_pose.p - scene.goal), norm(start.object.p - scene.goal) - 0.05);
  // Without the admitted way the same delivery has nowhere to go.
  const DeliveryResult none = run(PlanResult{});
  EXPECT_EQ(none.outcome, Outcome::kNoPath);
  EXPECT_EQ(none.pushes, 0);
}

TEST(PlannedDelivery, AGoalWithNoRoomIsNoPathAtOnce) {
  const SceneDef scene = test::scene("corridor");
  const ObjectDef o = test::object("L-shape");
  Rig rig(scene, o, scene.start_named("C"), 10);
  KernelRegression reg(l_shape_strategy());
  const DeliveryResult r = deliver_planned_to(rig, reg, o, {0.05, 0.5});  // by the wall
  EXPECT_EQ(r.outcome, Outcome::kNoPath);
  EXPECT_EQ(r.pushes, 0);
  EXPECT_LT(r.time, 1.0);
}

}  // namespace
}  // namespace pushbench
