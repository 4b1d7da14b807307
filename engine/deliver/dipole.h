// The dipole-field baseline (Igarashi et al., ICRA 2010; docs/DESIGN.md section 5) on the same
// motion and tracking stack: the robot follows a field around the object that brings it behind the
// object and pushes toward the goal. Centred on what the tracker sees: the marker.
#pragma once

#include "engine/deliver/deliver.h"

namespace pushbench {

struct DipoleParams {
  double a = 2.0;                 // field shape: 2 = magnetic dipole, 1 = 2-D dipole
  double speed = 0.05;            // forward speed far from the goal (m/s)
  double turn_in_place = 0.5;     // turn on the spot above this heading error (rad)
  double heading_gain = 3.0;      // turn rate per rad of heading error while driving (1/s)
  double slow_radius = 0.10;      // start slowing down this far from the goal (m)
  double success_radius = 0.022;  // m
  double time_limit = 480.0;      // s
  bool record_track = true;
  // Among obstacles (the scene's), repulsive fields: the object's wanted direction is turned off
  // the obstacles within `object_range` of its bounding disk, and the robot's heading off those
  // within `robot_range` of its bumper; each as gain * (1/d - 1/range), d the gap (m).
  double object_radius = 0.15;  // bounding radius of the object about its marker (m)
  double object_range = 0.15;   // m
  double object_gain = 0.05;    // m: 1 = the goal's pull at a gap of gain / (1 + gain/range)
  double robot_range = 0.08;    // m
  double robot_gain = 0.03;     // m
  // Among obstacles the field has local minima in front of walls: the delivery ends as stuck
  // when the object has come no `stall_progress` nearer the goal in `stall_time`.
  double stall_time = 300.0;     // s; 0 = never
  double stall_progress = 0.01;  // m
};

/// The field's direction (unit, W) for a robot at `robot` and an object at `object`, goal `goal`.
Vec2 dipole_direction(Vec2 robot, Vec2 object, Vec2 goal, double a);
/// The same among obstacles: the object's wanted direction `want` (unit) in place of the goal's,
/// so that the robot pushes the object along it.
Vec2 dipole_direction_along(Vec2 robot, Vec2 object, Vec2 want, double a);

/// Sum over `obstacles` within `range` of a disk of `radius` at `at` of
/// gain * (1/gap - 1/range) times the unit vector away from the obstacle (W).
Vec2 repulsion(const std::vector<Polygon>& obstacles, Vec2 at, double radius, double range,
               double gain);

DeliveryResult deliver_dipole(Rig& rig, Vec2 goal_W, const DipoleParams& params);

}  // namespace pushbench
