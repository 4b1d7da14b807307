#include "engine/session/session.h"

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <thread>

#include "engine/collect/collect.h"
#include "engine/deliver/dipole.h"
#include "engine/deliver/planned.h"
#include "tests/test_util.h"

namespace pushbench {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) { return test::fresh_temp_dir("session-" + name); }

Command deliver(Vec2 goal, const std::string& method = "dipole") {
  Command c;
  c.kind = Command::Kind::kDeliver;
  c.goal = goal;
  c.method = method;
  return c;
}

Command simple(Command::Kind k) {
  Command c;
  c.kind = k;
  return c;
}

/// A session whose engine runs in a thread of its own, unpaced, joined at the end.
struct Running {
  explicit Running(SessionOptions o) : session(std::move(o)), thread([this] { session.run(); }) {}
  ~Running() {
    session.shutdown();
    thread.join();
  }
  /// Waits for a state (not a time): polls until `pred` holds.
  template <class P>
  SessionState until(P pred) {
    while (true) {
      SessionState s = session.state();
      if (pred(s)) return s;
      std::this_thread::yield();
    }
  }
  Session session;
  std::thread thread;
};

SessionOptions options(const std::string& object, const fs::path& dir) {
  SessionOptions o;
  o.object = object;
  o.strategy_dir = dir.string();
  o.speed = 0;  // unpaced: the tests wait for states, never for times
  o.sync = false;
  return o;
}

TEST(Session, DeliversThroughTheQueueAndReportsTheResult) {
  const fs::path dir = temp_dir("deliver");
  Running r(options("disk", dir));
  const Reply rep = r.session.submit(deliver({0.3, 0.1}));
  ASSERT_TRUE(rep.ok()) << rep.error;
  EXPECT_EQ(rep.job, 1);
  const SessionState s = r.until([](const SessionState& s) { return !s.results.empty(); });
  ASSERT_EQ(s.results.size(), 1u);
  EXPECT_EQ(s.results[0].kind, "deliver");
  EXPECT_EQ(s.results[0].outcome, "success");
  EXPECT_LT(norm(s.object_pose.p - Vec2{0.3, 0.1}), 0.03);
  const auto events = r.session.events_since(0);
  bool started = false, finished = false;
  for (const auto& e : events)
    started |= e.kind == "job_started", finished |= e.kind == "job_finished";
  EXPECT_TRUE(started && finished);
}

TEST(Session, AutoPlansAmongObstaclesRefusesAGoalWithNoRoomAndNeedsAStrategy) {
  const fs::path dir = temp_dir("auto");
  SessionOptions o = options("disk", dir);
  o.scene = "corridor";
  Running r(std::move(o));
  // auto is a learned method: without a strategy it cannot start.
  Reply rep = r.session.submit(deliver(Vec2{0.55, 0.0}, "auto"));
  EXPECT_EQ(rep.code, Reply::Code::kConflict) << rep.error;
  Command collect = simple(Command::Kind::kCollect);
  collect.samples = 150;
  collect.evaluate = false;
  ASSERT_TRUE(r.session.submit(collect).ok());
  r.until([](const SessionState& s) { return s.job == "idle" && !s.results.empty(); });
  // Collected among the corridor's walls, the object may lie anywhere: back to the start.
  ASSERT_TRUE(r.session.submit(simple(Command::Kind::kReset)).ok());
  r.until([](const SessionState& s) { return s.job == "idle" && s.results.size() == 2; });
  // A goal where the object has no room beside the corridor's wall is refused at once, saying
  // why and naming the clearance, whatever the method: one rule for every goal.
  Reply nowhere = r.session.submit(deliver(Vec2{0.05, 0.5}, "auto"));
  EXPECT_EQ(nowhere.code, Reply::Code::kUnprocessable) << nowhere.error;
  EXPECT_EQ(nowhere.field, "goal");
  EXPECT_NE(nowhere.error.find("leaves no room for 'disk'"), std::string::npos) << nowhere.error;
  EXPECT_NE(nowhere.error.find("20 mm"), std::string::npos) << nowhere.error;
  for (const char* m : {"planned", "learned", "dipole"})
    EXPECT_EQ(r.session.submit(deliver(Vec2{0.05, 0.5}, m)).code, Reply::Code::kUnprocessable) << m;
  const Vec2 lay = r.session.state().object_pose.p;  // the corridor's start, left of the wall
  rep = r.session.submit(deliver(Vec2{0.55, 0.0}, "auto"));
  ASSERT_TRUE(rep.ok()) << rep.error;
  const SessionState done =
      r.until([](const SessionState& s) { return s.job == "idle" && s.results.size() == 3; });
  // Among the corridor's obstacles auto is the planned delivery.
  bool planned = false;
  for (const auto& e : r.session.events_since(0))
    planned |= e.job == rep.job && e.text.rfind("deliver planned: ", 0) == 0;
  EXPECT_TRUE(planned);
  // Its time limit follows the way from where the object lay: through the wall's gap, longer
  // than the straight line, and said at the start.
  ASSERT_LT(lay.x, -0.1);
  const JobResult& d = done.results[2];
  EXPECT_GT(d.way, norm(Vec2{0.55, 0.0} - lay) + 0.02);
  EXPECT_DOUBLE_EQ(d.time_limit, way_time_limit(d.way));
  bool said = false;
  for (const auto& e : r.session.events_since(0))
    said |= e.job == rep.job && e.text.find("time limit") != std::string::npos;
  EXPECT_TRUE(said);
}

TEST(Session, AGoalNoWayReachesIsRefusedWithThePlannersReasonWhateverTheMethod) {
  const fs::path dir = temp_dir("no-way");
  {  // a strategy for the disk, in the directory the second session reads
    SessionOptions o = options("disk", dir);
    o.scene = "corridor";
    Running r(std::move(o));
    Command collect = simple(Command::Kind::kCollect);
    collect.samples = 150;
    collect.evaluate = false;
    ASSERT_TRUE(r.session.submit(collect).ok());
    r.until([](const SessionState& s) { return s.job == "idle" && !s.results.empty(); });
  }
  // The corridor with its gap walled up: the goal beyond the wall has room, but no way.
  SessionOptions o = options("disk", dir);
  pushbench::Setup setup{test::scene("corridor"), test::object("disk")};
  setup.scene.obstacles.push_back({{-0.02, -0.17}, {0.02, -0.17}, {0.02, 0.37}, {-0.02, 0.37}});
  o.setup = setup;
  Running r(std::move(o));
  const Reply no_way = r.session.submit(deliver(Vec2{0.5, 0.1}, "planned"));
  EXPECT_EQ(no_way.code, Reply::Code::kUnprocessable) << no_way.error;
  EXPECT_EQ(no_way.field, "goal");
  EXPECT_NE(no_way.error.find("no way for 'disk'"), std::string::npos) << no_way.error;
  EXPECT_NE(no_way.error.find("closed off"), std::string::npos) << no_way.error;
  // No method is asked for a goal the rule refuses: the straight pushes and the dipole field
  // cannot go through the wall either.
  for (const char* m : {"auto", "learned", "dipole"})
    EXPECT_EQ(r.session.submit(deliver(Vec2{0.5, 0.1}, m)).code, Reply::Code::kUnprocessable) << m;
  // A goal on the object's own side is admitted.
  EXPECT_TRUE(r.session.submit(deliver(Vec2{-0.5, 0.1}, "learned")).ok());
}

TEST(Session, StopHaltsTheRobotWithinOneTick) {
  const fs::path dir = temp_dir("stop");
  SessionOptions o = options("L-shape", dir);
  // The true robot pose at every tick, recorded by the engine thread.
  std::mutex mu;
  std::vector<Pose2> poses;
  o.on_tick = [&](const Rig& rig) {
    std::lock_guard lk(mu);
    poses.push_back(rig.world().robot_pose());
  };
  Running r(std::move(o));
  ASSERT_TRUE(r.session.submit(deliver({0.5, -0.3})).ok());
  // Wait until the robot is driving, then stop it.
  r.until([](const SessionState& s) { return s.job == "deliver" && s.ticks > 60; });
  const Reply stop = r.session.submit(simple(Command::Kind::kStop));
  ASSERT_TRUE(stop.ok());
  EXPECT_EQ(stop.job, 1);
  const SessionState s =
      r.until([](const SessionState& s) { return s.job == "idle" && !s.results.empty(); });
  EXPECT_EQ(s.results.back().outcome, "stopped");
  // Let the idle table run on a little, then look at the poses after the stop.
  r.until([&](const SessionState& st) { return st.ticks > stop.tick + 30; });
  std::lock_guard lk(mu);
  ASSERT_GT(poses.size(), static_cast<size_t>(stop.tick + 30));
  // Tick `stop.tick` ran before the command was taken; from the next one on the robot stands.
  // poses[i] is the pose after tick i + 1. The stop was taken after tick `stop.tick`, so the
  // robot stands from there on: no travel past contact resolution (0.2 mm, 0.01 rad).
  const Pose2 at = poses[stop.tick - 1];
  for (size_t i = stop.tick; i < poses.size(); ++i) {
    EXPECT_LT(norm(poses[i].p - at.p), 2e-4) << "tick " << i + 1;
    EXPECT_LT(std::abs(wrap_angle(poses[i].theta - at.theta)), 0.01) << "tick " << i + 1;
  }
  // While it drove, it moved more than that per tick: the check above could fail.
  EXPECT_GT(norm(poses[stop.tick - 1].p - poses[stop.tick - 31].p), 0.005);
}

TEST(Session, ABusyEngineAnswersConflictNamingTheJob) {
  const fs::path dir = temp_dir("busy");
  Running r(options("L-shape", dir));
  ASSERT_TRUE(r.session.submit(deliver({0.5, -0.3})).ok());
  for (Command::Kind k :
       {Command::Kind::kCollect, Command::Kind::kReset, Command::Kind::kDeliver}) {
    Command c = simple(k);
    c.goal = {0.1, 0.1};
    c.method = "dipole";
    const Reply rep = r.session.submit(c);
    EXPECT_EQ(rep.code, Reply::Code::kConflict) << command_name(k);
    EXPECT_NE(rep.error.find("deliver (job 1)"), std::string::npos) << rep.error;
  }
  // Parameters and stop are always taken.
  Command p = simple(Command::Kind::kParams);
  p.k = 7;
  EXPECT_TRUE(r.session.submit(p).ok());
  EXPECT_TRUE(r.session.submit(simple(Command::Kind::kStop)).ok());
  const SessionState s = r.until([](const SessionState& s) { return s.job == "idle"; });
  EXPECT_EQ(s.k, 7);
}

TEST(Session, BadCommandsAreRefusedWithTheField) {
  const fs::path dir = temp_dir("bad");
  Running r(options("disk", dir));
  Reply rep = r.session.submit(deliver({5.0, 0.0}));
  EXPECT_EQ(rep.code, Reply::Code::kUnprocessable);
  EXPECT_EQ(rep.field, "goal");
  EXPECT_NE(rep.error.find("off the table"), std::string::npos) << rep.error;
  rep = r.session.submit(deliver({std::nan(""), 0.0}));
  EXPECT_EQ(rep.code, Reply::Code::kBadInput);
  rep = r.session.submit(deliver({0.1, 0.1}, "magic"));
  EXPECT_EQ(rep.field, "method");
  // No strategy for the disk in an empty directory: a learned delivery cannot start.
  rep = r.session.submit(deliver({0.1, 0.1}, "learned"));
  EXPECT_EQ(rep.code, Reply::Code::kConflict);
  EXPECT_EQ(rep.field, "strategy");
  Command p = simple(Command::Kind::kParams);
  p.k = 99;
  EXPECT_EQ(r.session.submit(p).field, "k");
  p = simple(Command::Kind::kParams);
  p.kw = -1;
  EXPECT_EQ(r.session.submit(p).field, "kw");
  Command reset = simple(Command::Kind::kReset);
  reset.name = "Z";
  rep = r.session.submit(reset);
  EXPECT_EQ(rep.code, Reply::Code::kUnprocessable);
  EXPECT_EQ(rep.field, "start");
  Command obj = simple(Command::Kind::kObject);
  obj.name = "no-such-object";
  EXPECT_EQ(r.session.submit(obj).code, Reply::Code::kUnprocessable);
  // Nothing of it started a job.
  EXPECT_TRUE(r.session.state().results.empty());
}

TEST(Session, CollectionIsOnDiskAsItGoesAndARestartGoesOnFromIt) {
  const fs::path dir = temp_dir("collect");
  const std::string file = (dir / "disk.csv").string();
  {
    Running r(options("disk", dir));
    Command c = simple(Command::Kind::kCollect);
    c.samples = 400;
    c.evaluate = false;
    ASSERT_TRUE(r.session.submit(c).ok());
    r.until([](const SessionState& s) { return s.initial >= 30; });
    // Rows are on disk while the collection runs.
    const PushStrategy mid = load_strategy(file);
    EXPECT_GE(mid.samples.size(), 20u);
    ASSERT_TRUE(r.session.submit(simple(Command::Kind::kStop)).ok());
    const SessionState s =
        r.until([](const SessionState& s) { return s.job == "idle" && !s.results.empty(); });
    EXPECT_EQ(s.results.back().outcome, "stopped");
    // The file is complete after the stop: everything the session holds.
    EXPECT_EQ(load_strategy(file).samples.size(), static_cast<size_t>(s.samples));
  }
  const size_t had = load_strategy(file).samples.size();
  ASSERT_GE(had, 30u);
  {
    Running r(options("disk", dir));
    EXPECT_EQ(r.session.state().samples, static_cast<int>(had));
    Command c = simple(Command::Kind::kCollect);
    c.samples = static_cast<int>(had) + 10;
    c.evaluate = false;
    ASSERT_TRUE(r.session.submit(c).ok());
    const SessionState s =
        r.until([](const SessionState& s) { return s.job == "idle" && !s.results.empty(); });
    EXPECT_EQ(s.results.back().outcome, "done");
    const PushStrategy st = load_strategy(file);
    EXPECT_EQ(st.samples.size(), had + 10);
    EXPECT_EQ(st.meta.at("object"), "disk");
  }
}

TEST(Session, ActiveCollectionFillsTheBinsAndSaysSoInTheFile) {
  const fs::path dir = temp_dir("active");
  const std::string file = (dir / "L-shape.csv").string();
  {
    Running r(options("L-shape", dir));
    Command c = simple(Command::Kind::kCollect);
    c.samples = 40;
    c.evaluate = false;
    c.active = true;
    ASSERT_TRUE(r.session.submit(c).ok());
    const SessionState s =
        r.until([](const SessionState& s) { return s.job == "idle" && !s.results.empty(); });
    EXPECT_EQ(s.results.back().outcome, "done");
  }
  const PushStrategy st = load_strategy(file);
  ASSERT_EQ(st.samples.size(), 40u);
  EXPECT_EQ(collection_of(st.meta), "active");
  EXPECT_GE(coverage_of(st.samples).control_filled(), 0.9);
  EXPECT_GE(std::stod(st.meta.at("coverage_filled")), 0.9);
  {
    Running r(options("L-shape", dir));  // then random pushes on top: a mixed strategy
    Command c = simple(Command::Kind::kCollect);
    c.samples = 45;
    c.evaluate = false;
    ASSERT_TRUE(r.session.submit(c).ok());
    r.until([](const SessionState& s) { return s.job == "idle" && !s.results.empty(); });
  }
  EXPECT_EQ(collection_of(load_strategy(file).meta), "mixed");
}

TEST(Session, LearnedDeliveryShowsTheChosenSamples) {
  const fs::path dir = temp_dir("learned");
  // A small strategy collected on the spot.
  const pushbench::Setup setup = load_setup("default", "disk");
  Rig rig(setup.scene, setup.object, setup.scene.start, 3);
  CollectParams P = collect_params_for(setup.object);
  P.samples = 150;
  KernelRegression reg({});
  Rng rng(3);
  collect_strategy(rig, reg, P, rng);
  PushStrategy st;
  st.meta["object"] = "disk";
  st.samples = reg.samples();
  save_strategy(st, (dir / "disk.csv").string());

  SessionOptions o = options("disk", dir);
  o.publish_period = 0;  // a view per tick
  std::mutex mu;
  size_t most_chosen = 0;
  double weight_sum = 0;
  std::atomic<Running*> running{nullptr};
  o.on_tick = [&](const Rig&) {
    Running* rr = running.load();
    if (!rr) return;
    const SceneView v = rr->session.view();
    std::lock_guard lk(mu);
    if (v.chosen.size() > most_chosen) {
      most_chosen = v.chosen.size();
      weight_sum = 0;
      for (const auto& c : v.chosen) weight_sum += c.weight;
    }
  };
  Running r(std::move(o));
  running = &r;
  EXPECT_EQ(r.session.state().samples, 150);
  ASSERT_TRUE(r.session.submit(deliver({-0.3, 0.2}, "learned")).ok());
  const SessionState s = r.until([](const SessionState& s) { return !s.results.empty(); });
  running = nullptr;
  EXPECT_EQ(s.results[0].outcome, "success");
  std::lock_guard lk(mu);
  EXPECT_EQ(most_chosen, 5u);  // k = 5
  EXPECT_NEAR(weight_sum, 1.0, 1e-9);
}

TEST(Session, BatchJobGivesTheResultOfTheDirectCall) {
  // `deliver` on the command line runs through Session::run_job: it must be the same delivery.
  const pushbench::Setup setup = load_setup("fig10", "L-shape");
  const StartPose& start = setup.scene.start_named("A");
  SessionOptions o;
  o.scene = "fig10";
  o.object = "L-shape";
  o.start = "A";
  o.seed = 11;
  o.speed = 0;
  o.publish = false;
  Session session(o);
  const Reply rep = session.run_job(deliver(setup.scene.goal));
  ASSERT_TRUE(rep.ok());
  Rig rig(setup.scene, setup.object, start, 11);
  rig.tracker().set_goal(setup.scene.goal);
  DeliveryRequest P = delivery_to(setup.scene.goal);
  P.object_radius = setup.object.marker_bounding_radius();
  const DeliveryResult direct = deliver_dipole(rig, P);
  EXPECT_EQ(session.last_delivery().outcome, direct.outcome);
  EXPECT_EQ(session.last_delivery().pushes, direct.pushes);
  EXPECT_EQ(session.last_delivery().time, direct.time);
  EXPECT_EQ(session.rig().trajectory_hash(), rig.trajectory_hash());
}

}  // namespace
}  // namespace pushbench
