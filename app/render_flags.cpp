#include "app/render_flags.h"

#include <spdlog/spdlog.h>

#include <filesystem>

#include "camera/sim_camera.h"
#include "engine/core/error.h"

namespace pushbench::app {

void add_render_flags(CLI::App* c, RenderFlags& f, bool per_trial) {
  if (per_trial) {
    c->add_option("--frames", f.frames, "Directory: PNG frames of each trial in DIR/<trial>/");
    c->add_option("--video", f.video, "Directory: one video per trial, DIR/<trial>.mp4");
  } else {
    c->add_option("--frames", f.frames,
                  "Write the workbench view as a PNG per frame into this directory");
    c->add_option("--video", f.video,
                  "Write the workbench view as a video (.mp4: H.264, .avi: MJPG)");
  }
  c->add_option("--codec", f.codec,
                "Video fourcc instead of the extension's default (avc1 / MJPG)");
  c->add_option("--speed", f.speed, "Simulated seconds per video second (time-lapse above 1)")
      ->capture_default_str();
  c->add_option("--gl", f.gl,
                "Off-screen GL backend: osmesa | egl (default: $PUSHBENCH_GL or osmesa)");
  c->add_option("--width", f.width, "Frame width (px)")->capture_default_str();
  c->add_option("--height", f.height, "Frame height (px)")->capture_default_str();
}

void check_tracker(const std::string& t) {
  if (t != "truth" && t != "camera")
    throw InputError("--tracker: must be 'truth' or 'camera', got '" + t + "'");
}

std::unique_ptr<Rig> make_rig(const std::string& tracker, const SceneDef& scene,
                              const ObjectDef& object, const StartPose& start, uint64_t seed) {
  check_tracker(tracker);
  if (tracker == "truth") return std::make_unique<Rig>(scene, object, start, seed);
  return camera::make_camera_rig(scene, object, start, seed).rig;
}

render::GlBackend backend_of(const std::string& gl) {
  return gl.empty() ? render::default_backend() : render::parse_backend(gl, "--gl");
}

render::RecorderOptions recorder_options(const RenderFlags& f, const std::string& video,
                                         const std::string& frames) {
  if (f.width < 64 || f.height < 64 || f.width > 7680 || f.height > 4320)
    throw InputError("--width/--height: frames must be 64x64 to 7680x4320 px");
  if (!(f.speed > 0.0)) throw InputError("--speed: must be positive");
  render::RecorderOptions o;
  o.frames_dir = frames;
  o.video = video;
  o.codec = f.codec;
  o.speed = f.speed;
  o.style.width = f.width;
  o.style.height = f.height;
  o.style.ui = f.height / 720.0;
  o.backend = backend_of(f.gl);
  return o;
}

render::RecorderOptions recorder_options(const RenderFlags& f) {
  return recorder_options(f, f.video, f.frames);
}

void record_rig(Rig& rig, render::FrameRecorder& rec) {
  rig.set_tick_observer([&rec](const Rig& r) {
    rec.tick(r.time(), r.state().X_WR.p, r.state().X_WO.p, [&r] { return make_scene_view(r); });
  });
}

namespace {

class TrialRecorder final : public TrialObserver {
 public:
  explicit TrialRecorder(const render::RecorderOptions& o) : rec_(o) {}
  void attach(Rig& rig) override {
    rig_ = &rig;
    record_rig(rig, rec_);
  }
  void finish(const TrialOutcome&) override {
    if (rig_) rig_->set_tick_observer(nullptr);
    rec_.finish();
    for (const std::string& line : rec_.report()) spdlog::info("{}", line);
  }

 private:
  render::FrameRecorder rec_;
  Rig* rig_ = nullptr;
};

std::string trial_name(const TrialSpec& s) {
  std::string n = s.object + "-" + s.start + "-" + s.method + "-t" + std::to_string(s.trial);
  if (s.samples > 0) n += "-s" + std::to_string(s.samples);
  return n;
}

}  // namespace

std::function<std::unique_ptr<TrialObserver>(const TrialSpec&)> trial_recorders(
    const RenderFlags& f) {
  if (f.video.empty() && f.frames.empty()) return {};
  for (const std::string& dir : {f.video, f.frames}) {
    if (dir.empty()) continue;
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (!std::filesystem::is_directory(dir))
      throw InputError(dir + ": cannot create the output directory");
  }
  recorder_options(f, "", "");  // validates the flags now
  const std::string ext = f.codec == "MJPG" ? ".avi" : ".mp4";
  return [f, ext](const TrialSpec& spec) -> std::unique_ptr<TrialObserver> {
    const std::string name = trial_name(spec);
    const std::string video =
        f.video.empty() ? "" : (std::filesystem::path(f.video) / (name + ext)).string();
    const std::string frames =
        f.frames.empty() ? "" : (std::filesystem::path(f.frames) / name).string();
    return std::make_unique<TrialRecorder>(recorder_options(f, video, frames));
  };
}

}  // namespace pushbench::app
