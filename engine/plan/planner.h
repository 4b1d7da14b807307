// Planning the object's way among obstacles (issue 15, first part): an SE(2) path for the
// object's marker frame from its tracked pose to a goal position, on which the object's
// footprint, kept `clearance` from every obstacle so that the robot can get round it, touches
// none and stays on the table. OMPL (RRTConnect, then path simplification) plans behind this
// interface; nothing else includes OMPL headers.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/geometry.h"
#include "engine/core/polygon.h"

namespace pushbench {

struct PlanRequest {
  Pose2 start;                     // the object's marker pose X_WO now (m, rad)
  Vec2 goal;                       // where the marker is to go (m); its heading is free
  Polygon footprint;               // the object's outline in its marker frame O (m)
  double clearance = 0.12;         // least distance from the footprint to an obstacle (m)
  Vec2 table_size{1.8, 1.3};       // the table, centred on W's origin (m)
  std::vector<Polygon> obstacles;  // static obstacles in W, counter-clockwise (m)
  // The planner stops after this many of its iterations without a path and reports kNoPath:
  // a count, not a time, so that the answer does not depend on the machine's speed.
  unsigned iterations = 20000;
  int goal_headings = 16;  // headings tried at the goal position
  uint32_t seed = 1;       // OMPL's random seed (set once per process: OMPL's seed is global)
};

enum class PlanStatus { kFound, kNoPath, kStartBlocked, kGoalBlocked };
const char* plan_status_name(PlanStatus s);  // "found", "no_path", "start_blocked", ...

struct PlanResult {
  PlanStatus status = PlanStatus::kNoPath;
  std::vector<Pose2> path;     // marker poses from the start to the goal (m, rad), simplified
  double length = 0.0;         // length of the path's positions (m)
  double min_clearance = 0.0;  // least footprint-obstacle distance along the path (m)
  double resolution = 0.0;     // motion check step (m): below the thinnest obstacle
  std::string why;             // for anything but kFound: what blocked it, in words
  bool found() const { return status == PlanStatus::kFound; }
};

/// Plans; never throws for an unreachable goal (that is kNoPath or kGoalBlocked).
PlanResult plan_object_path(const PlanRequest& request);

/// Least distance (m) from the footprint at marker pose `X_WO` to any obstacle: 0 when they
/// overlap; infinity without obstacles.
double footprint_clearance(const PlanRequest& request, const Pose2& X_WO);
/// True when the footprint at `X_WO` lies on the table and at least `clearance` from obstacles.
bool footprint_valid(const PlanRequest& request, const Pose2& X_WO);

}  // namespace pushbench
