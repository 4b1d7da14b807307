#include "engine/control/rig.h"

#include <cmath>

#include "engine/control/truth_tracker.h"

namespace pushbench {

namespace {
constexpr int kAverageFrames = 3;  // reports averaged by settle()
}

RigSeeds split_rig_seed(uint64_t seed, int noise_stream) {
  Rng master(seed);
  RigSeeds s;
  s.world = master.next();
  s.tracker = master.next();
  if (noise_stream != 0) {
    // splitmix64's finaliser: nearby stream numbers give unrelated seeds.
    uint64_t z = s.tracker + static_cast<uint64_t>(noise_stream) * 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    s.tracker = z ^ (z >> 31);
  }
  return s;
}

Rig::Rig(const SceneDef& scene, const ObjectDef& object, const StartPose& start, uint64_t seed,
         const WorldOptions& world_options) {
  const RigSeeds seeds = split_rig_seed(seed, scene.tracking.noise_stream);
  WorldOptions wo = world_options;
  wo.seed = seeds.world;
  auto world = std::make_unique<World>(scene, object, start, wo);
  tracker_ = std::make_unique<TruthTracker>(*world, scene.tracking, scene.goal, Rng(seeds.tracker));
  plant_ = std::make_unique<SimPlant>(std::move(world));
  init();
}

Rig::Rig(std::unique_ptr<World> world, std::unique_ptr<Tracker> tracker)
    : Rig(std::make_unique<SimPlant>(std::move(world)), std::move(tracker)) {}

Rig::Rig(std::unique_ptr<Plant> plant, std::unique_ptr<Tracker> tracker)
    : plant_(std::move(plant)), tracker_(std::move(tracker)) {
  init();
}

World& Rig::world() {
  World* w = plant_->sim_world();
  if (!w) throw std::logic_error("Rig::world(): the plant is not simulated");
  return *w;
}
const World& Rig::world() const {
  const World* w = plant_->sim_world();
  if (!w) throw std::logic_error("Rig::world(): the plant is not simulated");
  return *w;
}

void Rig::init() {
  scene_ = plant_->scene();
  const SceneDef& s = scene_;
  substeps_ = s.substeps();
  period_ = substeps_ * s.time_step;
  latency_ticks_ = static_cast<int>(std::ceil(s.tracking.latency / period_ - 1e-9));
  set_deadman(s.tracking.deadman_after, s.tracking.give_up_after);
  state_ = tracker_->update(plant_->time());
  robot_seen_ = object_seen_ = plant_->time();  // the deadman counts from the start
  settle();
}

void Rig::command(double v, double omega) {
  cmd_v_ = v;
  cmd_w_ = omega;
  if (v != 0.0 || omega != 0.0) settled_valid_ = false;
  plant_->command(v, omega);
}

void Rig::step_and_track() {
  plant_->advance(substeps_);
  if (!scene_.obstacles.empty() && plant_->object_touches_obstacle())
    obstacle_contact_time_ += period_;
  const double now = plant_->time();
  state_ = tracker_->update(now);
  plant_->tracked(state_);
  if (state_.robot_fresh) robot_seen_ = now;
  if (state_.object_fresh) object_seen_ = now;
  // The truth where known; a real plant's fingerprint is what was tracked.
  const std::optional<PlantTruth> truth = plant_->truth();
  const Pose2 R = truth ? truth->X_WR : state_.X_WR, O = truth ? truth->X_WB : state_.X_WO;
  for (double v : {R.p.x, R.p.y, R.theta, O.p.x, O.p.y, O.theta}) hash_.add(v);
  ++ticks_;
  if (measure_) measure_(*this);
  if (observer_) observer_(*this);
}

void Rig::tick() {
  if (plant_->time() >= time_limit_ - 1e-9) {
    plant_->command(0.0, 0.0);
    throw TimeLimitReached();
  }
  step_and_track();
  recent_.emplace_back(cmd_v_, cmd_w_);
  while (static_cast<int>(recent_.size()) > latency_ticks_) recent_.pop_front();
  auto stale = [&] {
    const double t = plant_->time();
    // At `deadman_after` without a fresh pose, not a frame later: the stop comes within it.
    return t - robot_seen_ >= deadman_after_ - 1e-9 || t - object_seen_ >= deadman_after_ - 1e-9;
  };
  if (!stale() || tracking_lost_) return;
  // Deadman: stop at once, and hold the job here until tracking is back or it is given up.
  ++deadman_stops_;
  plant_->command(0.0, 0.0);
  const double t0 = plant_->time();
  while (stale() && plant_->time() - t0 < deadman_give_up_ && plant_->time() < time_limit_ - 1e-9)
    step_and_track();
  deadman_time_ += plant_->time() - t0;
  if (stale() && plant_->time() - t0 >= deadman_give_up_) {
    tracking_lost_ = true;
    return;
  }
  recent_.clear();  // the robot stood still: nothing is pending any more
  settled_valid_ = false;
  plant_->command(cmd_v_, cmd_w_);
}

double Rig::pending_travel() const {
  double d = 0.0;
  for (const auto& [v, w] : recent_) d += v * period_;
  return d;
}

double Rig::pending_rotation() const {
  double a = 0.0;
  for (const auto& [v, w] : recent_) a += w * period_;
  return a;
}

const SettledPoses& Rig::settle() {
  if (settled_valid_) return settled_;
  command(0.0, 0.0);
  for (int i = 0; i < latency_ticks_ + 1; ++i) tick();
  // Average positions and headings (as unit vectors) over a few still frames.
  Vec2 pr, po, hr, ho;
  for (int i = 0; i < kAverageFrames; ++i) {
    if (i > 0) tick();
    pr += state_.X_WR.p;
    po += state_.X_WO.p;
    hr += unit(state_.X_WR.theta);
    ho += unit(state_.X_WO.theta);
  }
  settled_.X_WR = {pr / kAverageFrames, std::atan2(hr.y, hr.x)};
  settled_.X_WO = {po / kAverageFrames, std::atan2(ho.y, ho.x)};
  settled_.p_WG = state_.p_WG;
  settled_valid_ = true;
  return settled_;
}

SceneView make_scene_view(const Rig& rig) {
  const Plant& plant = rig.plant();
  SceneView v;
  if (const World* w = plant.sim_world()) {
    v = make_world_view(*w);
  } else {
    // A real plant: the object's outline and the markers where the tracker last saw them.
    const SceneDef& scene = rig.scene();
    const ObjectDef& object = rig.object();
    const TrackedState& s = rig.state();
    v.time = rig.time();
    v.table_size = scene.table_size;
    v.obstacles = scene.obstacles;
    v.object_name = object.name;
    v.object_outline = transformed(object.outline, s.X_WO * object.X_BO().inverse());
    v.object_marker = {object.marker.id, s.X_WO, object.marker.size};
    v.X_WR = s.X_WR;
    v.robot_radius = scene.robot.radius;
    v.robot_marker = {scene.robot.marker_id, v.X_WR, scene.robot.marker_size};
    v.goal_marker_id = scene.goal_marker_id;
  }
  v.activity = rig.activity();
  return v;
}

SceneView make_world_view(const World& w) {
  const SceneDef& scene = w.scene();
  const ObjectDef& object = w.object();
  SceneView v;
  v.time = w.time();
  v.table_size = scene.table_size;
  v.obstacles = scene.obstacles;
  v.object_name = object.name;
  const Pose2 X_WB = w.object_body_pose();
  v.object_outline = transformed(object.outline, X_WB);
  v.object_marker = {object.marker.id, w.object_marker_pose(), object.marker.size};
  v.X_WR = w.robot_pose();
  v.robot_radius = scene.robot.radius;
  v.robot_marker = {scene.robot.marker_id, v.X_WR, scene.robot.marker_size};
  v.goal_marker_id = scene.goal_marker_id;
  return v;
}

}  // namespace pushbench
