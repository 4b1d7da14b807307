#include "engine/tracking/apriltag_tracker.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "engine/core/error.h"

namespace pushbench {

Pose2 marker_pose(const CameraModel& m, const std::array<Vec2, 4>& px) {
  std::array<Vec2, 4> c;
  for (int k = 0; k < 4; ++k) c[k] = m.unproject(px[k]);
  // Centre: where the diagonals cross (exact under perspective, unlike the corner mean).
  const Vec2 d1 = c[2] - c[0], d2 = c[3] - c[1];
  const double den = cross(d1, d2);
  const Vec2 centre = std::abs(den) > 1e-12 ? c[0] + d1 * (cross(c[1] - c[0], d2) / den)
                                            : (c[0] + c[1] + c[2] + c[3]) * 0.25;
  // In the library's corner order, 0 -> 1 and 3 -> 2 run along the marker's +x axis, 0 -> 3 and
  // 1 -> 2 along +y; all four edges, the +y ones turned by -90 degrees, average the heading.
  const Vec2 y_edges = (c[3] - c[0]) + (c[2] - c[1]);
  const Vec2 x_axis = (c[1] - c[0]) + (c[2] - c[3]) + Vec2{y_edges.y, -y_edges.x};
  return {centre, std::atan2(x_axis.y, x_axis.x)};
}

AprilTagTracker::AprilTagTracker(std::unique_ptr<FrameSource> source, CameraModel model,
                                 MarkerIds ids, CameraTrackerOptions options)
    : source_(std::move(source)),
      model_(model),
      ids_(ids),
      opt_(options),
      detector_(options.detector),
      region_detector_([&] {
        DetectorOptions d = options.detector;
        d.sigma = options.region_sigma;
        return d;
      }()) {
  if (ids.robot == ids.object || ids.robot == ids.goal || ids.object == ids.goal)
    throw InputError("marker IDs must all differ: robot " + std::to_string(ids.robot) +
                     ", object " + std::to_string(ids.object) + ", goal " +
                     std::to_string(ids.goal));
  const int id_of[3] = {ids.robot, ids.object, ids.goal};
  for (int k = 0; k < 3; ++k) {
    try {
      pattern_[k] = tag_pattern(options.detector.family, id_of[k]);
    } catch (const InputError&) {
      // An ID outside the family is never detected; nothing to follow either.
    }
  }
}

void AprilTagTracker::set_goal(Vec2 p) {
  if (on_goal_) on_goal_(p);
  goal_moved_at_ = last_time_;
}

Vec2 AprilTagTracker::predicted_shift(const Track& t, double dt) const {
  return model_.project(t.pose.p + t.velocity * dt) - model_.project(t.pose.p);
}

PixelRect AprilTagTracker::region_for(const Track& t, double dt) const {
  // The last corners moved by the predicted motion, plus a margin for what prediction misses.
  const Vec2 shift = predicted_shift(t, dt);
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
  for (Vec2 c : t.corners) {
    x0 = std::min(x0, c.x + shift.x);
    x1 = std::max(x1, c.x + shift.x);
    y0 = std::min(y0, c.y + shift.y);
    y1 = std::max(y1, c.y + shift.y);
  }
  const double m = opt_.region_margin;
  return {static_cast<int>(std::floor(x0 - m)), static_cast<int>(std::floor(y0 - m)),
          static_cast<int>(std::ceil(x1 + m)), static_cast<int>(std::ceil(y1 + m))};
}

bool AprilTagTracker::searched_in_region(int which, long frame) const {
  const Track& t = track_[which];
  if (!t.known) return false;
  // The goal stays where it was last seen; a moving marker is only looked for near its last
  // place for a while.
  if (which == 2) return frame % std::max(1, opt_.goal_every) == 0;
  return frame_.time - t.seen_at <= opt_.reacquire_after;
}

bool AprilTagTracker::accept(Track& t, const Pose2& pose, double time) {
  const double dt = time - t.seen_at;
  if (t.known && dt < opt_.reacquire_after && dt > 0.0) {
    const Vec2 predicted = t.pose.p + t.velocity * dt;
    const double jump = norm(pose.p - predicted),
                 turn = std::abs(wrap_angle(pose.theta - t.pose.theta));
    // A marker cannot move faster than the table's physics allows; 1 cm of slack for noise.
    if (jump > opt_.max_speed * dt + 0.01 || turn > opt_.max_turn_rate * dt + 0.1) {
      ++stats_.rejected_jump;
      return false;
    }
  }
  if (t.known && dt > 0.0 && dt < opt_.reacquire_after) {
    // Smoothed velocity for the region prediction.
    const Vec2 v = (pose.p - t.pose.p) / dt;
    t.velocity = t.velocity * 0.5 + v * 0.5;
  } else {
    t.velocity = {};
  }
  t.known = true;
  t.pose = pose;
  t.seen_at = time;
  return true;
}

void AprilTagTracker::detect_in_regions(Detections& by_id) {
  const int id_of[3] = {ids_.robot, ids_.object, ids_.goal};
  for (int k = 0; k < 3; ++k) {
    const Track& t = track_[k];
    if (!searched_in_region(k, stats_.frames)) continue;
    const double dt = frame_.time - t.seen_at;
    if (opt_.refine && !pattern_[k].cells.empty()) {
      std::array<Vec2, 4> expected = t.corners;
      const Vec2 shift = predicted_shift(t, dt);
      for (Vec2& c : expected) c += shift;
      if (auto d = refine_marker(frame_, expected, pattern_[k], id_of[k], opt_.refiner)) {
        d->family = opt_.detector.family;
        ++stats_.refined;
        by_id[d->id].push_back(*d);
        continue;
      }
    }
    ++stats_.region_detections;
    for (const TagDetection& d : region_detector_.detect(frame_, region_for(t, dt)))
      if (d.id == id_of[k]) by_id[d.id].push_back(d);
  }
}

void AprilTagTracker::take_detections(Detections& by_id) {
  const int id_of[3] = {ids_.robot, ids_.object, ids_.goal};
  for (int k = 0; k < 3; ++k) {
    auto& ds = by_id[id_of[k]];
    std::erase_if(ds, [&](const TagDetection& d) {
      const bool weak = d.margin < opt_.min_margin;
      stats_.rejected_margin += weak;
      return weak;
    });
    if (ds.size() > 1) {
      // Two markers with one ID: neither can be trusted.
      ++stats_.rejected_duplicate;
      continue;
    }
    if (ds.empty()) continue;
    Track& t = track_[k];
    const Pose2 pose = marker_pose(model_, ds[0].corners);
    if (!accept(t, pose, frame_.time)) continue;
    t.corners = ds[0].corners;
    ++stats_.seen[k];
    if (k == 0) state_.X_WR = pose, state_.robot_fresh = true;
    if (k == 1) state_.X_WO = pose, state_.object_fresh = true;
    if (k == 2) state_.p_WG = pose.p, state_.goal_fresh = true;
  }
}

void AprilTagTracker::set_next_regions() {
  // Tell the source where the next frame will be read: around each marker's prediction one
  // frame ahead (the region grows with the motion; see region_for).
  std::vector<PixelRect> next;
  for (int k = 0; k < 3; ++k) {
    const Track& t = track_[k];
    if (!searched_in_region(k, stats_.frames + 1)) continue;
    next.push_back(region_for(t, frame_.time - t.seen_at + 1.0 / 30.0));
  }
  source_->set_regions(next);
}

TrackedState AprilTagTracker::update(double now) {
  last_time_ = now;
  state_.robot_fresh = state_.object_fresh = state_.goal_fresh = false;
  if (!source_->grab(now, frame_)) return state_;
  if (!opt_.regions) source_->complete(frame_);
  ++stats_.frames;
  // Frames exposed after the goal was moved forget its old place and search the whole frame.
  if (frame_.time > goal_moved_at_ + 1e-9) {
    track_[2].known = false;
    goal_moved_at_ = 1e300;
  }
  const int id_of[3] = {ids_.robot, ids_.object, ids_.goal};
  // Regions around the markers we know; whatever is missing afterwards is looked for in the
  // whole frame.
  Detections by_id;
  if (opt_.regions) detect_in_regions(by_id);
  // A missing robot or object is searched for at once; a goal that was never seen or was just
  // moved, too; a goal that has gone missing (often under the object as it arrives) only every
  // few seconds, since its marker rarely moves and its last place is kept meanwhile.
  bool missing = by_id[id_of[0]].empty() || by_id[id_of[1]].empty() || !track_[2].known;
  if (frame_.time - track_[2].seen_at > 1.0 &&
      frame_.time - last_goal_search_ >= opt_.goal_search_period)
    missing = true;
  if (missing) {
    last_goal_search_ = frame_.time;
    ++stats_.full_frame_detections;
    source_->complete(frame_);
    by_id.clear();
    for (const TagDetection& d : detector_.detect(frame_)) by_id[d.id].push_back(d);
  }
  take_detections(by_id);
  state_.time = frame_.time;
  if (opt_.regions) set_next_regions();
  return state_;
}

}  // namespace pushbench
