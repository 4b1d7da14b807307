// The job runner behind `pushbench serve` and the batch `deliver`: one engine thread owns the rig
// and runs jobs (deliver, collect, reset, change object or scene, load a strategy); commands
// from any thread go through one queue into it; state, the view and job events come out as
// copies. No networking here: the server (app/) and the tests talk to it through this header.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "engine/api/commands.h"
#include "engine/control/scenario.h"
#include "engine/core/scene_view.h"
#include "engine/deliver/deliver.h"
#include "engine/strategy/strategy.h"

namespace pushbench {

/// Builds a rig (truth or camera tracker); the app injects it, the engine cannot draw frames.
using RigFactory = std::function<std::unique_ptr<Rig>(const SceneDef&, const ObjectDef&,
                                                      const StartPose&, uint64_t seed)>;

/// Everything the engine runs with.
struct SessionOptions {
  std::string scene = "default";  // asset name or path
  std::string object;             // asset name or path
  std::string start;              // named start ("" = the scene's default)
  std::string strategy;           // strategy CSV ("" = strategy_dir/OBJECT.csv)
  std::string strategy_dir = "out/strategies";
  std::string tracker = "truth";  // for the state only; `make_rig` decides
  uint64_t seed = 1;
  double speed = 1.0;                  // simulated s per wall s; 0 = unpaced (batch jobs)
  bool sync = true;                    // fsync every strategy row
  bool publish = true;                 // publish state and view (off for batch jobs)
  double publish_period = 1.0 / 60.0;  // s (wall) between routine publications; 0 = every tick
  RigFactory make_rig;                 // empty: a truth-tracker rig
  std::shared_ptr<const PushStrategy> preloaded;  // use this strategy instead of reading the file
  std::optional<Setup> setup;           // use this scene and object instead of loading them
  std::optional<StartPose> start_pose;  // the first rig starts here instead of at `start`
  DeliveryOptions delivery;  // k, Kw, offset (the first; /api/params changes them), time limit
  std::function<void(const Rig&)> on_tick;  // extra listener per tick (recorders), engine thread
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
  std::future<Reply> post(Command c);
  /// post() and wait for the answer.
  Reply submit(Command c) { return post(std::move(c)).get(); }
  SessionState state() const;
  /// The latest view (true poses, tracks, samples, the regression's chosen neighbours).
  SceneView view() const;
  /// Job log lines after `seq` (at most the last 500 are kept).
  std::vector<SessionEvent> events_since(long seq) const;
  /// The strategy as it is now (a copy made when it changed).
  std::shared_ptr<const PushStrategy> strategy() const;
  /// Adds a line to the job log (e.g. a panel command the engine refused).
  void note(const std::string& kind, const std::string& text);
  /// Stops the robot and the job, finishes the strategy file; run() returns soon after.
  void shutdown();
  /// Ticks so far (cheap; for tests waiting on a state).
  long ticks() const;

  // --- the engine thread ---
  /// Serves the queue until shutdown(): idle ticks at the paced rate, jobs as commanded.
  void run();
  /// Batch: runs one command to its end in the calling thread (no queue, no pacing).
  Reply run_job(const Command& c);
  /// The last delivery's full result (engine thread, or after run() returned).
  const DeliveryResult& last_delivery() const { return last_delivery_; }
  Rig& rig() { return *rig_; }

 private:
  struct Pending {
    Command cmd;
    std::promise<Reply> reply;
  };
  void build_rig(const std::string& start);
  void load_strategy_file();
  void on_tick(const Rig& rig);
  void pace();
  void handle_commands();
  bool shutting_down() const;
  Reply accept(const Command& c, bool busy);
  void run_pending_job();
  [[noreturn]] void end_job_and_rethrow();  // inside a catch block
  JobResult job_deliver(const Command& c);
  JobResult job_collect(const Command& c);
  void publish(bool force);
  void publish_strategy();
  void event(const std::string& kind, const std::string& text);
  void finish_job(const JobResult& r, const std::string& kind, const std::string& text);
  Reply validate_goal(Vec2 goal) const;

  SessionOptions opt_;
  Setup setup_;
  std::string scene_spec_, object_spec_;  // as given (asset name or path), to reload
  std::unique_ptr<Rig> rig_;
  std::string start_;      // start name of the last reset
  long resets_ = 0;        // rigs built; each gets seed + this
  PushStrategy strategy_;  // engine thread's own
  std::string strategy_path_;
  bool strategy_dirty_ = false;                   // samples added since the last publish_strategy
  std::unique_ptr<KernelRegression> regression_;  // of the running delivery, for the view
  QueryLog query_log_;
  DeliveryResult last_delivery_;
  std::vector<Vec2> robot_track_, object_track_;  // tracked, of the last job (m)
  double robot_seen_ = 0, object_seen_ = 0;       // last fresh poses (simulated s)

  // The job now running (engine thread), and the one accepted to run next.
  std::string job_ = "idle";
  long job_id_ = 0, next_job_id_ = 1, next_job_id_value_ = 0;
  std::optional<Command> next_job_;
  std::string phase_;
  double progress_ = 0;
  double job_t0_ = 0;      // simulated s
  double deliver_d0_ = 1;  // m, object to goal at the start
  Vec2 goal_;
  std::optional<double> goal_heading_;      // rad, W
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

  // Pacing.
  using Clock = std::chrono::steady_clock;
  double speed_ = 1.0;
  Clock::time_point due_;
  bool paced_ = false;
  long misses_ = 0;
  double max_late_ = 0;  // s
  Clock::time_point last_publish_;

  // The queue.
  mutable std::mutex q_mu_;
  std::condition_variable q_cv_;
  std::deque<Pending> queue_;
  bool shutdown_ = false;

  // What is published.
  mutable std::mutex pub_mu_;
  SessionState state_;
  SceneView view_;
  std::vector<SampleView> sample_views_;
  std::deque<SessionEvent> events_;
  long event_seq_ = 0;
  std::shared_ptr<const PushStrategy> strategy_pub_;
  std::vector<JobResult> results_;
};

}  // namespace pushbench
