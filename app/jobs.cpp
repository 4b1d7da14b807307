#include "app/jobs.h"

#include <spdlog/spdlog.h>

#include <filesystem>

#include "app/render_flags.h"
#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "render/camera_renderer.h"
#include "render/image_io.h"
#include "render/sink.h"
#include "engine/collect/collect.h"
#include "engine/deliver/dipole.h"
#include "engine/strategy/strategy.h"

namespace fs = std::filesystem;

namespace pushbench::app {

const char* track_log_header() {
  return "frame,time,robot_x,robot_y,robot_theta,object_x,object_y,object_theta,robot_fresh,object_fresh,goal_x,"
         "goal_y,goal_fresh\n";
}

std::string track_log_line(long frame, const TrackedState& s) {
  char line[256];
  std::snprintf(line, sizeof line, "%ld,%.4f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%d,%d,%.5f,%.5f,%d\n", frame, s.time, s.X_WR.p.x,
                s.X_WR.p.y, s.X_WR.theta, s.X_WO.p.x, s.X_WO.p.y, s.X_WO.theta, s.robot_fresh, s.object_fresh, s.p_WG.x,
                s.p_WG.y, s.goal_fresh);
  return line;
}

DeliveryResult run_delivery(const Setup& setup, const StartPose& start, Vec2 goal, uint64_t seed,
                            const DeliveryJob& job, render::FrameRecorder* recorder) {
  if ((!job.camera_video.empty() || !job.track_log.empty()) && job.tracker != "camera")
    throw InputError("--camera-video and --track-log need --tracker camera");
  std::unique_ptr<Rig> rig_ptr;
  std::unique_ptr<render::FrameSink> camera_sink;
  std::string log;
  if (job.tracker == "camera") {
    render::CameraRig cr = render::make_camera_rig(setup.scene, setup.object, start, seed);
    rig_ptr = std::move(cr.rig);
    if (!job.camera_video.empty()) {
      // Whole frames for the video: the tracker still reads its regions.
      cr.camera->set_render_regions(false);
      camera_sink = render::make_video_sink(job.camera_video, setup.scene.camera.fps);
    }
    render::FrameSink* sink = camera_sink.get();
    const AprilTagTracker* tracker = cr.tracker;
    const bool logging = !job.track_log.empty();
    if (logging) log = track_log_header();
    long frame = 0;
    render::FrameRecorder* rec = recorder;
    rig_ptr->set_tick_observer([=, &log](const Rig& r) mutable {
      if (rec) rec->tick(r.time(), r.state().X_WR.p, r.state().X_WO.p, [&r] { return make_scene_view(r); });
      const GrayImage& f = tracker->last_frame();
      if (sink && f.width > 0) sink->write(render::to_image(f));
      if (logging) log += track_log_line(frame, r.state());
      ++frame;
    });
  } else {
    rig_ptr = make_rig(job.tracker, setup.scene, setup.object, start, seed);
    if (recorder) record_rig(*rig_ptr, *recorder);
  }
  Rig& rig = *rig_ptr;
  rig.tracker().set_goal(goal);
  DeliveryResult r;
  if (job.method == "learned") {
    DeliveryParams p;
    p.regression.k = job.k;
    p.regression.kernel_width = job.kernel_width;
    p.offset = job.offset;
    p.time_limit = job.time_limit;
    p.object_radius = setup.object.marker_bounding_radius();
    KernelRegression reg(job.samples, SearchBackend::kKdTree, p.regression);
    r = deliver_learned(rig, reg, goal, p);
  } else {
    DipoleParams p;
    p.time_limit = job.time_limit;
    r = deliver_dipole(rig, goal, p);
  }
  rig.set_tick_observer(nullptr);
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

std::vector<PushSample> load_or_collect(const SceneDef& scene, const ObjectDef& object, const std::string& file,
                                        bool evaluate, int samples, uint64_t seed) {
  if (fs::exists(file)) {
    try {
      PushStrategy st = load_strategy(file);
      int initial = 0;
      for (const auto& s : st.samples) initial += s.source == SampleSource::kInitial;
      const auto named = st.meta.find("object");
      if (named != st.meta.end() && named->second != object.name) {
        spdlog::warn("{} was collected for '{}', not '{}': collecting again", file, named->second, object.name);
      } else if (initial >= samples) {
        spdlog::info("reusing {} ({} samples)", file, st.samples.size());
        return st.samples;
      } else {
        spdlog::warn("{} has {} initial samples, {} wanted: collecting again", file, initial, samples);
      }
    } catch (const InputError& e) {
      spdlog::warn("{}: collecting again", e.what());
    }
  }
  Rig rig(scene, object, scene.start, seed);
  CollectParams cp = collect_params_for(object);
  cp.samples = samples;
  cp.evaluate = evaluate;
  KernelRegression reg({});
  Rng rng(seed);
  PushStrategy st;
  st.meta = strategy_metadata(scene, object, cp, seed);
  const CollectResult res = collect_strategy(rig, reg, cp, rng, [&](const PushSample& s) { st.samples.push_back(s); });
  add_collection_summary(st.meta, res);
  save_strategy(st, file);
  spdlog::info("collected {}: {} samples ({} supplemental), {:.0f} simulated min{}", file, st.samples.size(),
               res.progress.supplemental, res.progress.sim_time / 60.0,
               evaluate ? (res.converged ? ", converged" : ", evaluation did NOT converge") : "");
  return st.samples;
}

}  // namespace pushbench::app
