// Jobs shared by several subcommands (deliver, demo): one delivery on a fresh rig.
#pragma once

#include <string>
#include <vector>

#include "app/hardware.h"
#include "engine/control/scenario.h"
#include "engine/deliver/deliver.h"
#include "render/view/recorder.h"

namespace pushbench::app {

struct DeliveryJob {
  std::string method = "learned";   // auto | learned | planned | dipole
  std::vector<PushSample> samples;  // the strategy (learned)
  DeliveryOptions options;          // k, Kw, offset, time limit
  // The time limit asked for (s); none: among obstacles the one that follows the admitted way.
  std::optional<double> time_limit;
  std::string tracker = "truth";       // truth | camera
  std::string camera_video;            // camera tracker: record its frames here
  std::string track_log;               // camera tracker: CSV of the poses per frame
  HardwareFlags hardware;              // a robot over its link (the start pose is then where it is)
  std::optional<double> goal_heading;  // the object's heading at the goal (rad, W); none: any
  GoalTolerance tolerance;             // how near counts as there
};

/// The camera tracker's poses per frame as CSV (deliver --track-log, track --ids): the header,
/// and one line for frame `frame` (m, rad; freshness 1 when the marker was read in that frame).
const char* track_log_header();
std::string track_log_line(long frame, const TrackedState& s);

/// Builds a rig at `start` (seeded), delivers to `goal` and, when `recorder` is given, records
/// every tick and finishes the recording. The goal is asked of the one rule (admit) as `serve`
/// asks it: one it refuses is an InputError with the rule's words.
DeliveryResult run_delivery(const Setup& setup, const StartPose& start, Vec2 goal, uint64_t seed,
                            const DeliveryJob& job, render::FrameRecorder* recorder);

/// --perturb TEXT on `object` (engine/sim/perturb.h), the change logged; nothing when `text` is
/// empty. Throws InputError naming the flag.
void apply_perturbation(ObjectDef& object, const std::string& text, uint64_t seed);

}  // namespace pushbench::app
