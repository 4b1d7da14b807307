#include "engine/control/plant.h"

#include "engine/sim/world.h"

namespace pushbench {

SimPlant::SimPlant(std::unique_ptr<World> world) : world_(std::move(world)) {}
SimPlant::~SimPlant() = default;
const SceneDef& SimPlant::scene() const { return world_->scene(); }
const ObjectDef& SimPlant::object() const { return world_->object(); }
void SimPlant::command(double v, double omega) { world_->set_robot_command(v, omega); }
void SimPlant::advance(int substeps) {
  for (int i = 0; i < substeps; ++i) world_->step();
}
double SimPlant::time() const { return world_->time(); }
std::optional<PlantTruth> SimPlant::truth() const {
  return PlantTruth{world_->robot_pose(), world_->object_body_pose(), world_->object_marker_pose()};
}
bool SimPlant::object_touches_obstacle() const { return world_->object_touches_obstacle(); }

}  // namespace pushbench
