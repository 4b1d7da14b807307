#include "engine/deliver/deliver.h"

#include <gtest/gtest.h>

#include "engine/collect/collect.h"
#include "engine/deliver/dipole.h"
#include "engine/experiment/experiment.h"
#include "engine/scene/random_object.h"
#include "engine/strategy/strategy.h"
#include "tests/scenarios/collected.h"
#include "tests/test_util.h"

namespace pushbench {
namespace {

/// A strategy collected in the test itself: a few hundred random pushes on the default scene.
std::vector<PushSample> collect(const ObjectDef& o, int samples, uint64_t seed) {
  const SceneDef scene = test::scene();
  Rig rig(scene, o, scene.start, seed);
  CollectParams P = collect_params_for(o);
  P.samples = samples;
  KernelRegression reg({});
  Rng rng(seed);
  collect_strategy(rig, reg, P, rng);
  return reg.samples();
}

const Vec2 kGoals[] = {{0.45, 0.25}, {-0.45, 0.20}, {0.35, -0.30}, {-0.40, -0.25}, {0.0, 0.35},
                       {0.55, 0.0},  {-0.55, 0.0},  {0.20, 0.40},  {-0.20, -0.40}, {0.0, -0.35}};
constexpr int kDeliveries = 10;

/// Deliveries to the ten goals; with `headings`, goal i also asks for heading i % 4 * 90 deg.
int deliveries(const char* name, const std::vector<PushSample>& strategy, bool headings = false) {
  const SceneDef scene = test::scene();
  const ObjectDef o = test::object(name);
  int ok = 0;
  for (int i = 0; i < kDeliveries; ++i) {
    Rig rig(scene, o, scene.start, 100 + i);
    KernelRegression reg(strategy);
    DeliveryRequest P;
    P.goal.position = kGoals[i];
    P.object_radius = o.marker_bounding_radius();
    if (headings) P.goal.heading = wrap_angle(0.5 * kPi * (i % 4));
    const DeliveryResult r = deliver_learned(rig, reg, P);
    const Pose2 truth = rig.world().object_marker_pose();
    const double truth_error = norm(truth.p - kGoals[i]);
    // The true heading error, with the tracker's noise allowed for as the position's 3 mm is.
    const double heading_error =
        headings ? std::abs(wrap_angle(truth.theta - *P.goal.heading)) : 0.0;
    const bool within = truth_error < P.goal.tolerance + 0.003 &&
                        heading_error < P.goal.heading_tolerance + deg2rad(1.0);
    if (r.success()) {
      EXPECT_TRUE(within) << name << " goal " << i << ": " << truth_error << " m, "
                          << rad2deg(heading_error) << " deg";
    }
    if (r.success() && headings) {
      // The heading error falls over the delivery: the judge's last sample is within the
      // tolerance, and it is below the first unless the object started close to the heading.
      EXPECT_FALSE(r.heading_errors.empty()) << name << " goal " << i;
      if (r.heading_errors.empty()) continue;
      EXPECT_LE(r.heading_errors.back(), P.goal.heading_tolerance);
      EXPECT_NEAR(r.final_heading_error, wrap_angle(*P.goal.heading - truth.theta), deg2rad(1.0));
      if (r.heading_errors.front() > P.goal.heading_tolerance) {
        EXPECT_LT(r.heading_errors.back(), r.heading_errors.front());
      }
    }
    ok += r.success() && within;
  }
  return ok;
}

TEST(Goal, ACoverageGoalIsJudgedOnTheOutlineAndThePapersRuleStaysTheDefault) {
  const SceneDef scene = test::scene();
  const ObjectDef L = test::object("L-shape");
  const Polygon footprint = L.marker_footprint();
  const Goal paper = make_goal({0.2, 0.1}, 0.5, {}, footprint);
  EXPECT_EQ(paper.tolerance, kSuccessRadius);
  EXPECT_EQ(paper.heading_tolerance, kHeadingTolerance);
  EXPECT_FALSE(paper.tight());
  GoalTolerance t;
  t.coverage = 0.95;
  const Goal g = make_goal({0.2, 0.1}, 0.5, t, footprint);
  EXPECT_TRUE(g.tight());
  const Pose2 at = g.pose();
  EXPECT_NEAR(goal_coverage(g, at), 1.0, 1e-12);
  auto ends = [&](const Pose2& X) { return judge(scene, g, X, {-0.6, -0.5}, 10.0, 480.0); };
  EXPECT_EQ(ends(at), Outcome::kSuccess);
  // 1.5 cm off: inside the paper's 2.2 cm, short of 95 % covered.
  const Pose2 off{at.p + Vec2{0.015, 0.0}, at.theta};
  EXPECT_LT(goal_coverage(g, off), 0.95);
  EXPECT_FALSE(ends(off).has_value());
  EXPECT_EQ(judge(scene, paper, off, {-0.6, -0.5}, 10.0, 480.0), Outcome::kSuccess);
  // 2 mm and half a degree: covered.
  const Pose2 near{at.p + Vec2{0.002, 0.0}, at.theta + deg2rad(0.5)};
  EXPECT_GE(goal_coverage(g, near), 0.95);
  EXPECT_EQ(ends(near), Outcome::kSuccess);
  // Time still runs out, and the table's edge still counts.
  EXPECT_EQ(judge(scene, g, off, {-0.6, -0.5}, 500.0, 480.0), Outcome::kTimeout);
  // The end of a delivery carries its pose, errors and coverage.
  DeliveryResult r;
  record_end(g, near, r);
  EXPECT_EQ(r.final_pose.p.x, near.p.x);
  EXPECT_NEAR(r.final_error, 0.002, 1e-12);
  EXPECT_NEAR(r.final_heading_error, -deg2rad(0.5), 1e-12);
  EXPECT_EQ(r.coverage, goal_coverage(g, near));
  EXPECT_EQ(r.best_coverage, r.coverage);
}

TEST(TrackRecorder, CountsTravelNotTheTrackersNoise) {
  // The tracker's noise (0.5 mm a frame on the default scene) on a resting object and a
  // robot standing still: summed frame to frame it would be about 20 mm a second.
  const SceneDef scene = test::scene();
  ASSERT_GT(scene.tracking.position_noise, 0.0);
  Rig rig(scene, test::object("disk"), scene.start, 3);
  DeliveryResult r;
  const TrackRecorder rec(rig, r, false, delivery_to({0.5, 0.0}).goal, rig.time());
  double raw = 0.0;  // m, the robot's tracked path summed frame to frame
  Vec2 last = rig.state().X_WR.p;
  for (int i = 0; i < 300; ++i) {  // 10 s
    rig.command(0.0, 0.0);
    rig.tick();  // the recorder samples every tick by itself
    raw += norm(rig.state().X_WR.p - last);
    last = rig.state().X_WR.p;
  }
  EXPECT_GT(raw, 0.05);            // the noise alone, frame to frame
  EXPECT_LT(r.robot_path, 0.005);  // counted in 2 mm steps: nearly none
  EXPECT_LT(r.object_path, 0.005);
  // Driving straight away from the object, the robot's path is its travel.
  const Vec2 p0 = rig.state().X_WR.p;
  for (int i = 0; i < 120; ++i) {  // 4 s at 5 cm/s
    rig.command(-0.05, 0.0);
    rig.tick();
  }
  const double travel = norm(rig.state().X_WR.p - p0);
  ASSERT_GT(travel, 0.15);
  EXPECT_NEAR(r.robot_path, travel, kPathStep);
}

TEST(TrackRecorder, AWalkRoundTheCircleCountsItsArcAndKeepsATrackPointEveryTick) {
  // The recorder once sampled only where a job asked it to (steering, the end of a push), so
  // a walk round the bound-all circle counted as the chord from where it began to where it
  // ended, and the robot's track showed no point of it.
  const SceneDef scene = test::scene("fig10");
  const ObjectDef o = test::object("L-shape");
  Rig rig(scene, o, scene.start, 4);
  const Pose2 X_WO = rig.settle().X_WO;
  const BoundAllCircle c = bound_all(rig, X_WO.p, o.marker_bounding_radius());
  move_to(rig, c.centre + unit(0.0) * c.radius);  // on the circle, east of the marker
  DeliveryResult r;
  const long ticks0 = rig.ticks();
  {
    const TrackRecorder rec(rig, r, true, delivery_to({0.5, 0.0}).goal, rig.time());
    ASSERT_TRUE(walk_bound_all_circle(rig, c, kPi));  // half way round, to the west
  }
  const double arc = kPi * c.radius, chord = 2.0 * c.radius;  // m
  EXPECT_NEAR(r.robot_path, arc, 0.1 * arc) << "the chord is " << chord << " m";
  EXPECT_EQ(static_cast<long>(r.robot_track.size()), rig.ticks() - ticks0);
  // Gone with its delivery: the rig's ticks no longer reach it.
  const double path = r.robot_path;
  move_forward(rig, -0.05);
  EXPECT_EQ(r.robot_path, path);
}

TEST(Delivery, CollectedStrategyDeliversDiskAndLShapeToEveryGoal) {
  // The learned delivery on a free table succeeds every time (Fig. 11: 100 % in every cell),
  // here with strategies of 250 and 300 random pushes, to ten goals round the table.
  const int disk = deliveries("disk", collect(test::object("disk"), 250, 21));
  const int l_shape = deliveries("L-shape", collect(test::object("L-shape"), 300, 22));
  std::printf("learned: disk %d/%d, L-shape %d/%d\n", disk, kDeliveries, l_shape, kDeliveries);
  EXPECT_EQ(disk, kDeliveries);
  EXPECT_EQ(l_shape, kDeliveries);
}

TEST(Delivery, GoalsWithAHeadingAreReachedWithinTheTolerance) {
  // The L-shape's strategy, asked for four headings in turn: the rotation each sample holds is
  // enough to finish within 2.2 cm and 10 degrees.
  const int l_shape = deliveries("L-shape", collect(test::object("L-shape"), 300, 22), true);
  std::printf("learned with heading: L-shape %d/%d\n", l_shape, kDeliveries);
  EXPECT_EQ(l_shape, kDeliveries);
}

TEST(Delivery, DipoleDeliversTheDisk) {
  const SceneDef scene = test::scene();
  const ObjectDef o = test::object("disk");
  int ok = 0;
  for (int i = 0; i < kDeliveries; ++i) {
    Rig rig(scene, o, scene.start, 200 + i);
    ok += deliver_dipole(rig, delivery_to(kGoals[i])).success();
  }
  std::printf("dipole: disk %d/%d\n", ok, kDeliveries);
  EXPECT_GE(ok, kDeliveries - 1);  // the baseline: a disk is its easy case, not a sure one
}

// A strategy whose stances are far but possible (10 m away) sends the robot off on a long
// manoeuvre; the time limit still ends the delivery at the limit, not after the manoeuvre.
TEST(Delivery, TheTimeLimitHoldsInsideManoeuvres) {
  const SceneDef scene = test::scene();
  const ObjectDef o = test::object("box");
  std::vector<PushSample> far;
  for (int i = 0; i < 20; ++i) {
    const double a = 2.0 * kPi * i / 20.0;
    far.push_back({unit(a) * 10.0, unit(a + kPi) * 0.05, unit(a + kPi) * 0.03, 0.0});
  }
  for (double limit : {3.0, 10.0}) {
    Rig rig(scene, o, scene.start, 7);
    KernelRegression reg(far);
    DeliveryRequest P;
    P.goal.position = {0.45, 0.25};
    P.options.time_limit = limit;
    const double t0 = rig.time();
    const DeliveryResult r = deliver_learned(rig, reg, P);
    EXPECT_EQ(r.outcome, Outcome::kTimeout) << outcome_name(r.outcome);
    EXPECT_LE(rig.time() - t0, limit + rig.period() + 1e-9);
    EXPECT_LE(r.time, limit + rig.period() + 1e-9);
    EXPECT_TRUE(std::isinf(rig.time_limit())) << "the job's limit ends with the job";
  }
  Rig rig(scene, o, scene.start, 8);
  DeliveryRequest D;
  D.goal.position = {0.45, 0.25};
  D.options.time_limit = 2.0;
  const double t0 = rig.time();
  EXPECT_EQ(deliver_dipole(rig, D).outcome, Outcome::kTimeout);
  EXPECT_LE(rig.time() - t0, 2.0 + rig.period() + 1e-9);
}

TEST(Delivery, DipoleCountsPushesFromWhatTheCameraSees) {
  const SceneDef scene = test::scene();
  const ObjectDef o = test::object("disk");
  Rig rig(scene, o, scene.start, 201);
  DeliveryRequest D;
  D.goal.position = kGoals[0];
  const DeliveryResult r = deliver_dipole(rig, D);
  ASSERT_TRUE(r.success());
  // At least one push, and far fewer episodes than frames of object motion: noise alone does
  // not start one.
  EXPECT_GE(r.pushes, 1);
  EXPECT_LE(r.pushes, 40);
}

TEST(Delivery, DipoleFieldPointsWhereTheDesignSays) {
  const Vec2 object{0, 0}, goal{1, 0};
  const Vec2 behind = dipole_direction({-0.2, 0.0}, object, goal, 2.0);
  EXPECT_NEAR(behind.x, 1.0, 1e-12);  // push toward the goal
  const Vec2 beside = dipole_direction({0.0, 0.2}, object, goal, 2.0);
  EXPECT_NEAR(beside.x, -1.0, 1e-12);  // back off and circle round
}

TEST(Delivery, SpecialCaseRepositionsAndThenGainsOnTheGoal) {
  // A strategy whose only push from where the robot stands moves the object away from the goal
  // (to -x), while pushes from the other side move it toward the goal (+x).
  const ObjectDef o = test::object("disk");
  std::vector<PushSample> d;
  for (int i = 0; i < 5; ++i) {
    const double y = 0.004 * (i - 2);
    PushSample from_right;  // robot right of the disk pushing -x: object goes -x
    from_right.p = {0.14, y};
    from_right.r = {-0.06, 0.0};
    from_right.s = {-0.03, 0.0};
    d.push_back(from_right);
    PushSample from_left = from_right;  // robot left pushing +x: object goes +x
    from_left.p = {-0.14, y};
    from_left.r = {0.06, 0.0};
    from_left.s = {0.03, 0.0};
    d.push_back(from_left);
  }
  SceneDef scene = test::scene();
  StartPose st;
  st.object = {{0.0, 0.0}, 0.0};
  st.robot = {0.14, 0.0};
  st.robot_heading = kPi;  // facing the disk from its right
  Rig rig(scene, o, st, 7);
  // General case with p on the right and the goal at +x: the nearest samples in (p, s) are the
  // from_right ones (p matches exactly), so the first push moves the object away from the goal.
  const Vec2 goal{0.40, 0.0};
  KernelRegression reg(d);
  DeliveryRequest P;
  P.goal.position = goal;
  P.object_radius = o.marker_bounding_radius();
  P.options.time_limit = 200.0;
  const DeliveryResult r = deliver_learned(rig, reg, P);
  EXPECT_GE(r.repositions, 1);
  EXPECT_TRUE(r.success()) << outcome_name(r.outcome) << " error " << r.final_error;
  EXPECT_LT(norm(rig.world().object_marker_pose().p - goal), 0.03);
}

// The placement sweep's report set (seed 2): trials whose object was carried off the table on
// a curve by pushes that each went the goal's way (steered, or followed through). Each now takes
// a new stance once the object heads for an edge nearer than its goal lies, and is placed.
TEST(Delivery, AnObjectHeadingOffTheTableOnACurveIsTakenToANewStance) {
  const SceneDef scene = test::scene("fig10");
  ExperimentContext ctx;
  ctx.scene = scene;
  ctx.options.time_limit = 600.0;
  ctx.tolerance.coverage = 0.95;
  ctx.threads = 2;
  // (generated shape, trial): those of `experiment placement --seed 2 --objects unseen-00,...`
  // on `generate-objects --seed 2` (as assets) that went off the table so.
  const std::vector<std::pair<int, int>> cases = {{3, 49}, {5, 46}, {5, 74}, {8, 71}};
  std::vector<TrialSpec> specs;
  for (const auto& [index, trial] : cases) {
    const ObjectDef o = random_object(2, index);
    if (!ctx.objects.count(o.name)) {
      // As the sweep has it: collected on fig10 with the sweep's seed, read back from its file.
      PushStrategy st;
      st.samples = test::collected(scene, o, 2);
      const std::string file = testing::TempDir() + "/" + o.name + ".csv";
      save_strategy(st, file);
      ctx.strategies[strategy_key(o.name, "place")] = load_strategy(file).samples;
      ctx.objects[o.name] = o;
    }
    const auto all = placement_specs(scene, ctx.objects, {o.name}, trial + 1, 2);
    specs.push_back(all.at(trial));
  }
  for (const TrialOutcome& t : run_trials(ctx, specs)) {
    EXPECT_NE(t.result.outcome, Outcome::kOutOfBounds) << t.spec.object << " #" << t.spec.trial;
    EXPECT_TRUE(t.result.success())
        << t.spec.object << " #" << t.spec.trial << ": " << outcome_name(t.result.outcome);
  }
}

/// Trials of the edge placement sweep (`experiment placement --goals edge`, seed 1, the tuning
/// set), as the sweep runs them: each object by the name the sweep was given (a paper object's,
/// or a generated shape's path, out/unseen/unseen-NN.json of `generate-objects --seed 1`),
/// collected on fig10 with seed 1 and read back from its file.
std::vector<TrialOutcome> edge_trials(
    const std::vector<std::pair<std::string, std::vector<int>>>& cases) {
  const SceneDef scene = test::scene("fig10");
  ExperimentContext ctx;
  ctx.scene = scene;
  ctx.options.time_limit = 600.0;
  ctx.record_tracks = true;
  ctx.tolerance.coverage = 0.95;
  ctx.threads = 2;
  std::vector<TrialSpec> specs;
  for (const auto& [name, trials] : cases) {
    const std::string unseen = "out/unseen/unseen-";
    const ObjectDef o = name.rfind(unseen, 0) == 0
                            ? random_object(1, std::stoi(name.substr(unseen.size(), 2)))
                            : test::object(name);
    ctx.objects[name] = o;
    PushStrategy st;
    st.samples = test::collected(scene, o, 1);
    const std::string file = testing::TempDir() + "/edge-" + o.name + ".csv";
    save_strategy(st, file);
    ctx.strategies[strategy_key(name, "place")] = load_strategy(file).samples;
    const auto all = placement_specs(scene, ctx.objects, {name}, trials.back() + 1, 1, {}, true);
    for (int t : trials) specs.push_back(all.at(t));
  }
  return run_trials(ctx, specs);
}

/// How far the robot's centre came past the table's edge in the trial, at most (m; negative:
/// it stayed inside).
double past_the_edge(const SceneDef& scene, const TrialOutcome& t) {
  const Vec2 half = scene.table_size * 0.5;
  double beyond = -1.0;
  for (Vec2 p : t.result.robot_track)
    beyond = std::max(beyond, std::max(std::abs(p.x) - half.x, std::abs(p.y) - half.y));
  return beyond;
}

// Edge placement trials where the push back from the edge needed a stance off the table and the
// robot walked there, out of bounds. The delivery now takes the strategy's push most nearly the
// way wanted whose stance keeps the robot's centre on the table, and stops its pushes short of
// the edge: every one is placed, and the robot's track never leaves the table.
TEST(Delivery, AnObjectByTheEdgeIsPushedBackWithoutStandingOffTheTable) {
  const SceneDef scene = test::scene("fig10");
  for (const TrialOutcome& t : edge_trials({{"irregular", {44, 59, 76, 83, 88}},
                                            {"irregular-corner", {11, 19, 30, 51}},
                                            {"L-shape", {45, 51}},
                                            {"scissors", {94}},
                                            {"snake-shape", {16}}})) {
    const std::string which = t.spec.object + " #" + std::to_string(t.spec.trial);
    EXPECT_TRUE(t.result.success()) << which << ": " << outcome_name(t.result.outcome);
    EXPECT_LT(past_the_edge(scene, t), 0.0) << which << ": the robot went past the edge";
  }
}

// Edge placement trials (the same tuning set) where no push the strategy holds the way wanted
// had a stance on the table, and the robot walked to one off it anyway (nine), or where a push
// turning the object at its goal carried the robot over the edge (unseen-08 #35). A stance the
// robot cannot stand at is now never walked to (another is chosen next round), and the turning
// and placing pushes stop short of the edge as the others do: none of these trials takes the
// robot past the edge, whatever their outcome.
TEST(Delivery, NoWalkOrPushTakesTheRobotPastTheEdgeWhenNoStanceOnTheTablePushesTheWayWanted) {
  const SceneDef scene = test::scene("fig10");
  const std::string u = "out/unseen/unseen-";
  for (const TrialOutcome& t : edge_trials({{"irregular", {91}},
                                            {"wire-cutter", {11}},
                                            {u + "01.json", {8, 99}},
                                            {u + "02.json", {82}},
                                            {u + "03.json", {78}},
                                            {u + "05.json", {59}},
                                            {u + "06.json", {24}},
                                            {u + "08.json", {32, 35}}})) {
    const std::string which = t.spec.object + " #" + std::to_string(t.spec.trial);
    EXPECT_LT(past_the_edge(scene, t), 0.0)
        << which << " (" << outcome_name(t.result.outcome) << "): the robot went "
        << past_the_edge(scene, t) << " m past the edge";
  }
}

// Edge placement trials of the same tuning set whose object lay against the edge with no push
// the way wanted from a stance on the table, and which waited out the time limit there once the
// robot no longer walked off to such a stance. The special case now first draws the object away
// from the edge (the strategy's usable push most nearly straight in from the nearest edge): each
// is placed, the robot kept to the table.
TEST(Delivery, AnObjectAgainstTheEdgeIsFirstDrawnAwayFromItWhenNoStanceOnTheTablePushesItHome) {
  const SceneDef scene = test::scene("fig10");
  const std::string u = "out/unseen/unseen-";
  for (const TrialOutcome& t :
       edge_trials({{"wire-cutter", {11}}, {u + "01.json", {99}}, {u + "05.json", {59}}})) {
    const std::string which = t.spec.object + " #" + std::to_string(t.spec.trial);
    EXPECT_TRUE(t.result.success()) << which << ": " << outcome_name(t.result.outcome);
    EXPECT_LT(past_the_edge(scene, t), 0.0) << which << ": the robot went past the edge";
  }
}

}  // namespace
}  // namespace pushbench
