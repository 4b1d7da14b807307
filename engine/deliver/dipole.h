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
};

/// The field's direction (unit, W) for a robot at `robot` and an object at `object`, goal `goal`.
Vec2 dipole_direction(Vec2 robot, Vec2 object, Vec2 goal, double a);

DeliveryResult deliver_dipole(Rig& rig, Vec2 goal_W, const DipoleParams& params);

}  // namespace pushbench
