#include "engine/control/truth_tracker.h"

namespace pushbench {

TruthTracker::TruthTracker(const World& world, const TrackingDef& def, Vec2 goal, Rng rng)
    : world_(world), def_(def), goal_(goal), rng_(std::move(rng)) {}

TrackedState TruthTracker::update(double now) {
  history_.push_back({now, world_.robot_pose(), world_.object_marker_pose()});
  // The frame shown now is the newest one at least `latency` old (or the oldest we have).
  const double wanted = now - def_.latency + 1e-9;
  while (history_.size() > 1 && history_[1].time <= wanted) history_.pop_front();
  const Truth& t = history_.front();
  auto noisy = [&](const Pose2& X) {
    return Pose2{
        {X.p.x + rng_.normal(def_.position_noise), X.p.y + rng_.normal(def_.position_noise)},
        wrap_angle(X.theta + rng_.normal(def_.heading_noise))};
  };
  TrackedState s;
  s.time = t.time;
  s.X_WR = noisy(t.X_WR);
  s.X_WO = noisy(t.X_WO);
  s.p_WG = goal_;
  s.robot_fresh = s.object_fresh = s.goal_fresh = true;
  return s;
}

}  // namespace pushbench
