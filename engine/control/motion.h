// The robot's low-level commands (paper section IV): forward/backward by a distance, spin by an
// angle, stop. Executed against the tracked pose: a coarse level at full speed, a fine level at
// low speed, and overshoot corrected by moving back.
#pragma once

#include <functional>

#include "engine/control/rig.h"

namespace pushbench {

struct MoveResult {
  bool reached = false;   // ended within tolerance of the target
  double error = 0.0;     // remaining distance (m) or angle (rad) by the settled tracked pose
  double duration = 0.0;  // simulated time the command took (s)
  int corrections = 0;    // times it stopped, looked and moved again
};

struct MotionParams {
  double coarse_band = 0.01;       // below this remaining distance, fine speed (m)
  double coarse_band_angle = 0.1;  // below this remaining angle, fine turn rate (rad)
  int max_corrections = 4;
  double timeout_margin = 5.0;  // s added to the nominal duration before giving up
  // Asked every tick; true stops the motion there, short of its target (the caller's guard).
  std::function<bool()> stop_if;
};

/// Moves forward by `distance` (m; negative moves backward) along the current heading.
MoveResult move_forward(Rig& rig, double distance, const MotionParams& params = {});
/// Spins in place by `angle` (rad; positive = counter-clockwise), any magnitude.
MoveResult spin(Rig& rig, double angle, const MotionParams& params = {});
/// Stops at once and waits until the tracked poses show the robot at rest.
void stop(Rig& rig);
/// Spins to face a table point; returns the spin result.
MoveResult face(Rig& rig, Vec2 target_W, const MotionParams& params = {});

/// The robot's cruise toward a goal, slowed within this of it (m).
inline constexpr double kSteerSlowRadius = 0.10;

/// A command that steers the robot along a wanted heading: on the spot (`forward` false) when
/// the heading is more than half a radian off, else forward at the cruise speed of 5 cm/s,
/// slowed within `slow_radius` (m) of a goal `distance` (m) away down to the robot's fine
/// speed, turning in proportion to the error (3 rad/s per rad, within its turn rate).
struct Steering {
  double v = 0.0, omega = 0.0;  // m/s, rad/s
  bool forward = false;
};
Steering steer_toward(const RobotDef& robot, double heading_error, double distance,
                      double slow_radius = kSteerSlowRadius);

}  // namespace pushbench
