// Planning the object's way among obstacles: an SE(2) path for the
// object's marker frame from its tracked pose to a goal position, on which the object's
// footprint, kept `clearance` from every obstacle so that the robot can get round it, touches
// none and stays on the table. OMPL (RRTConnect, then path simplification) plans behind this
// interface; nothing else includes OMPL headers.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/geometry.h"
#include "engine/core/polygon.h"

namespace pushbench {

struct PlanRequest {
  Pose2 start;              // the object's marker pose X_WO now (m, rad)
  Vec2 goal;                // where the marker is to go (m); its heading is free
  Polygon footprint;        // the object's outline in its marker frame O (m)
  double clearance = 0.12;  // least distance from the footprint to an obstacle (m)
  // Least distance from the footprint to the table's edge (m): the robot's radius and a margin,
  // so that it can stand beside the object there and push it along the edge.
  double edge_clearance = 0.10;
  Vec2 table_size{1.8, 1.3};       // the table, centred on W's origin (m)
  std::vector<Polygon> obstacles;  // static obstacles in W, counter-clockwise (m)
  // The planner stops after this many of its iterations without a path and reports kNoPath:
  // a count, not a time, so that the answer does not depend on the machine's speed.
  unsigned iterations = 20000;
  // An object that starts nearer an obstacle than the clearance (pushed against a wall) may
  // leave it: near the start the clearance asked for grows from what the start has by
  // `start_ramp` metres per metre of travel (0: the start must have the whole clearance).
  double start_ramp = 0.0;
  // A goal nearer an obstacle or the table's edge than the clearances (beside a wall, a box or
  // the edge, where operators put things) may still be reached: when no heading at the goal has
  // both clearances, the footprint there needs only `goal_clearance` from each, and what is asked
  // grows from it by `start_ramp` (or 0.5) metres per metre from the goal; the way keeps the
  // whole clearances elsewhere. Negative: the goal must have them all.
  double goal_clearance = -1.0;  // m
  // The headings the object may arrive at: the goal's own when it has one, else goal_headings
  // of them evenly round the circle from 0 (rad, W). They do not depend on the start, so that
  // every plan of one delivery, from wherever the object lies, asks the same of the goal.
  std::optional<double> goal_heading;  // rad, W
  int goal_headings = 16;
  // The follower does not steer the object's heading, and a way that fits only at the planned
  // heading leaves the object near obstacles once it has turned. With this above 0, the marker
  // also keeps the footprint's radius about it plus `spin_clearance` from every obstacle (and plus
  // `edge_clearance` from the table's edge), so that the object keeps that much at any heading;
  // near the start and the goal, where that may not hold, it is asked for growing at
  // `start_ramp` (or 0.5) metres per metre from them.
  double spin_clearance = 0.0;  // m; 0 = off
  // Strips the marker may not enter (W, m, counter-clockwise): cuts from the obstacles to the
  // table's edge that keep a new way on the sides of the obstacles an old one passes. They bind
  // the marker only, not the footprint, and are no obstacles to anything else.
  std::vector<Polygon> barriers;
  // Path length plus clearance: simplification shortens the path only where a shortcut does
  // not cost more than it saves in nearness to obstacles. Each metre of path within
  // `clearance + prefer` of an obstacle (or `edge_clearance + prefer` of the table's edge) costs
  // up to `clearance_weight` metres more; 0 = length alone.
  double prefer = 0.10;           // m
  double clearance_weight = 2.0;  // 1
  uint32_t seed = 1;              // the query's random seed: the same request, the same path
};

enum class PlanStatus { kFound, kNoPath, kStartBlocked, kGoalBlocked };
const char* plan_status_name(PlanStatus s);  // "found", "no_path", "start_blocked", ...

struct PlanResult {
  PlanStatus status = PlanStatus::kNoPath;
  std::vector<Pose2> path;      // marker poses from the start to the goal (m, rad), simplified
  double length = 0.0;          // length of the path's positions (m)
  double min_clearance = 0.0;   // least footprint-obstacle distance along the path (m)
  double mean_clearance = 0.0;  // its mean along the path, each point's taken up to 0.5 m (m)
  double resolution = 0.0;      // motion check step (m): below the thinnest obstacle
  std::string why;              // for anything but kFound: what blocked it, in words
  bool found() const { return status == PlanStatus::kFound; }
};

/// The headings tried at the goal (rad, W): PlanRequest::goal_heading, or goal_headings of them.
std::vector<double> goal_yaws(const PlanRequest& r);
/// True when `r` asks for a goal clearance and no heading at the goal tried has both full
/// clearances: the way approaches the goal with PlanRequest::goal_clearance.
bool goal_relaxed(const PlanRequest& r);
/// Why the footprint fits at none of the goal's headings with the clearances `r` asks there
/// (the full ones, or the goal clearance where relaxed), naming them; "" when it fits.
std::string goal_fit_problem(const PlanRequest& r);

/// Plans; never throws for an unreachable goal (that is kNoPath or kGoalBlocked).
PlanResult plan_object_path(const PlanRequest& request);

/// The robot's own way (a disk in the plane) from `start` to `goal` among the obstacles and
/// around the object: a disk about its marker, or the object's outline where it is known (a
/// planned delivery gives it; the disk shrinks near the table's edge and would cut across it).
struct RobotPlanRequest {
  Vec2 start, goal;      // the robot's centre (m)
  double radius = 0.05;  // the robot's (m)
  double margin = 0.01;  // least gap kept to an obstacle (m)
  // How far inside the table's edge the robot's centre keeps (m); negative: its radius (its
  // body on the table).
  double table_keep = -1.0;
  Vec2 object_centre;              // the object's marker (m)
  double object_radius = 0.0;      // the disk the robot keeps out of, robot radius included (m)
  Polygon object_outline;          // W (m): when given, kept out of instead of the disk
  Vec2 table_size{1.8, 1.3};       // m
  std::vector<Polygon> obstacles;  // W (m)
  unsigned iterations = 20000;
  uint32_t seed = 1;
};
struct RobotPlanResult {
  bool found = false;
  std::vector<Vec2> path;  // the robot's centre from start to goal (m), simplified
  std::string why;         // when not found
};
/// Plans the robot's way; a start or goal inside the object's disk is allowed (the robot is
/// often there, about to push): the disk shrinks to leave them out. With an outline, the robot
/// keeps `radius + margin` from it, less where the start or the goal is nearer.
RobotPlanResult plan_robot_path(const RobotPlanRequest& request);
/// True when the robot at `p` keeps `margin` from every obstacle and stays on the table.
bool robot_point_free(const RobotPlanRequest& request, Vec2 p);
/// True when the straight way from `a` to `b` is free for the robot (sampled every 5 mm).
bool robot_segment_free(const RobotPlanRequest& request, Vec2 a, Vec2 b);

/// Least distance (m) from the footprint at marker pose `X_WO` to any obstacle: 0 when they
/// overlap; infinity without obstacles.
double footprint_clearance(const PlanRequest& request, const Pose2& X_WO);
/// Least distance (m) from the footprint at `X_WO` to the table's edge, negative where it
/// overhangs.
double footprint_edge_margin(const PlanRequest& request, const Pose2& X_WO);
/// Distance from the point `p` (W, m) to the table's edge (m), negative off the table.
double point_edge_margin(const PlanRequest& request, Vec2 p);
/// True when the footprint at `X_WO` keeps `edge_clearance` from the table's edge and
/// `clearance` from every obstacle.
bool footprint_valid(const PlanRequest& request, const Pose2& X_WO);

}  // namespace pushbench
