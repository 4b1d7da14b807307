#include "app/jobs.h"

#include <spdlog/spdlog.h>

#include <filesystem>

#include "app/render_flags.h"
#include "camera/sim_camera.h"
#include "engine/collect/collect.h"
#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/deliver/dipole.h"
#include "engine/session/session.h"
#include "engine/sim/perturb.h"
#include "engine/strategy/strategy.h"
#include "media/image_io.h"
#include "media/sink.h"

namespace fs = std::filesystem;

namespace pushbench::app {

const char* track_log_header() {
  return "frame,time,robot_x,robot_y,robot_theta,object_x,object_y,object_theta,robot_fresh,object_"
         "fresh,goal_x,"
         "goal_y,goal_fresh\n";
}

std::string track_log_line(long frame, const TrackedState& s) {
  char line[256];
  std::snprintf(line, sizeof line, "%ld,%.4f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%d,%d,%.5f,%.5f,%d\n",
                frame, s.time, s.X_WR.p.x, s.X_WR.p.y, s.X_WR.theta, s.X_WO.p.x, s.X_WO.p.y,
                s.X_WO.theta, s.robot_fresh, s.object_fresh, s.p_WG.x, s.p_WG.y, s.goal_fresh);
  return line;
}

DeliveryResult run_delivery(const Setup& setup, const StartPose& start, Vec2 goal, uint64_t seed,
                            const DeliveryJob& job, render::FrameRecorder* recorder) {
  if ((!job.camera_video.empty() || !job.track_log.empty()) && job.tracker != "camera")
    throw InputError("--camera-video and --track-log need --tracker camera");
  std::unique_ptr<media::FrameSink> camera_sink;
  std::string log;
  const AprilTagTracker* tracker = nullptr;
  const bool logging = !job.track_log.empty();
  if (logging) log = track_log_header();
  // The job runs through the same session as `serve`, unpaced: one path for both.
  SessionOptions so;
  so.setup = setup;
  so.start_pose = start;
  so.seed = seed;
  so.speed = 0;
  so.publish = false;
  so.tracker_label = job.tracker;
  so.delivery = job.options;
  so.on_event = [](const SessionEvent& e) {
    if (e.kind == "info") spdlog::info("{}", e.text);
  };
  auto strategy = std::make_shared<PushStrategy>();
  strategy->samples = job.samples;
  so.preloaded = strategy;
  so.make_rig = [&](const SceneDef& scene, const ObjectDef& object, const StartPose& at,
                    uint64_t s) {
    if (job.hardware.real()) return make_hardware_rig(job.hardware, scene, object);
    if (job.tracker != "camera") return make_rig(job.tracker, scene, object, at, s);
    camera::CameraRig cr = camera::make_camera_rig(scene, object, at, s);
    tracker = cr.tracker;
    if (!job.camera_video.empty()) {
      // Whole frames for the video: the tracker still reads its regions.
      cr.camera->set_render_regions(false);
      camera_sink = media::make_video_sink(job.camera_video, scene.camera.fps);
    }
    return std::move(cr.rig);
  };
  long frame = 0;
  so.on_tick = [&](const Rig& r) {
    if (recorder)
      recorder->tick(r.time(), r.state().X_WR.p, r.state().X_WO.p,
                     [&r] { return make_scene_view(r); });
    if (tracker) {
      const GrayImage& f = tracker->last_frame();
      if (camera_sink && f.width > 0) camera_sink->write(media::to_image(f));
    }
    if (logging) log += track_log_line(frame, r.state());
    ++frame;
  };
  Session session(so);
  Command c;
  c.kind = Command::Kind::kDeliver;
  c.goal = goal;
  c.goal_heading = job.goal_heading;
  c.tolerance = job.tolerance;
  c.method = job.method;
  c.time_limit = job.time_limit;
  c.source = "cli";
  const Reply rep = session.run_job(c);
  if (!rep.ok()) throw InputError((rep.field == "goal" ? "--goal: " : "") + rep.error);
  const DeliveryResult r = session.last_delivery();
  if (recorder) recorder->finish();
  if (camera_sink) {
    camera_sink->finish();
    spdlog::info("wrote {} ({} camera frames)", camera_sink->path(), camera_sink->frames());
  }
  if (!job.track_log.empty()) {
    write_file_atomically(job.track_log, log);
    spdlog::info("wrote {}", job.track_log);
  }
  return r;
}

void apply_perturbation(ObjectDef& object, const std::string& text, uint64_t seed) {
  if (text.empty()) return;
  std::string what;
  object = perturbed_object(object, parse_perturbation(text), seed, &what);
  spdlog::info("perturb {}", what);
}

}  // namespace pushbench::app
