// The simulated ceiling camera: draws what a webcam over the table would see, with the markers'
// AprilTag codes, through the pinhole and lens model of the scene, then adds optics blur,
// uneven lighting and sensor noise. It is a FrameSource, so the camera tracker cannot tell it
// from a real camera.
#pragma once

#include <deque>
#include <map>
#include <memory>
#include <optional>

#include "draw/canvas.h"
#include "engine/control/rig.h"
#include "engine/core/scene_view.h"
#include "engine/sim/world.h"
#include "engine/tracking/apriltag_tracker.h"
#include "engine/tracking/camera_model.h"
#include "engine/tracking/frame.h"
#include "engine/tracking/tag_detector.h"

namespace pushbench::camera {

/// Draws one grey frame of a scene through a camera (no noise, blur or latency).
class CameraRenderer {
 public:
  explicit CameraRenderer(const CameraDef& def);
  ~CameraRenderer();
  /// The scene as the camera sees it: table, obstacles, object, robot, goal marker, all
  /// markers drawn from their family's code bits. `occluders` (W polygons) hide what is under.
  /// `window` (px, empty = the whole frame) draws only that part of the frame, at its size.
  draw::Canvas draw(const SceneView& view, const std::vector<Polygon>& occluders = {},
                    PixelRect window = {}) const;
  /// Fills (2x supersampled, on the CPU: hard_raster.h) and applies blur, vignetting and noise.
  void render(const SceneView& view, double time, GrayImage& out,
              const std::vector<Polygon>& occluders = {});
  /// Renders only `regions` of the frame (the rest stays as it was); each region is processed
  /// like the whole frame (blur, lighting, noise), with a small border for the blur.
  void render_regions(const SceneView& view, double time, GrayImage& out,
                      const std::vector<Polygon>& occluders, const std::vector<PixelRect>& regions);
  const CameraModel& model() const { return model_; }
  const CameraDef& def() const { return def_; }
  void set_seed(uint64_t seed);

 private:
  CameraDef def_;
  CameraModel model_;
  struct Mats;
  std::vector<float> gain_;  // vignetting per pixel
  std::unique_ptr<Mats> mats_;
  const TagPattern& pattern(int id) const;
  struct StaticPx {
    bool valid = false;
    Vec2 table_size;  // m, what `table` was made from
    std::vector<Polygon> obstacles_W;
    Polygon table;                   // px, full frame, edges split so that distortion bends them
    std::vector<Polygon> obstacles;  // px
  };
  const StaticPx& static_px(const SceneView& v) const;
  mutable StaticPx static_;
  mutable std::map<int, TagPattern> patterns_;  // by marker id
};

/// A FrameSource over a simulated world: renders at each grab and delivers frames `latency` late.
class SimCamera final : public FrameSource {
 public:
  SimCamera(const World& world, const CameraDef& def, Vec2 goal, uint64_t seed);
  bool grab(double now, GrayImage& out) override;
  void set_regions(const std::vector<PixelRect>& regions) override { regions_ = regions; }
  void complete(GrayImage& frame) override;
  /// Render only the regions the tracker asks for (default), or always whole frames.
  void set_render_regions(bool on) { use_regions_ = on; }
  void set_goal(Vec2 goal) { goal_ = goal; }
  /// Hides everything under `polygon` (W) until simulated time `until` (s): an occlusion.
  void occlude(Polygon polygon, double until) { occluders_.push_back({std::move(polygon), until}); }
  const CameraModel& model() const { return renderer_.model(); }

  struct Exposure {
    double time;                     // s
    SceneView view;                  // the world at exposure
    std::vector<Polygon> occluders;  // W
  };
  /// grab() without the drawing: exposes the world at `now` (s) and returns the newest exposure
  /// at least `latency` old, when one came due. For a camera drawn elsewhere (CameraThread).
  std::optional<Exposure> expose(double now);

 private:
  const World& world_;
  CameraRenderer renderer_;
  Vec2 goal_;
  std::deque<Exposure> queue_;  // exposed, not yet delivered (latency)
  std::vector<std::pair<Polygon, double>> occluders_;
  std::vector<PixelRect> regions_;
  bool use_regions_ = true;
  Exposure last_{0.0, {}, {}};
  bool frame_whole_ = false;
};

/// A rig whose poses come from AprilTag detections on simulated camera frames, with the
/// simulated camera's exact calibration. The pointers stay valid while the rig lives.
struct CameraRig {
  std::unique_ptr<Rig> rig;
  AprilTagTracker* tracker = nullptr;
  SimCamera* camera = nullptr;
};
CameraRig make_camera_rig(const SceneDef& scene, const ObjectDef& object, const StartPose& start,
                          uint64_t seed, const CameraTrackerOptions& options = {});

}  // namespace pushbench::camera
