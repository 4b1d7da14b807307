// The push paths file: what each simulator did on the canonical pushes, for
// `pushbench figure pushes`. Written by `pushbench fidelity --paths` and by the MuJoCo benchmark
// (benchmarks/mujoco_fidelity.cpp), so that the engine never links MuJoCo.
//
// JSON: {"format": "pushbench push paths v1", "distance": m pushed after contact,
//        "runs": [{"push": "box y=+2cm 15deg", "object": "box", "label": "pushbench",
//                  "object_path": [[x, y, theta], ...],   # body frame poses (m, rad)
//                  "pusher_path": [[x, y], ...]}, ...]}   # pusher centre (m)
#pragma once

#include <string>
#include <vector>

#include "engine/core/geometry.h"
#include "engine/fidelity/pushes.h"

namespace pushbench {

struct PathRun {
  std::string push;    // the canonical push's name
  std::string object;  // its object's asset name
  std::string label;   // the simulator (and its variant)
  std::vector<Pose2> object_path;
  std::vector<Vec2> pusher_path;
};

/// pushbench's run of each of `pushes` (simulate_push at `speed`, `distance` past contact),
/// labelled "pushbench"; `objects` are those canonical_pushes was given.
std::vector<PathRun> pushbench_paths(const SceneDef& scene, const std::vector<ObjectDef>& objects,
                                     const std::vector<CanonicalPush>& pushes, double speed,
                                     double distance);

std::string push_paths_json(const std::vector<PathRun>& runs, double distance);
/// Parses a paths file's text; throws InputError naming `where` and what is wrong.
std::vector<PathRun> parse_push_paths(const std::string& text, const std::string& where);

}  // namespace pushbench
