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
  StallWatch never(0.0, 0.01);
  EXPECT_FALSE(never.stalled(0.0, 1.0));
  EXPECT_FALSE(never.stalled(1e6, 1.0));
}

TEST(Dipole, AmongObstaclesAFieldThatMakesNoHeadwayEndsAsStuckBeforeTheLimit) {
  // Round the corner of l-turn the dipole's field sits in front of the wall.
  const SceneDef scene = test::scene("l-turn");
  const ObjectDef o = test::object("L-shape");
  Rig rig(scene, o, scene.start_named("C"), 12);
  DipoleParams P;
  P.object_radius = o.marker_bounding_radius();
  P.time_limit = 1200.0;
  const DeliveryResult r = deliver_dipole(rig, scene.goal, P);
  EXPECT_EQ(r.outcome, Outcome::kStuck) << outcome_name(r.outcome);
  EXPECT_GE(r.time, P.stall_time);
  EXPECT_LT(r.time, P.time_limit);
}

/// A strategy collected on an empty table as the experiments collect it (400 pushes, then
/// evaluated on goal queries).
std::vector<PushSample> collected(const SceneDef& scene, const ObjectDef& o, uint64_t seed) {
  Rig rig(scene, o, scene.start, seed);
  CollectParams P = collect_params_for(o);
  P.samples = 400;
  P.evaluate = true;
  KernelRegression reg({});
  Rng rng(seed);
  collect_strategy(rig, reg, P, rng);
  return reg.samples();
}

/// The L-shape's on the default table, once for the suite.
const std::vector<PushSample>& l_shape_strategy() {
  static const std::vector<PushSample> samples =
      collected(test::scene(), test::object("L-shape"), 22);
  return samples;
}

PlannedParams params_for(const ObjectDef& o) {
  PlannedParams P;
  P.delivery.object_radius = o.marker_bounding_radius();
  P.delivery.time_limit = 900.0;
  return P;
}

TEST(Reposition, NearTheTablesEdgeTheRobotGoesRoundTheOutlineNotThroughIt) {
  // Corridor start C as the sweep perturbs it: irregular-corner's marker is at its left end, the
  // robot behind it, the table's edge 27 cm away, so the bound-all circle is cut and the robot
  // cannot step out to it. The stance is past the body's far end: the way there must go round.
  const SceneDef scene = test::scene("corridor");
  const ObjectDef o = test::object("irregular-corner");
  Rig rig(scene, o, scene.start_named("C"), 11);
  const Pose2 X0 = rig.settle().X_WO;
  DeliveryParams P;
  P.object_radius = o.marker_bounding_radius();
  const BoundAllCircle c = bound_all(rig, X0.p, P);
  ASSERT_LT(X0.p.x - c.radius, -0.5 * scene.table_size.x);      // the circle is cut by the edge
  const Vec2 stance = X0.transform({-(c.radius - 0.02), 0.0});  // beyond the far end
  const Polygon outline = transformed(o.marker_footprint(), X0);
  ASSERT_GT(boundary_distance(outline, stance), scene.robot.radius);
  RepositionStats stats;
  ASSERT_TRUE(reposition(rig, c, stance, P.circle_margin, WalkOptions{}, &stats, outline));
  const SettledPoses s = rig.settle();
  EXPECT_LT(norm(s.X_WR.p - stance), 0.01);
  // The object was not driven through: it is where it was.
  EXPECT_LT(norm(s.X_WO.p - X0.p), 0.005);
  EXPECT_LT(std::abs(wrap_angle(s.X_WO.theta - X0.theta)), 0.02);
  EXPECT_EQ(stats.planned, 1);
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
  DeliveryParams P;
  P.object_radius = o.marker_bounding_radius();
  const BoundAllCircle c = bound_all(rig, X0.p, P);
  const Polygon outline = transformed(o.marker_footprint(), X0);
  // The stance: east of the outline, 6 cm clear of the wall (x -0.02..0.02).
  const Vec2 stance{-0.085, X0.p.y};
  ASSERT_GT(boundary_distance(outline, stance), scene.robot.radius + 0.005);
  ASSERT_FALSE(contains(outline, stance));
  ASSERT_TRUE(stance_free(rig, stance));
  ASSERT_GT(X0.p.x + c.radius, 0.02 + scene.robot.radius);  // its circle point is past the wall
  RepositionStats stats;
  ASSERT_TRUE(reposition(rig, c, stance, P.circle_margin, WalkOptions{}, &stats, outline));
  const SettledPoses s = rig.settle();
  EXPECT_LT(norm(s.X_WR.p - stance), 0.01);
  EXPECT_LT(norm(s.X_WO.p - X0.p), 0.005);  // and the object was not driven through
}

TEST(PlannedDelivery, CorridorIsDeliveredThroughTheGap) {
  const SceneDef scene = test::scene("corridor");
  const ObjectDef o = test::object("L-shape");
  Rig rig(scene, o, scene.start_named("C"), 7);
  KernelRegression reg(l_shape_strategy());
  const DeliveryResult r =
      deliver_planned(rig, reg, scene.goal, params_for(o), o.marker_footprint());
  ASSERT_TRUE(r.success()) << outcome_name(r.outcome) << " after " << r.time << " s";
  EXPECT_LT(norm(rig.world().object_marker_pose().p - scene.goal), 0.025);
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
  ctx.strategies[strategy_key(o.name, "planned")] = collected(fig10, o, 1);
  ctx.scenes[scene] = test::scene(scene);
  ctx.planned.seed = 1;
  ctx.delivery.time_limit = ctx.dipole.time_limit = 1200.0;
  ctx.threads = 2;
  return ctx;
}

TEST(PlannedDelivery, APushClosingOnAnObstacleStopsShortAndTheObjectIsLedOff) {
  // The obstacle sweep's cell corridor / irregular-corner / F, as `experiment obstacles` runs
  // it. Without the guard the robot's pushes swung the object's far corner (15 cm from its
  // marker) onto the wall's end, where it lay while the robot walked round it: 7 of these 10
  // trials touched, 27-31 s each. With it, the push stops 2 cm short and the next leg starts
  // from a stance chosen for it.
  ExperimentContext ctx = sweep_context("irregular-corner", "corridor");
  const std::string object = "irregular-corner";
  const auto specs = obstacle_specs(ctx.scenes, {"corridor"}, {object}, {"F"}, 10, {"planned"}, 1);
  const auto count = [&](double guard) {
    ctx.planned.guard = guard;
    int successes = 0, touched = 0;
    for (const TrialOutcome& t : run_trials(ctx, specs)) {
      successes += t.result.success();
      touched += t.result.success() && t.result.touch_time > 0.0;
    }
    std::printf("guard %.3f m: %d of 10 delivered, %d of them touching\n", guard, successes,
                touched);
    return std::pair{successes, touched};
  };
  const auto [off_ok, off_touched] = count(0.0);
  const auto [on_ok, on_touched] = count(PlannedParams{}.guard);
  EXPECT_GE(off_touched, 4);  // the case is one the guard is for
  EXPECT_GE(on_ok, 9);
  EXPECT_LE(on_touched, 1);  // the sweep's target: at most 5 % of successes touch
}

TEST(PlannedDelivery, AStanceWhosePushCannotBeMadeIsPassedOverAndTimeGoesOn) {
  // clutter / irregular-corner / A, trial 25 of the sweep: at 345 s the special case chose a
  // stance whose push would carry the robot off the table or into a box, so it was not made; the
  // same stance was chosen again at once, for ever, the simulated clock standing still (the
  // 30-trial re-run hung there). Now that stance is passed over and the delivery ends.
  const ExperimentContext ctx = sweep_context("irregular-corner", "clutter");
  const auto specs = obstacle_specs(ctx.scenes, {"clutter"}, {"irregular-corner"}, {"A"}, 26,
                                    {"planned"}, 1, {25, 26});
  ASSERT_EQ(specs.size(), 1u);
  ASSERT_EQ(specs[0].trial, 25);
  const std::vector<TrialOutcome> r = run_trials(ctx, specs);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_TRUE(r[0].result.success()) << outcome_name(r[0].result.outcome);
  EXPECT_GT(r[0].result.time, 345.0);  // it went on past where it hung
  EXPECT_LE(r[0].result.time, 1200.0);
}

/// The outcomes of clutter's `trials` of `object` from `start`, as the sweep runs them, with
/// `change` applied to the context (its delivery and planned parameters) first.
std::vector<Outcome> clutter_trials(const std::string& object, const std::string& start,
                                    const std::vector<int>& trials,
                                    const std::function<void(ExperimentContext&)>& change) {
  ExperimentContext ctx = sweep_context(object, "clutter");
  change(ctx);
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
  // clutter / L-shape / A, trials 8 and 9 of the sweep: the special case chose a stance free as
  // a point but closed off (between the object and the table's edge, or a box), the robot could
  // not get there, and the stances chosen next were the same within millimetres, 40 plans over.
  // Both end stuck so. Ruling out a stance's neighbours (4 cm) while the object lies there, and
  // turning the push off the goal direction until a stance is usable, delivers them.
  const auto off = clutter_trials("L-shape", "A", {8, 9},
                                  [](ExperimentContext& c) { c.delivery.unreached_radius = 0.0; });
  const auto on = clutter_trials("L-shape", "A", {8, 9}, [](ExperimentContext&) {});
  ASSERT_EQ(on.size(), 2u);
  EXPECT_EQ(count_of(off, Outcome::kSuccess), 0);  // the case is one the rule is for
  EXPECT_EQ(count_of(on, Outcome::kSuccess), 2);
}

TEST(PlannedDelivery, SteeringStopsShortOfTheTablesEdge) {
  // clutter / L-shape / E, trial 25: the general case steered the robot on past the goal's
  // pocket and off the table's edge (out of bounds 7 cm from the goal). Steering that would
  // carry it within its radius of the edge hands over to the special case.
  const auto r = clutter_trials("L-shape", "E", {25}, [](ExperimentContext&) {});
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0], Outcome::kSuccess) << outcome_name(r[0]);
}

TEST(PlannedDelivery, APushTowardTheTablesEdgeStopsShort) {
  // clutter / irregular-corner / F, trial 0: the way ran 10 cm inside the table's edge below a
  // box, and a push drove the marker over the edge. The guard now also stops a push when the
  // marker comes within 5 cm of the edge (and nearer than the leg began).
  const auto off = clutter_trials("irregular-corner", "F", {0},
                                  [](ExperimentContext& c) { c.planned.guard_edge = 0.0; });
  const auto on = clutter_trials("irregular-corner", "F", {0}, [](ExperimentContext&) {});
  ASSERT_EQ(on.size(), 1u);
  EXPECT_EQ(off[0], Outcome::kOutOfBounds) << outcome_name(off[0]);
  EXPECT_EQ(on[0], Outcome::kSuccess) << outcome_name(on[0]);
}

TEST(PlannedDelivery, ALegThatMakesNoHeadwayIsPlannedAgain) {
  // clutter / scissors / F, trials 7 and 8: the object lay against a box's face and the pushes
  // took it to and fro along it, one leg for 700 s, until the 1200 s ran out. A leg that brings
  // the object no 1 cm nearer its sub-goal in 150 s now ends, and a new way is planned.
  const auto off = clutter_trials("scissors", "F", {7, 8},
                                  [](ExperimentContext& c) { c.delivery.leg_stall_time = 0.0; });
  const auto on = clutter_trials("scissors", "F", {7, 8}, [](ExperimentContext&) {});
  ASSERT_EQ(on.size(), 2u);
  EXPECT_EQ(count_of(off, Outcome::kTimeout), 2);
  EXPECT_EQ(count_of(on, Outcome::kSuccess), 2);
}

TEST(PlannedDelivery, NearTheGoalWhereNoWayIsFoundTheStraightWayIsTaken) {
  // clutter / irregular-corner / C, trial 19: at 508 s the object lay 10 cm from the goal, in the
  // goal's pocket by the table's edge, where the clearances leave the planner no way (100,000
  // iterations); the delivery ended no_path with the goal in reach. Within 20 cm, where the
  // object moved straight would touch nothing, the straight way is taken.
  const auto off = clutter_trials("irregular-corner", "C", {19},
                                  [](ExperimentContext& c) { c.planned.direct_radius = 0.0; });
  const auto on = clutter_trials("irregular-corner", "C", {19}, [](ExperimentContext&) {});
  ASSERT_EQ(on.size(), 1u);
  EXPECT_EQ(off[0], Outcome::kNoPath) << outcome_name(off[0]);
  EXPECT_EQ(on[0], Outcome::kSuccess) << outcome_name(on[0]);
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
  const DeliveryResult r =
      deliver_planned(rig, reg, scene.goal, params_for(o), o.marker_footprint());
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
  const DeliveryResult r =
      deliver_planned(rig, reg, goal, params_for(o), o.marker_footprint(), obstacles);
  ASSERT_TRUE(told);
  EXPECT_GE(r.replans, 1);
  EXPECT_TRUE(r.success()) << outcome_name(r.outcome) << " after " << r.time << " s";
  // The marker never entered the new box.
  for (Vec2 q : r.object_track) EXPECT_FALSE(contains(box, q)) << q.x << ", " << q.y;
}

TEST(PlannedDelivery, AGoalWithNoRoomIsNoPathAtOnce) {
  const SceneDef scene = test::scene("corridor");
  const ObjectDef o = test::object("L-shape");
  Rig rig(scene, o, scene.start_named("C"), 10);
  KernelRegression reg(l_shape_strategy());
  const DeliveryResult r =
      deliver_planned(rig, reg, {0.05, 0.5}, params_for(o), o.marker_footprint());  // by the wall
  EXPECT_EQ(r.outcome, Outcome::kNoPath);
  EXPECT_EQ(r.pushes, 0);
  EXPECT_LT(r.time, 1.0);
}

}  // namespace
}  // namespace pushbench
