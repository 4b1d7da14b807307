// Records a run as frames at 30 fps of simulated time (or faster with `speed`): keeps the
// tracks, draws the workbench view when a frame is due, and hands it to the sinks.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "draw/image.h"
#include "engine/core/scene_view.h"
#include "render/gl/backend.h"
#include "render/view/workbench_view.h"

namespace pushbench::media {
class FrameSink;
}

namespace pushbench::render {

class Rasterizer;

struct RecorderOptions {
  std::string frames_dir;  // PNG per frame here ("" = none)
  std::string video;       // .mp4 / .avi ("" = none)
  std::string codec;       // fourcc override ("" = by extension)
  double fps = 30.0;       // frames per second of video
  double speed = 1.0;      // simulated seconds per video second (time-lapse above 1)
  ViewStyle style;
  GlBackend backend = GlBackend::kOsMesa;
};

class FrameRecorder {
 public:
  /// Opens the sinks at once, so that a bad path or codec fails before the run starts.
  explicit FrameRecorder(const RecorderOptions& options);
  ~FrameRecorder();
  /// Call once per control tick: extends the tracks, and draws a frame when one is due.
  void tick(double time, Vec2 robot, Vec2 object, const std::function<SceneView()>& view);
  /// Draws the last frame again (the end state) and completes the outputs.
  void finish();
  /// Written outputs and notes, for the user ("wrote out/run.mp4 (412 frames)").
  std::vector<std::string> report() const;
  long frames() const { return frames_; }

 private:
  void draw(SceneView v);
  RecorderOptions opt_;
  std::unique_ptr<Rasterizer> raster_;
  std::vector<std::unique_ptr<media::FrameSink>> sinks_;
  std::vector<Vec2> robot_track_, object_track_;
  double next_ = -1.0;  // simulated time of the next frame (s)
  long frames_ = 0;
  std::function<SceneView()> last_view_;
  draw::Image frame_;  // reused between frames
  bool finished_ = false;
};

}  // namespace pushbench::render
