// The job runner behind `pushbench serve` and the batch `deliver`: one engine thread owns the rig
// and runs jobs (deliver, collect, reset, change object or scene, load a strategy). Its parts:
// the command queue (command_queue.h) that commands from any thread go through, the pacer
// (pacer.h) that keeps the ticks at the wanted speed on a clock it is given, the strategy store
// (strategy_store.h) and what it publishes (published.h: state, view, job log). Commands are
// checked by the one validator (engine/api). No networking here: the server and the tests talk
// to it through this header.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/api/commands.h"
#include "engine/collect/collect.h"
#include "engine/control/scenario.h"
#include "engine/core/clock.h"
#include "engine/core/scene_view.h"
#include "engine/deliver/admission.h"
#include "engine/deliver/deliver.h"
#include "engine/session/command_queue.h"
#include "engine/session/pacer.h"
#include "engine/session/published.h"
#include "engine/session/strategy_store.h"
#include "engine/strategy/strategy.h"

namespace pushbench {

/// Builds a rig (truth or camera tracker); the app injects it, the engine cannot draw frames.
using RigFactory = std::function<std::unique_ptr<Rig>(const SceneDef&, const ObjectDef&,
                                                      const StartPose&, uint64_t seed)>;

/// What a session runs with: where its scene, object and strategy come from, how it runs, and
/// what a caller hooks in.
struct SessionOptions {
  // Sources.
  std::string scene = "default";  // asset name or path
  std::string object;             // asset name or path
  std::string start;              // named start ("" = the scene's default)
  std::string strategy;           // strategy CSV ("" = strategy_dir/OBJECT.csv)
  std::string strategy_dir = "out/strategies";
  std::shared_ptr<const PushStrategy> preloaded;  // use this strategy instead of reading the file
  std::optional<Setup> setup;           // use this scene and object instead of loading them
  std::optional<StartPose> start_pose;  // the first rig starts here instead of at `start`
  // How it runs.
  uint64_t seed = 1;
  double speed = 1.0;        // simulated s per wall s; 0 = unpaced (batch jobs)
  DeliveryOptions delivery;  // k, Kw, offset (the first; /api/params changes them), time limit
  bool sync = true;          // fsync every strategy row
  bool publish = true;       // publish state and view (off for batch jobs)
  double publish_period = 1.0 / 60.0;     // s (wall) between routine publications; 0 = every tick
  const MonotonicClock* clock = nullptr;  // the pace's and the publications' (none: steady)
  // Hooks.
  RigFactory make_rig;                      // empty: a truth-tracker rig
  std::function<void(const Rig&)> on_tick;  // extra listener per tick (recorders), engine thread
  // Each job-log line as it is written, on the thread that writes it (the batch commands print
  // the notes).
  std::function<void(const SessionEvent&)> on_event;
  std::string tracker_label = "truth";  // the tracker as the state names it
};

/// Thrown inside a job when the operator stops it or the server shuts down.
struct JobStopped : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Session {
 public:
  /// Loads scene, object and strategy and builds the rig; throws InputError naming the file.
  explicit Session(SessionOptions options);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  // --- any thread ---
  /// Queues a command; the future is set by the engine thread (within one tick).
  std::future<Reply> post(Command c) { return queue_.post(std::move(c)); }
  /// post() and wait for the answer.
  Reply submit(Command c) { return post(std::move(c)).get(); }
  SessionState state() const { return published_.state(); }
  /// The latest view (true poses, tracks, samples, the regression's chosen neighbours).
  SceneView view() const { return published_.view(); }
  /// Job log lines after `seq` (at most the last 500 are kept).
  std::vector<SessionEvent> events_since(long seq) const { return published_.events_since(seq); }
  /// The strategy as it is now (a copy made when it changed).
  std::shared_ptr<const PushStrategy> strategy() const { return published_.strategy(); }
  /// Adds a line to the job log (e.g. a panel command the engine refused); any thread.
  void note(const std::string& kind, const std::string& text) { event(kind, text); }
  /// Stops the robot and the job, finishes the strategy file; run() returns soon after.
  void shutdown() { queue_.shutdown(); }
  /// On the engine thread, once run() has ended by an exception: tells the robot to stop, and
  /// again once more should that throw (a link that failed may take the second); never throws.
  /// True when a stop was taken.
  bool stop_robot() noexcept;
  /// Ticks so far (cheap; for tests waiting on a state).
  long ticks() const { return published_.ticks(); }

  // --- the engine thread ---
  /// Serves the queue until shutdown(): idle ticks at the paced rate, jobs as commanded.
  void run();
  /// Batch: runs one command to its end in the calling thread (no queue, no pacing).
  Reply run_job(const Command& c);
  /// The last delivery's full result (engine thread, or after run() returned).
  const DeliveryResult& last_delivery() const { return last_delivery_; }
  Rig& rig() { return *rig_; }

 private:
  void build_rig(const std::string& start);
  void load_strategy();
  void on_tick(const Rig& rig);
  void pace();
  void handle_commands();
  Reply accept(const Command& c, bool busy);
  Reply accept_stop(const Command& c, bool busy);
  Reply check_job(const Command& c) const;
  /// A delivery's goal against the one rule (admit) from where the object lies now, into
  /// next_admission_: refused (422) with the rule's words, or admitted with its way.
  Reply admit_goal(const Command& c);
  void run_pending_job();
  JobResult run_command(const Command& c);
  [[noreturn]] void end_job_and_rethrow();  // inside a catch block
  JobResult job_deliver(const Command& c);
  DeliveryResult deliver(const Command& c, const DeliveryRequest& request);
  JobResult job_collect(const Command& c);
  /// The collection's parameters for `c`, the strategy's metadata, the curve reset.
  CollectParams begin_collection(const Command& c, uint64_t seed);
  /// The published progress, phase and success curve of a running collection.
  void collection_progress(const CollectProgress& p, const CollectParams& cp);
  JobResult job_setup(const Command& c);
  void publish(bool force);
  SceneView current_view() const;
  SessionState current_state() const;
  void publish_strategy();
  void event(const std::string& kind, const std::string& text);
  void finish_job(const JobResult& r, const std::string& kind, const std::string& text);

  SessionOptions opt_;
  const MonotonicClock& clock_;
  Setup setup_;
  std::string scene_spec_, object_spec_;  // as given (asset name or path), to reload
  // What the session was started with: the spec (an asset name or a file) and the name it gave.
  std::string start_scene_name_, start_object_name_;
  /// The file (or the start's spec) that an API command's asset `name` loads; throws InputError.
  std::string api_asset(const std::string& name, bool object) const;
  std::unique_ptr<Rig> rig_;
  std::string start_;  // start name of the last reset
  long resets_ = 0;    // rigs built; each gets seed + this
  StrategyStore store_;
  std::unique_ptr<KernelRegression> regression_;  // of the running delivery, for the view
  QueryLog query_log_;
  DeliveryResult last_delivery_;
  std::vector<Vec2> robot_track_, object_track_;  // tracked, of the last job (m)
  double robot_seen_ = 0, object_seen_ = 0;       // last fresh poses (simulated s)
  size_t notes_said_ = 0;                         // the job's notes written to the log

  // The job now running (engine thread), and the one accepted to run next. The running job's
  // id is atomic: note() stamps a line with it from the render thread.
  std::string job_ = "idle";
  std::atomic<long> job_id_ = 0;
  long next_job_id_ = 1, next_job_id_value_ = 0;
  std::optional<Command> next_job_;
  GoalRoom room_;             // where a goal has room for the object (published)
  Admission next_admission_;  // the accepted delivery's: its way among obstacles
  std::string phase_;
  double progress_ = 0;
  double job_t0_ = 0;      // simulated s
  double deliver_d0_ = 1;  // m, object to goal at the start
  Vec2 goal_;
  std::optional<double> goal_heading_;      // rad, W
  GoalTolerance goal_tolerance_asked_;      // the goal's
  double goal_tolerance_ = kSuccessRadius;  // m
  bool has_goal_ = false;
  DeliveryOptions delivery_;  // of the next delivery
  int collect_target_ = 0, queries_ = 0, in_a_row_ = 0;
  std::vector<bool> query_ok_;
  std::vector<float> curve_;
  std::vector<int> curve_samples_;
  bool stop_requested_ = false;
  bool batch_ = false;        // inside run_job
  bool idle_failed_ = false;  // the last idle tick threw (logged once)

  double speed_ = 1.0;  // simulated s per wall s
  Pacer pacer_;
  double last_publish_ = -1e9;  // clock s
  CommandQueue queue_;
  Published published_;
};

}  // namespace pushbench
