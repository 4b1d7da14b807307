// The simulated table: Box2D world with the robot, one object, obstacles and ground friction.
// Box2D stays inside world.cpp; everything here is SI (m, rad, kg, s).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/core/rng.h"
#include "engine/scene/object_def.h"
#include "engine/scene/scene_def.h"
#include "engine/sim/support.h"

namespace pushbench {

struct WorldOptions {
  int velocity_iterations = 8;  // Box2D solver iterations per step
  int position_iterations = 3;
  int support_points = 96;  // target grid cells; boundary cells add about a third more points
  double gravity = 9.81;    // m/s^2, for the friction normal load
  uint64_t seed = 1;        // actuation noise
  // Steps where the object rests and the robot is too far from it and from every obstacle to
  // touch anything move the robot kinematically, as Box2D would, without a Box2D step.
  bool skip_free_steps = true;
};

/// Why the robot cannot start at `start` (it overlaps the object or an obstacle), or "" when it
/// can; the World refuses such a start.
std::string start_problem(const SceneDef& scene, const ObjectDef& object, const StartPose& start);

/// One robot, one object, static obstacles, zero gravity in the plane, fixed step.
class World {
 public:
  /// Builds the world with the object at `start.object` and the robot at `start.robot`.
  /// Throws InputError when the robot would start overlapping the object or an obstacle.
  World(const SceneDef& scene, const ObjectDef& object, const StartPose& start,
        const WorldOptions& options = {});
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// Commanded wheel-level twist (m/s forward, rad/s), clipped to the robot's limits and
  /// perturbed by the actuation noise; held until the next call.
  void set_robot_command(double v, double omega);
  /// One physics step: ground friction impulse on the object, then Box2D.
  void step();

  double time() const;                     // simulated time since creation (s)
  double time_step() const;                // s
  Pose2 robot_pose() const;                // X_WR
  Pose2 object_body_pose() const;          // X_WB (the outline's frame)
  Pose2 object_marker_pose() const;        // X_WO (the tracked marker frame)
  Vec2 object_com() const;                 // centre of mass in W (m)
  Vec2 object_velocity() const;            // of the centre of mass (m/s)
  double object_angular_velocity() const;  // rad/s

  /// Test hooks: set the object's twist; apply a torque (N m).
  void set_object_velocity(Vec2 v_W, double w);
  void apply_object_torque(double torque);
  /// Moves a body without simulating (resets its velocity).
  void teleport_robot(const Pose2& X_WR);
  void teleport_object(const Pose2& X_WB);

  const SceneDef& scene() const;
  const ObjectDef& object() const;
  const Footprint& footprint() const;
  /// The convex pieces handed to Box2D, read back from its fixtures (body frame, m).
  std::vector<Polygon> object_fixtures() const;
  /// Rigid inertia Box2D uses about the centre of mass (kg m^2).
  double object_inertia() const;
  /// True when the robot's bumper touches the object this step.
  bool robot_touches_object() const;
  /// True when the object touches an obstacle this step.
  bool object_touches_obstacle() const;
  /// Steps taken so far in all, and how many of them moved the robot alone without Box2D.
  long steps() const;
  long free_steps() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pushbench
