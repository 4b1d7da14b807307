// The camera tracker: AprilTag detections on frames from any FrameSource, through a camera
// calibration, mapped by marker ID to the robot, the object and the goal. Each marker is looked
// for in a region around where its motion predicts it; the full frame is searched to acquire or
// re-acquire. Detections with a low decision margin, duplicated IDs and jumps faster than
// physics allows are rejected.
#pragma once

#include <functional>
#include <map>
#include <memory>

#include "engine/tracking/camera_model.h"
#include "engine/tracking/frame.h"
#include "engine/tracking/marker_refiner.h"
#include "engine/tracking/tag_detector.h"
#include "engine/tracking/tracker.h"

namespace pushbench {

struct MarkerIds {
  int robot = 0;
  int object = 1;
  int goal = 2;
};

struct CameraTrackerOptions {
  // Contrast 20 grey levels: flat, noisy table is not segmented (10x faster on noisy frames);
  // markers have well over 100.
  DetectorOptions detector{.min_contrast = 20};
  double min_margin = 25.0;     // reject decodes with a lower decision margin
  double max_speed = 0.5;       // m/s: a marker seen to move faster jumped (a false detection)
  double max_turn_rate = 12.0;  // rad/s
  // px around the predicted marker square: its white ring (3 px at 5 cm and 2.2 mm/px), what
  // prediction misses, and context for the detector's 4 px threshold tiles. Larger regions
  // take in other edges (the robot's rim), which the detector then tries to fit quads to.
  double region_margin = 8.0;
  double reacquire_after = 0.5;  // s without a marker: accept it anywhere again
  // The goal marker lies still: its region is read every `goal_every` frames, and the full
  // frame is searched for a missing goal every `goal_search_period` s (and after set_goal).
  int goal_every = 10;
  double goal_search_period = 5.0;  // s
  bool regions = true;              // false: always detect on the full frame
  // A marker seen in the last frame is first followed by its edges from where it was (the
  // refiner); a detection in its region only when that fails. false: always detect.
  bool refine = true;
  MarkerRefinerOptions refiner;
  // Gaussian blur (quad_sigma, px) for region detection. Off: in 40 px regions it saves no time
  // and costs heading accuracy (docs/RESULTS.md, "Camera tracking accuracy"). The full-frame search
  // keeps the detector's own sigma, since there the blur loses small markers.
  float region_sigma = 0.0f;
};

/// Counters for benchmarks and tests.
struct CameraTrackerStats {
  long frames = 0;
  long full_frame_detections = 0;
  long region_detections = 0;
  long refined = 0;  // markers followed by the refiner, with no detection
  long rejected_margin = 0, rejected_duplicate = 0, rejected_jump = 0;
  long seen[3] = {0, 0, 0};  // frames in which robot, object, goal were found
};

class AprilTagTracker final : public Tracker {
 public:
  AprilTagTracker(std::unique_ptr<FrameSource> source, CameraModel model, MarkerIds ids,
                  CameraTrackerOptions options = {});
  TrackedState update(double now) override;
  /// The goal marker is seen by the camera; in simulation `on_goal` moves it there.
  void set_goal(Vec2 p_WG) override;
  void set_goal_mover(std::function<void(Vec2)> on_goal) { on_goal_ = std::move(on_goal); }
  const CameraTrackerStats& stats() const { return stats_; }
  long rejections() const override {
    return stats_.rejected_margin + stats_.rejected_duplicate + stats_.rejected_jump;
  }
  /// Seconds since each marker (robot, object, goal) was last seen, at the last update.
  double age(int which) const { return last_time_ - track_[which].seen_at; }
  FrameSource& source() { return *source_; }
  /// The last frame read (for recording and debugging).
  const GrayImage& last_frame() const { return frame_; }

 private:
  struct Track {
    bool known = false;
    Pose2 pose;                   // W
    Vec2 velocity;                // m/s
    double seen_at = -1e9;        // s
    std::array<Vec2, 4> corners;  // px, last detection
  };
  PixelRect region_for(const Track& t, double dt) const;
  /// Where the last corners move in the image by the predicted motion over `dt` (s).
  Vec2 predicted_shift(const Track& t, double dt) const;
  bool accept(Track& t, const Pose2& pose, double time);
  /// Whether marker `which` (robot, object, goal) is looked for in its region in frame `frame`.
  bool searched_in_region(int which, long frame) const;
  using Detections = std::map<int, std::vector<TagDetection>>;  // by marker ID
  /// Each known marker in the frame: followed by the refiner, else detected in its region.
  void detect_in_regions(Detections& by_id);
  /// The frame's detections of the robot, object and goal, weak, duplicated and jumping ones
  /// left out, into their tracks and the state.
  void take_detections(Detections& by_id);
  /// Tells the source where the next frame will be read.
  void set_next_regions();

  std::unique_ptr<FrameSource> source_;
  CameraModel model_;
  MarkerIds ids_;
  CameraTrackerOptions opt_;
  TagDetector detector_;         // full frame
  TagDetector region_detector_;  // regions
  Track track_[3];
  TagPattern pattern_[3];  // robot, object, goal; empty for an ID outside the family
  TrackedState state_;
  GrayImage frame_;
  double last_time_ = 0.0;
  double last_goal_search_ = -1e9;  // s
  double goal_moved_at_ = 1e300;    // s: set_goal was called then; frames from then search anew
  CameraTrackerStats stats_;
  std::function<void(Vec2)> on_goal_;
};

/// The marker pose on the table from a detection's corners (library order), through `model`.
Pose2 marker_pose(const CameraModel& model, const std::array<Vec2, 4>& corners);

}  // namespace pushbench
