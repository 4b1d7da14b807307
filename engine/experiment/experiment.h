// The sweeps: the Fig. 11 table, the Fig. 9 learning curves, goal headings, the obstacle sweep
// and strategy transfer. Trials run in parallel, each deterministic from its own seed, and can be
// sharded; their reports are engine/report's.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/collect/collect.h"
#include "engine/control/scenario.h"
#include "engine/deliver/dipole.h"
#include "engine/deliver/planned.h"

namespace pushbench {

/// One delivery of the table or of a learning curve.
struct TrialSpec {
  std::string scene;  // scene of the trial; empty: the context's (table, learning)
  std::string object;
  std::string start;   // named start of the scene; "random": drawn from the trial's seed
  std::string method;  // "learned" (straight to the goal), "active" (the same with an actively
                       // collected strategy), "planned", "dipole", "pose" or "place" (to a
                       // pose, judged by the context's tolerance)
  int trial = 0;       // 0-based repetition
  int samples = 0;     // learning curve: strategy prefix length (0 = whole strategy)
  Vec2 goal;           // m
  uint64_t seed = 0;
  // The goal's heading (rad, W), for methods "pose", "place" and every method among obstacles.
  std::optional<double> heading;
};

struct TrialOutcome {
  TrialSpec spec;
  DeliveryResult result;
};

/// Which part of a sweep this process runs: trials with index % count == index.
struct Shard {
  int index = 0;
  int count = 1;
  bool owns(size_t trial) const { return static_cast<int>(trial % count) == index; }
};
/// Parses "i/n" (0 <= i < n); throws InputError.
Shard parse_shard(const std::string& text);

/// Start pose perturbed for trial repetitions: object +-1 cm and +-5 deg, robot +-1 cm.
StartPose perturbed_start(const StartPose& start, Rng& rng);

/// A pose for the object's marker anywhere on the table at any heading, its bounding circle
/// (`object_radius`, m) kKeepOff inside the edge: a random start's or a random goal's.
inline constexpr double kKeepOff = 0.05;  // m
Pose2 random_marker_pose(const SceneDef& scene, double object_radius, Rng& rng);
/// A random start: the object at random_marker_pose, the robot anywhere on the table clear of
/// it (its body kKeepOff inside the edge), facing the object; drawn again until the world takes
/// it.
StartPose random_start(const SceneDef& scene, const ObjectDef& object, Rng& rng);

/// Watches one trial as it runs (e.g. records a video); made per trial, used in its worker.
class TrialObserver {
 public:
  virtual ~TrialObserver() = default;
  /// Called before the delivery starts, with the trial's rig.
  virtual void attach(Rig& rig) = 0;
  /// Called after it ended (before the rig is destroyed).
  virtual void finish(const TrialOutcome& outcome) = 0;
};

struct ExperimentContext {
  SceneDef scene;
  std::map<std::string, ObjectDef> objects;                   // by name
  std::map<std::string, std::vector<PushSample>> strategies;  // by strategy_key()
  std::map<std::string, SceneDef> scenes;                     // by name, for specs that name one
  DeliveryOptions options;  // k, Kw, offset and time limit of every trial (dipole: the limit)
  GoalTolerance tolerance;  // how near counts as there, for every trial's goal
  uint32_t plan_seed = 1;   // the planner's: the sweep's seed
  // Among obstacles: each trial's time limit from the length of its way (way_time_limit), not
  // options.time_limit.
  bool way_time_limit = false;
  int threads = 1;
  bool record_tracks = false;  // keep robot and object tracks (thinned to 5 mm steps) per trial
  std::function<std::unique_ptr<TrialObserver>(const TrialSpec&)> observer;  // optional
  /// Builds each trial's rig (e.g. with the camera tracker); empty = a truth-tracker rig.
  std::function<std::unique_ptr<Rig>(const SceneDef&, const ObjectDef&, const StartPose&, uint64_t)>
      make_rig;
  /// Answers a planned trial's queries for a way (empty: plan_object_path); called on the
  /// trial's own thread.
  std::function<PlanResult(const TrialSpec&, const PlanRequest&)> planner;
  // The supplemental samples of a straight learned delivery, for a caller that keeps them
  // (the transfer experiment); called on the trial's own thread.
  std::function<void(const PushSample&)> on_push;
  /// Wall time (s since the epoch) that a sweep's journal stamps its trials with, for the
  /// progress view; empty: no stamps. Never part of a result.
  std::function<double()> wall_clock;
};

/// The key of a trial's strategy in ExperimentContext::strategies: the object's name, with
/// "@active" for the method "active" (its strategy was collected with collect --active).
std::string strategy_key(const std::string& object, const std::string& method);

/// Runs the given trials (those of the shard) on `threads` workers; results in spec order.
/// `on_done(done, total)` is called as trials finish (from worker threads, serialised).
std::vector<TrialOutcome> run_trials(
    const ExperimentContext& ctx, const std::vector<TrialSpec>& specs,
    const std::function<void(int, int, const TrialOutcome&)>& on_done = nullptr);

/// The Fig. 11 sweep: objects x starts x trials x methods (dipole, learned, active), goal = the
/// scene's goal; every method of a trial with the trial's seed.
std::vector<TrialSpec> table_specs(const std::vector<std::string>& objects,
                                   const std::vector<std::string>& starts, int trials, Vec2 goal,
                                   uint64_t seed, const Shard& shard = {},
                                   const std::vector<std::string>& methods = {"dipole", "learned"});
/// The Fig. 9 sweep: for each object, method (learned: random collection; active) and sample
/// count, the same `queries` goal queries.
std::vector<TrialSpec> learning_specs(const SceneDef& scene,
                                      const std::vector<std::string>& objects,
                                      const std::vector<int>& sample_counts, int queries,
                                      uint64_t seed, const Shard& shard = {},
                                      const std::vector<std::string>& methods = {"learned"});

/// The heading sweep: objects x starts x trials x {learned, pose}, goal = the
/// scene's; "pose" is the learned method to the goal with a heading, the trial's of four in
/// turn (0, 90, 180, 270 degrees); the same seed for both methods of a trial.
std::vector<TrialSpec> heading_specs(const std::vector<std::string>& objects,
                                     const std::vector<std::string>& starts, int trials, Vec2 goal,
                                     uint64_t seed, const Shard& shard = {});

/// The obstacle sweep: scenes x objects x starts x trials x methods, goal = each
/// scene's; the same seed for every method of a trial.
std::vector<TrialSpec> obstacle_specs(const std::map<std::string, SceneDef>& scenes,
                                      const std::vector<std::string>& scene_order,
                                      const std::vector<std::string>& objects,
                                      const std::vector<std::string>& starts, int trials,
                                      const std::vector<std::string>& methods, uint64_t seed,
                                      const Shard& shard = {});

/// The operator's goals as a sweep: scenes x objects x starts x `goals` x methods, each goal
/// drawn uniformly over the table from a stream of the trial's seed, every other (the odd
/// trials) with a heading drawn likewise (none for the dipole); the one rule decides in the
/// trial which are run (run_trials: a refused goal is no_path with the rule's verdict).
std::vector<TrialSpec> random_goal_specs(const std::map<std::string, SceneDef>& scenes,
                                         const std::vector<std::string>& scene_order,
                                         const std::vector<std::string>& objects,
                                         const std::vector<std::string>& starts, int goals,
                                         const std::vector<std::string>& methods, uint64_t seed,
                                         const Shard& shard = {});

/// A goal pose beside the table's edge: the marker's bounding circle (`object_radius`, m)
/// between kKeepOff and kKeepOff + kEdgeBand inside one edge (each edge as likely as its
/// length), anywhere along it, at any heading.
Pose2 edge_goal_pose(const SceneDef& scene, double object_radius, Rng& rng);
inline constexpr double kEdgeBand = 0.05;  // m

/// The placement sweep: objects x trials, each from a random start (random_start) to a random
/// goal pose (random_marker_pose on `scene`, or with `edge` edge_goal_pose, drawn from the
/// trial's seed), method "place".
std::vector<TrialSpec> placement_specs(const SceneDef& scene,
                                       const std::map<std::string, ObjectDef>& objects,
                                       const std::vector<std::string>& order, int trials,
                                       uint64_t seed, const Shard& shard = {}, bool edge = false);

/// A strategy learned on one object, started on another. `frozen`: the deliveries
/// with the source's strategy as it is (in parallel); `adapting`: the same deliveries (the same
/// seeds) one after another, each delivery's supplemental samples added to the strategy before
/// the next, as the workbench keeps them.
struct TransferOutcome {
  std::string target, source;  // object names (keys of the context's objects / strategies)
  std::vector<TrialOutcome> frozen, adapting;
  size_t samples_before = 0, samples_after = 0;
  int to_95 = -1;  // deliveries until 19 of the last 20 had succeeded (-1: not within the run)
};
/// Deliveries cycle through `starts`; delivery i is trial i / starts.size() of its start.
TransferOutcome run_transfer(const ExperimentContext& ctx, const std::string& target,
                             const std::string& source, const std::vector<std::string>& starts,
                             int deliveries, uint64_t seed);

/// One pair of a transfer sweep: the object delivered, the strategy's key, the starts it uses.
struct TransferPair {
  std::string target, source;
  std::vector<std::string> starts;
};
/// Every pair's run_transfer, one pair per worker of `ctx.threads` (each pair's trials on its
/// worker); results in the pairs' order. `on_pair(done, outcome)` is called as each finishes
/// (serialised).
std::vector<TransferOutcome> run_transfers(
    const ExperimentContext& ctx, const std::vector<TransferPair>& pairs, int deliveries,
    uint64_t seed, const std::function<void(int, const TransferOutcome&)>& on_pair = nullptr);
}  // namespace pushbench
