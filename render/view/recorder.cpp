#include "render/view/recorder.h"

#include "engine/core/error.h"
#include "media/sink.h"
#include "render/gl/raster.h"

namespace pushbench::render {

FrameRecorder::FrameRecorder(const RecorderOptions& o) : opt_(o) {
  if (!(o.speed > 0.0)) throw InputError("--speed: must be positive");
  if (!(o.fps > 0.0)) throw InputError("frame rate must be positive");
  if (!o.frames_dir.empty()) sinks_.push_back(media::make_png_sink(o.frames_dir));
  if (!o.video.empty()) sinks_.push_back(media::make_video_sink(o.video, o.fps, o.codec));
  if (!sinks_.empty()) raster_ = std::make_unique<Rasterizer>(o.backend);
}

FrameRecorder::~FrameRecorder() = default;

void FrameRecorder::tick(double t, Vec2 robot, Vec2 object,
                         const std::function<SceneView()>& view) {
  robot_track_.push_back(robot);
  object_track_.push_back(object);
  last_view_ = view;
  if (sinks_.empty()) return;
  if (next_ < 0.0) next_ = t;
  if (t + 1e-9 < next_) return;
  next_ += opt_.speed / opt_.fps;
  draw(view());
}

void FrameRecorder::draw(SceneView v) {
  v.robot_track = robot_track_;
  v.object_track = object_track_;
  raster_->draw(draw_workbench(v, opt_.style), frame_);
  for (auto& s : sinks_) s->write(frame_);
  ++frames_;
}

void FrameRecorder::finish() {
  if (finished_) return;
  if (!sinks_.empty() && last_view_) draw(last_view_());
  for (auto& s : sinks_) s->finish();
  finished_ = true;
}

std::vector<std::string> FrameRecorder::report() const {
  std::vector<std::string> out;
  for (const auto& s : sinks_) {
    if (!s->note().empty()) out.push_back(s->note());
    out.push_back("wrote " + s->path() + " (" + std::to_string(s->frames()) + " frames)");
  }
  return out;
}

}  // namespace pushbench::render
