// Whether a goal can be delivered to: the one rule that `plan`, `deliver`, `serve` (its 422 and
// the page's shading), the sweeps and every re-plan of a running delivery ask, with the reason
// in an operator's words; the clearances it is made of; what a layout's starts admit.
#pragma once

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "engine/deliver/deliver.h"
#include "engine/plan/planner.h"
#include "engine/scene/object_def.h"
#include "engine/scene/scene_def.h"

namespace pushbench {

/// The footprint's least distance to an obstacle on a planned way (m): the robot's diameter and
/// a margin, so that the robot can get round the object there.
inline constexpr double kPlanClearance = 0.12;
/// The footprint's least distance to an obstacle and to the table's edge at a goal beside them
/// (m): the edge guard's, so that an object may be delivered beside a wall, a box or the edge;
/// the way keeps kPlanClearance elsewhere (PlanRequest::goal_clearance).
inline constexpr double kGoalClearance = 0.02;
/// m of clearance per m travelled, from a start nearer an obstacle than the clearance.
inline constexpr double kStartRamp = 0.5;
/// Headings tried at a goal without one, evenly round the circle (PlanRequest::goal_headings).
inline constexpr int kGoalHeadings = 16;
/// The planner's budget for the way that admits a delivery and sets its time limit (iterations).
inline constexpr unsigned kAdmitIterations = 100000;

/// The default time limit among obstacles for a way of `way_length` (m): Fig. 10's 480 s for its
/// 0.8 m, pro rata, never less than 480 s.
inline double way_time_limit(double way_length) {
  return std::max(480.0, 480.0 / 0.8 * way_length);
}

/// The request every plan of a delivery asks its way with, before the spin clearance, the
/// budget and the seed: from `start` (the marker's pose X_WO) to `goal` (and its `heading`, if
/// it has one), the footprint kept the delivery's clearance from `obstacles`, that clearance
/// ramped from a start nearer than it, kGoalClearance at a goal that has no more.
PlanRequest way_request(Vec2 table_size, const std::vector<Polygon>& obstacles,
                        const Polygon& footprint, const Pose2& start, Vec2 goal,
                        std::optional<double> heading = std::nullopt);

/// The answer of the one rule.
struct Admission {
  enum class Verdict { kAdmitted, kOffTable, kObjectBlocked, kNoRoom, kNoWay };
  Verdict verdict = Verdict::kAdmitted;
  std::string why;  // in an operator's words, with what to do about it; "" when admitted
  // Among obstacles, the way a planned delivery takes from where the object lies (its length
  // sets the time limit); not planned on a table without obstacles.
  PlanResult way;
  bool admitted() const { return verdict == Verdict::kAdmitted; }
  double way_length() const { return way.found() ? way.length : 0.0; }  // m
};
/// "admitted", "off_table", "object_blocked", "no_room", "no_way".
const char* verdict_name(Admission::Verdict v);

/// The planner's budget and seed for the way.
struct AdmitOptions {
  unsigned iterations = kAdmitIterations;
  uint32_t seed = 1;
};

/// Whether `goal` (its position and, when it has one, its heading) can be delivered to with
/// `object` lying at `X_WO` (its marker pose, m, rad): the marker's goal on the table; the
/// object where it lies off every obstacle; room for it at the goal (at the goal's heading, or
/// at one of kGoalHeadings) kGoalClearance from the obstacles and the table's edge; and among
/// obstacles a way from where it lies (the delivery's clearances, the planner given
/// `options`). The same for every method: a goal no way reaches is one no method is asked for.
Admission admit(const SceneDef& scene, const ObjectDef& object, const Pose2& X_WO, const Goal& goal,
                const AdmitOptions& options = {});

/// The room part of the rule alone, for a goal without a heading: why `goal` leaves `object` no
/// room at any of kGoalHeadings with kGoalClearance (or the part of the rule before it: off the
/// table), or "". What the page shades.
std::string room_problem(const SceneDef& scene, const ObjectDef& object, Vec2 goal);

/// Where on the table goals have room for `object` (room_problem): cells of `step` (m) from the
/// table's bottom-left corner, row by row upwards, '1' where the cell's centre has room, '0'
/// where not.
struct GoalRoom {
  double step = 0.0;  // m
  int columns = 0;    // along x
  int rows = 0;       // along y
  std::string cells;  // rows x columns of '0' / '1'
};
GoalRoom goal_room(const SceneDef& scene, const ObjectDef& object, double step = 0.05);

/// Why `object` overlaps an obstacle at `start` in `scene`, or (with `clearance` > 0) has no room
/// at `goal` at any of kGoalHeadings with that clearance to every obstacle and to the table's
/// edge, or "". Names the scene and the point. A scene's own goal is held to this with
/// kPlanClearance by the generated layouts of the mixed family.
std::string fit_problem(const SceneDef& scene, const ObjectDef& object, const StartPose& start,
                        Vec2 goal, double clearance);

/// Why `scene` admits no delivery of some of `objects` from its named starts to its goal, or "":
/// a robot start within the trials' perturbation (1 cm) of an obstacle or of an object, an
/// object without room at the goal with `goal_clearance`, or a goal the rule refuses from a
/// start (the planner given `iterations`). Names the start, the object and the reason.
std::string layout_problem(const SceneDef& scene, const std::vector<ObjectDef>& objects,
                           unsigned iterations, double goal_clearance = kPlanClearance);

}  // namespace pushbench
