// What the rig drives: a robot and an object on a table, simulated or real. The rig sends the
// robot's commands and lets time pass through it; poses come back only through the tracker. A
// plant may also know the truth (the simulated one does), for views, fingerprints and
// measurements, never for a job to decide anything.
#pragma once

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "engine/core/geometry.h"
#include "engine/scene/object_def.h"
#include "engine/scene/scene_def.h"
#include "engine/tracking/tracker.h"

namespace pushbench {

class World;

/// The plant failed in a way no job can go on from: the robot link was lost, the robot bumped
/// into something or lost a wheel. Thrown by Plant::advance(); the robot has been told to stop.
struct PlantFault : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The true poses of a simulated plant.
struct PlantTruth {
  Pose2 X_WR;  // robot
  Pose2 X_WB;  // object body (the outline's frame)
  Pose2 X_WO;  // object marker frame
};

class Plant {
 public:
  virtual ~Plant() = default;
  /// The scene's geometry and parameters, and the object as described (marker, outline).
  virtual const SceneDef& scene() const = 0;
  virtual const ObjectDef& object() const = 0;
  /// Robot command (m/s forward, rad/s), held until the next call.
  virtual void command(double v, double omega) = 0;
  /// Lets one control period of `substeps` physics steps pass (real plants: until the next
  /// period on the wall clock). Throws PlantFault.
  virtual void advance(int substeps) = 0;
  /// Time since the plant started (s): simulated, or wall time for a real plant.
  virtual double time() const = 0;
  /// The truth, where the plant knows it.
  virtual std::optional<PlantTruth> truth() const { return std::nullopt; }
  /// True when the object touches an obstacle now (a measurement; false where unknown).
  virtual bool object_touches_obstacle() const { return false; }
  /// What the tracker reported after each period, for a plant that checks its robot's sensors
  /// against it (a bump where the object cannot be is a collision).
  virtual void tracked(const TrackedState&) {}
  /// The simulated world behind the plant, or nullptr (views and tests only).
  virtual World* sim_world() const { return nullptr; }
};

/// The simulated plant: a World stepped at the scene's time step.
class SimPlant final : public Plant {
 public:
  explicit SimPlant(std::unique_ptr<World> world);
  ~SimPlant() override;
  const SceneDef& scene() const override;
  const ObjectDef& object() const override;
  void command(double v, double omega) override;
  void advance(int substeps) override;
  double time() const override;
  std::optional<PlantTruth> truth() const override;
  bool object_touches_obstacle() const override;
  World* sim_world() const override { return world_.get(); }

 private:
  std::unique_ptr<World> world_;
};

}  // namespace pushbench
