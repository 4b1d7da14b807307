// The canonical pushes, run in pushbench's World and against the quasi-static oracle
// (analytic.h): rotation per metre pushed, sticking or sliding, drift after the pusher stops.
#pragma once

#include <string>
#include <vector>

#include "engine/fidelity/analytic.h"
#include "engine/scene/object_def.h"
#include "engine/scene/scene_def.h"

namespace pushbench {

struct CanonicalPush {
  std::string name;    // e.g. "box y=+2cm 15deg"
  std::string object;  // asset name
  Vec2 contact;        // where the pusher touches, body frame (m)
  Vec2 normal;         // the object's inward normal there, body frame
  double angle = 0.0;  // the push's direction against the normal (rad, counter-clockwise)
};

/// The set: the box at five offsets along its short side (-4..4 cm) and 0, 15, 30, 45 degrees;
/// the disk centred and 3 cm off-centre; the L-shape and the scissors from four sides (along
/// the body axes through the centre of mass; a side where a pusher of `robot_radius` (m) would
/// stand on another part of a concave outline is left out).
std::vector<CanonicalPush> canonical_pushes(const std::vector<ObjectDef>& objects,
                                            double robot_radius = 0.05);

/// The object of `push` among `objects` (those canonical_pushes was given).
const ObjectDef& object_of(const std::vector<ObjectDef>& objects, const CanonicalPush& push);

struct PushRun {
  double rotation_per_metre = 0.0;  // rad per metre the pusher travelled
  double slip = 0.0;   // the contact's sliding along the face per metre pushed (signed; 0: stuck)
  double drift = 0.0;  // the object's travel after the pusher stopped (m)
  double sim_time = 0.0;   // s simulated
  double wall_time = 0.0;  // s
  // From first contact to the end of the watch after stopping, every 1/30 s: the object's body
  // pose (its outline's frame; the object starts at the origin) and the pusher's centre (m).
  std::vector<Pose2> object_path;
  std::vector<Vec2> pusher_path;
};

/// Runs one push in a World on `scene` (its tracking and actuation noise are not used): the
/// object at rest at the origin, the robot 5 mm off the contact, driven at `speed` (m/s) in the
/// push's direction for `distance` (m) after contact, then stopped and watched for 1 s.
PushRun simulate_push(const SceneDef& scene, const ObjectDef& object, const CanonicalPush& push,
                      double speed = 0.05, double distance = 0.02);

/// The oracle's point push for a canonical push: the object's pressure distribution from a fine
/// grid of its own (not the simulator's support points), its centre of mass from the same grid,
/// and the contact where a pusher of `robot_radius` (m), started as simulate_push starts it,
/// first touches the outline (a vertex or an edge), with the object's normal there.
PointPush analytic_push(const ObjectDef& object, const CanonicalPush& push,
                        double robot_radius = 0.05);

}  // namespace pushbench
