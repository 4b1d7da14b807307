// The robot rig: a plant (the simulated world, or a link to a robot) + tracker + the control
// clock (one tick per camera frame). Everything above it (motion, collection, delivery) sees
// only tracked poses and the scene's definition through it.
#pragma once

#include <algorithm>
#include <cstdint>
#include <deque>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>

#include "engine/control/plant.h"
#include "engine/core/hash.h"
#include "engine/core/scene_view.h"
#include "engine/sim/world.h"
#include "engine/tracking/tracker.h"

namespace pushbench {

/// Tracked poses averaged over a few frames while the robot stood still.
struct SettledPoses {
  Pose2 X_WR;  // robot
  Pose2 X_WO;  // object marker frame
  Vec2 p_WG;   // goal (m)
};

/// How a rig's seed is split: the world's (actuation noise) and the tracker's noise.
struct RigSeeds {
  uint64_t world;
  uint64_t tracker;
};
/// Stream 0 is the trial's own; any other stream changes only the tracker's seed.
RigSeeds split_rig_seed(uint64_t seed, int noise_stream);

/// Thrown by Rig::tick() at the job's time limit, so that every loop below a job (manoeuvres,
/// settling, pushes) ends there; the job catches it and reports a timeout.
struct TimeLimitReached : std::runtime_error {
  TimeLimitReached() : std::runtime_error("time limit reached") {}
};

class Rig {
 public:
  /// Builds a world from scene, object and start, with a TruthTracker; all noise from `seed`.
  Rig(const SceneDef& scene, const ObjectDef& object, const StartPose& start, uint64_t seed,
      const WorldOptions& world_options = {});
  /// Uses a world and a tracker built elsewhere (the camera tracker, tests).
  Rig(std::unique_ptr<World> world, std::unique_ptr<Tracker> tracker);
  /// Drives any plant (a robot over a link), with the tracker that sees it.
  Rig(std::unique_ptr<Plant> plant, std::unique_ptr<Tracker> tracker);

  /// The scene definition the rig was built from: the table, the robot's parameters, the camera.
  /// Jobs read the scene from here and poses from state()/settle(), never from the world.
  const SceneDef& scene() const { return scene_; }
  const ObjectDef& object() const { return plant_->object(); }
  Plant& plant() { return *plant_; }
  const Plant& plant() const { return *plant_; }
  /// The simulated world, for what is not a job: tests and the simulated camera. Throws
  /// std::logic_error when the plant is not simulated.
  World& world();
  const World& world() const;
  Tracker& tracker() { return *tracker_; }
  const TrackedState& state() const { return state_; }

  /// Robot command for the next ticks (m/s, rad/s); remembered for latency prediction.
  void command(double v, double omega);
  /// One control period: physics substeps, then a tracker report.
  void tick();
  /// Stops, waits out the latency, then averages a few reports. Cached until the next motion.
  const SettledPoses& settle();

  double time() const { return plant_->time(); }  // plant s (simulated or wall)
  double period() const { return period_; }       // control period (s)
  /// Robot travel (m) and rotation (rad) commanded over the last latency window: what the
  /// tracked pose has not shown yet.
  double pending_travel() const;
  double pending_rotation() const;
  /// Fingerprint of the true robot and object poses at every tick so far.
  uint64_t trajectory_hash() const { return hash_.value(); }
  long ticks() const { return ticks_; }

  /// Deadman: when no fresh robot or object pose has arrived for `after` (s), the robot stops at
  /// once and tick() waits (the job pauses) until both are fresh again; after `give_up` (s) of
  /// waiting it returns with tracking_lost() set, and the job fails its query.
  void set_deadman(double after, double give_up) {
    deadman_after_ = after, deadman_give_up_ = give_up;
  }
  bool tracking_lost() const { return tracking_lost_; }
  /// No tick starts at or after `at` (simulated s; infinity: no limit): tick() throws
  /// TimeLimitReached instead. The deadman's wait stops there too.
  void set_time_limit(double at) { time_limit_ = at; }
  double time_limit() const { return time_limit_; }
  /// A new job starts afresh: a loss that ended an earlier one no longer counts.
  void clear_tracking_lost() { tracking_lost_ = false; }
  /// Times the deadman stopped the robot, and the simulated time spent stopped (s).
  long deadman_stops() const { return deadman_stops_; }
  double deadman_time() const { return deadman_time_; }
  /// Simulated time the object has spent touching an obstacle (s), for the experiments' tables:
  /// a measurement of the plant, never read by a job to decide anything.
  double obstacle_contact_time() const { return obstacle_contact_time_; }

  /// What the running job is doing (SceneView::activity): the job writes it, the view and the
  /// session's state read it.
  JobActivity& activity() { return activity_; }
  const JobActivity& activity() const { return activity_; }
  /// Called after every tick, e.g. to capture frames at the camera rate; one observer at a time.
  void set_tick_observer(std::function<void(const Rig&)> observer) {
    observer_ = std::move(observer);
  }
  /// Called after every tick, before the observer, by the running job's measurements (its
  /// paths, tracks and times): the job's own, beside the caller's observer. Returns the one
  /// it replaces, for the job to put back when it ends.
  std::function<void(const Rig&)> set_tick_measure(std::function<void(const Rig&)> measure) {
    std::swap(measure_, measure);
    return measure;
  }

 private:
  void init();
  std::unique_ptr<Plant> plant_;
  std::unique_ptr<Tracker> tracker_;
  SceneDef scene_;
  TrackedState state_;
  double period_ = 1.0 / 30.0;
  int substeps_ = 8;
  int latency_ticks_ = 1;
  std::deque<std::pair<double, double>> recent_;  // last commands (v, omega), newest at back
  double cmd_v_ = 0.0, cmd_w_ = 0.0;
  bool settled_valid_ = false;
  SettledPoses settled_;
  Fnv1a hash_;
  long ticks_ = 0;
  void step_and_track();
  JobActivity activity_;
  double deadman_after_ = 0.1, deadman_give_up_ = 10.0;  // s; from the scene's tracking block
  double robot_seen_ = 0.0, object_seen_ = 0.0;          // last fresh poses (s)
  bool tracking_lost_ = false;
  double time_limit_ = std::numeric_limits<double>::infinity();  // s, absolute
  long deadman_stops_ = 0;
  double deadman_time_ = 0.0;           // s
  double obstacle_contact_time_ = 0.0;  // s
  std::function<void(const Rig&)> measure_;
  std::function<void(const Rig&)> observer_;
};

/// Sets a rig's time limit for a scope (a job) and restores the one before when it ends.
class TimeLimitScope {
 public:
  TimeLimitScope(Rig& rig, double at) : rig_(rig), before_(rig.time_limit()) {
    rig.set_time_limit(std::min(at, before_));
  }
  ~TimeLimitScope() { rig_.set_time_limit(before_); }
  TimeLimitScope(const TimeLimitScope&) = delete;
  TimeLimitScope& operator=(const TimeLimitScope&) = delete;

 private:
  Rig& rig_;
  double before_;
};

/// The scene as it is now (true poses where the plant knows them, else the tracked ones; the
/// job's activity); tracks are left for the caller.
SceneView make_scene_view(const Rig& rig);
/// The same from a world alone (no job).
SceneView make_world_view(const World& world);

}  // namespace pushbench
