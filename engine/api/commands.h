// The session's plain-data vocabulary: commands in, replies, state and job events out. No engine
// types beyond geometry and the strategy, so that the command socket's router (and its fuzzer)
// builds with this header alone.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/api/params.h"
#include "engine/core/geometry.h"
#include "engine/strategy/strategy.h"

namespace pushbench {

/// A command to the engine. One struct for all kinds: the JSON decoder fills what it reads.
struct Command {
  enum class Kind { kDeliver, kCollect, kStop, kReset, kObject, kScene, kStrategy, kParams };
  Kind kind = Kind::kStop;
  Vec2 goal;                           // deliver: goal in W (m)
  std::optional<double> goal_heading;  // deliver: the object's heading at the goal (rad, W)
  GoalTolerance tolerance;             // deliver: how near counts as there
  // deliver: auto (planned among obstacles, else learned, as the CLI's deliver) | learned |
  // planned | dipole
  std::string method = "auto";
  // deliver: the simulated time it is given (s); none: among obstacles 480 s per 0.8 m of the
  // way it is admitted with (at least 480 s), else the session's.
  std::optional<double> time_limit;
  int samples = 400;     // collect: initial samples wanted in the strategy (total)
  bool evaluate = true;  // collect: then random goal queries until 10 in a row succeed
  bool active = false;   // collect: each push fills the least covered bin (collect --active)
  std::string name;      // reset: start name ("" = the scene's default); object; scene
  std::shared_ptr<const PushStrategy> strategy;  // strategy upload, already validated
  std::optional<int> k;                          // params: neighbours of the regression
  std::optional<double> kw;                      // params: kernel width Kw (m)
  std::optional<double> offset;  // params: |s| of the query (m; 0 = the 90th percentile)
  std::optional<double> speed;   // params: simulated s per wall s (> 0)
  std::string source = "api";    // who sent it ("api", "panel", "cli"), for the log
};
const char* command_name(Command::Kind k);

/// The engine's answer to one command.
struct Reply {
  enum class Code { kOk, kBadInput, kConflict, kUnprocessable, kShutdown };
  Code code = Code::kOk;
  std::string error;  // what went wrong, for the operator
  std::string field;  // the command field it concerns ("" = none)
  long job = 0;       // the job the command started (0 = none)
  long tick = 0;      // the rig's tick count when the engine took the command
  bool ok() const { return code == Code::kOk; }
};

/// A command's own fields against their ranges (param::kK, kKw, kOffset, kSpeed for params;
/// kSamples for a collection; the method and whether it takes a heading for a delivery): the
/// reply names the field, or is ok. What depends on the table (the goal on it, a start's name, an
/// asset's existence, the strategy) is the session's to check.
Reply validate(const Command& c);

/// One line of the job log.
struct SessionEvent {
  long seq = 0;         // increasing from 1
  double sim_time = 0;  // s
  std::string kind;     // job_started | job_finished | job_stopped | job_failed | info | error
  std::string text;     // for the operator
  long job = 0;
};

/// Tracking health as the operator needs it.
struct TrackingHealth {
  bool robot_fresh = false, object_fresh = false;
  double robot_age = 0, object_age = 0;  // s since the last fresh pose
  long deadman_stops = 0;
  double deadman_time = 0;  // s spent stopped by the deadman
  bool lost = false;        // a job gave up on tracking
  long rejections = 0;      // detections the tracker refused (camera)
};

/// A finished job's outcome, for `last results`.
struct JobResult {
  long job = 0;
  std::string kind;     // deliver | collect | ...
  std::string outcome;  // success | timeout | stopped | converged | ...
  double time = 0;      // simulated s
  int pushes = 0;
  double final_error = 0;              // m (deliver)
  Vec2 goal;                           // m (deliver)
  std::optional<double> goal_heading;  // rad (deliver, when it had one)
  double final_heading_error = 0;      // rad (deliver with a heading)
  Pose2 final_pose;                    // the object's marker pose at the end (m, rad; deliver)
  double coverage = -1, best_coverage = -1;  // deliver with a heading; -1: not judged
  double time_to_tolerance = -1;             // simulated s until first within it; -1: never
  GoalTolerance tolerance;                   // what the delivery was asked (deliver)
  int samples = 0;                           // strategy size afterwards (collect)
  double time_limit = 0;                     // simulated s the delivery was given (deliver)
  double way = 0;        // m, the planned way from where the object lay (deliver among obstacles)
  int side_changes = 0;  // ways that passed an obstacle on another side (deliver among obstacles)
  std::string why;       // why it ended where it did, when its outcome does not say (deliver)
};

/// Everything `/api/state` reports, copied out of the engine thread.
struct SessionState {
  std::string scene, object, start, tracker;
  std::vector<std::string> starts;  // the scene's named starts
  Vec2 table_size;                  // m
  double sim_time = 0;              // s
  long ticks = 0;
  double speed = 1;          // simulated s per wall s
  double period = 1.0 / 30;  // control period (s, simulated)
  // The job.
  std::string job = "idle";  // idle | deliver | collect | reset | object | scene | strategy
  long job_id = 0;
  std::string phase;
  double progress = 0;  // 0..1
  // Poses as tracked.
  Pose2 robot, object_pose;
  bool has_goal = false;
  Vec2 goal;                           // m
  std::optional<double> goal_heading;  // rad, W
  GoalTolerance goal_tolerance;        // the goal's, as it was asked
  // With a goal heading: the share of the object's outline at the goal pose that it covers now,
  // as tracked (the judge's measure); none without a heading.
  std::optional<double> coverage;
  Vec2 default_goal;  // the scene's goal (m)
  // Where a planned goal has room for the object (cells of room_step m from the table's
  // bottom-left corner, row by row upwards, '1' room, '0' none); empty without obstacles.
  double room_step = 0;  // m
  int room_columns = 0, room_rows = 0;
  std::string room_cells;
  TrackingHealth tracking;
  // The strategy.
  std::string strategy_path;
  std::string collection = "random";  // how the strategy was collected: random, active, mixed
  int samples = 0, initial = 0, supplemental = 0;
  // Collection progress (while collecting, and the last one after).
  int collect_target = 0, queries = 0, in_a_row = 0;
  std::vector<float> success_curve;  // success rate (0..1) over the last 10 queries, per query
  std::vector<int> curve_samples;    // strategy size at each query
  // Regression parameters for the next delivery.
  int k = 5;
  double kw = 0.018, offset = 0;   // m
  std::vector<JobResult> results;  // newest last, at most 20
  long deadline_misses = 0;        // ticks that started more than one period late
  double max_lateness = 0;         // s (wall)
  long last_event = 0;
};

}  // namespace pushbench
