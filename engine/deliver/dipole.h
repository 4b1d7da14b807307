// The dipole-field baseline (Igarashi et al., ICRA 2010; docs/DESIGN.md section 5) on the same
// motion and tracking stack: the robot follows a field around the object that brings it behind the
// object and pushes toward the goal. Centred on what the tracker sees: the marker.
#pragma once

#include "engine/deliver/deliver.h"

namespace pushbench {

/// The field's shape: 2 = magnetic dipole, 1 = 2-D dipole.
inline constexpr double kDipoleShape = 2.0;

/// The field's direction (unit, W) for a robot at `robot` and an object at `object`, goal `goal`.
Vec2 dipole_direction(Vec2 robot, Vec2 object, Vec2 goal, double a = kDipoleShape);
/// The same among obstacles: the object's wanted direction `want` (unit) in place of the goal's,
/// so that the robot pushes the object along it.
Vec2 dipole_direction_along(Vec2 robot, Vec2 object, Vec2 want, double a = kDipoleShape);

/// Sum over `obstacles` within `range` of a disk of `radius` at `at` of
/// gain * (1/gap - 1/range) times the unit vector away from the obstacle (W).
Vec2 repulsion(const std::vector<Polygon>& obstacles, Vec2 at, double radius, double range,
               double gain);

/// Delivers to the request's goal position (the field knows no heading) within its time limit.
/// Among obstacles (the scene's) the object's wanted direction is turned off the obstacles near
/// its bounding disk, and the robot's heading off those near its bumper; a delivery that brings
/// the object no 1 cm nearer the goal in 300 s ends as stuck (the field's local minima in front
/// of walls).
DeliveryResult deliver_dipole(Rig& rig, const DeliveryRequest& request);

}  // namespace pushbench
