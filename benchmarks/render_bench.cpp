// Rendering and camera tracking: the workbench view at 1280x720 with 10,000-point trajectories and
// 700 samples, per backend; video encoding; figure generation. Compare rows of one run (shared
// machine).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "camera/sim_camera.h"
#include "engine/collect/collect.h"
#include "engine/control/scenario.h"
#include "engine/core/rng.h"
#include "engine/deliver/deliver.h"
#include "engine/deliver/dipole.h"
#include "engine/tracking/apriltag_tracker.h"
#include "media/image_io.h"
#include "media/sink.h"
#include "render/figures/figures.h"
#include "render/gl/raster.h"
#include "render/view/workbench_view.h"

namespace {

using namespace pushbench;
using namespace pushbench::render;
using namespace pushbench::draw;
using namespace pushbench::media;
using namespace pushbench::camera;

SceneView heavy_view() {
  Setup s = load_setup("fig10", "L-shape");
  Rig rig(s.scene, s.object, s.scene.start_named("A"), 1);
  SceneView v = make_scene_view(rig);
  Rng rng(7);
  Vec2 r{-0.6, 0.3}, o{-0.35, 0.35};
  for (int i = 0; i < 10000; ++i) {  // random walks: 10,000 points each
    r += Vec2{0.0001 + rng.normal(0.0015), rng.normal(0.0015)};
    o += Vec2{0.0001 + rng.normal(0.001), rng.normal(0.001)};
    v.robot_track.push_back(r);
    v.object_track.push_back(o);
  }
  for (int i = 0; i < 700; ++i) {
    const Vec2 p{rng.uniform(-0.15, 0.15), rng.uniform(-0.15, 0.15)};
    v.samples.push_back({p, p + Vec2{rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05)},
                         p + Vec2{rng.uniform(-0.03, 0.03), rng.uniform(-0.03, 0.03)}});
  }
  v.activity.has_goal = true;
  v.activity.goal = s.scene.goal;
  v.activity.success_radius = 0.022;
  v.activity.has_circle = true;
  v.activity.circle_centre = v.object_marker.X_WM.p;
  v.activity.circle_radius = 0.2;
  v.activity.job = "learned";
  return v;
}

void BM_BuildCanvas(benchmark::State& state) {
  const SceneView v = heavy_view();
  for (auto _ : state) benchmark::DoNotOptimize(draw_workbench(v));
}
BENCHMARK(BM_BuildCanvas)->Unit(benchmark::kMillisecond);

void BM_WorkbenchFrame(benchmark::State& state) {
  const GlBackend b = state.range(0) ? GlBackend::kEgl : GlBackend::kOsMesa;
  const SceneView v = heavy_view();
  Rasterizer r(b);
  state.SetLabel(std::string(backend_name(b)) + ", " + r.renderer());
  Image frame;
  for (auto _ : state) {
    r.draw(draw_workbench(v), frame);
    benchmark::DoNotOptimize(frame.rgba.data());
  }
  state.counters["fps"] = benchmark::Counter(state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_WorkbenchFrame)
    ->Arg(0)
    ->Arg(1)
    ->ArgName("egl")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_EncodePng(benchmark::State& state) {
  Rasterizer r(GlBackend::kOsMesa);
  const Image img = r.draw(draw_workbench(heavy_view()));
  for (auto _ : state) benchmark::DoNotOptimize(encode_png(img));
}
BENCHMARK(BM_EncodePng)->Unit(benchmark::kMillisecond);

void BM_VideoEncode(benchmark::State& state) {
  const bool h264 = state.range(0);
  Rasterizer r(GlBackend::kOsMesa);
  const Image img = r.draw(draw_workbench(heavy_view()));
  const std::string path =
      (std::filesystem::temp_directory_path() / (h264 ? "pb-bench.mp4" : "pb-bench.avi")).string();
  auto sink = make_video_sink(path, 30.0);
  state.SetLabel(h264 ? "H.264 mp4" : "MJPG avi");
  for (auto _ : state) sink->write(img);
  sink->finish();
  std::filesystem::remove(path);
  state.counters["fps"] = benchmark::Counter(state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_VideoEncode)
    ->Arg(1)
    ->Arg(0)
    ->ArgName("h264")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_FigureStrategy(benchmark::State& state) {
  Setup s = load_setup("fig10", "L-shape");
  Rng rng(3);
  std::vector<PushSample> samples;
  for (int i = 0; i < 700; ++i) {
    PushSample p;
    p.p = {rng.uniform(-0.15, 0.15), rng.uniform(-0.15, 0.15)};
    p.r = {rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05)};
    p.s = {rng.uniform(-0.03, 0.03), rng.uniform(-0.03, 0.03)};
    samples.push_back(p);
  }
  Rasterizer r(GlBackend::kOsMesa);
  FigureStyle st;  // 6 x 4.5 in at 200 dpi
  for (auto _ : state)
    benchmark::DoNotOptimize(encode_png(r.draw(figure_strategy(samples, s.object, st)), st.dpi));
}
BENCHMARK(BM_FigureStrategy)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

namespace {
// What a frame costs before anything is drawn (clear, read-back, flip): the floor under every
// frame.
void BM_EmptyFrame(benchmark::State& state) {
  pushbench::render::Rasterizer r(pushbench::render::GlBackend::kOsMesa);
  pushbench::draw::Canvas c;
  c.width = 1280;
  c.height = 720;
  pushbench::draw::Image frame;
  for (auto _ : state) {
    r.draw(c, frame);
    benchmark::DoNotOptimize(frame.rgba.data());
  }
}
BENCHMARK(BM_EmptyFrame)->Unit(benchmark::kMillisecond)->UseRealTime();
}  // namespace

// ---- camera tracking ----
namespace {
using namespace pushbench;
using namespace pushbench::render;
using namespace pushbench::draw;
using namespace pushbench::media;
using namespace pushbench::camera;

struct CameraScene {
  SceneDef scene = load_setup("fig10", "L-shape").scene;
  ObjectDef object = load_setup("fig10", "L-shape").object;
  SceneView view;
  CameraScene(double noise) {
    scene.camera.noise = noise;
    World w(scene, object, scene.start_named("A"));
    view = make_world_view(w);
    view.activity.has_goal = true;
    view.activity.goal = scene.goal;
  }
  /// Regions around the three markers as the tracker asks for them: the marker's square in the
  /// image and the tracker's margin around it.
  std::vector<PixelRect> regions(const CameraModel& m) const {
    std::vector<PixelRect> out;
    const double margin = CameraTrackerOptions{}.region_margin;
    const MarkerView goal{scene.goal_marker_id, {view.activity.goal, 0.0}, view.object_marker.size};
    for (const MarkerView& mk : {view.robot_marker, view.object_marker, goal}) {
      double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
      for (Vec2 c : {Vec2{-1, -1}, Vec2{1, -1}, Vec2{1, 1}, Vec2{-1, 1}}) {
        const Vec2 q = m.project(mk.X_WM.transform(c * (0.5 * mk.size)));
        x0 = std::min(x0, q.x), x1 = std::max(x1, q.x), y0 = std::min(y0, q.y),
        y1 = std::max(y1, q.y);
      }
      out.push_back({int(std::floor(x0 - margin)), int(std::floor(y0 - margin)),
                     int(std::ceil(x1 + margin)), int(std::ceil(y1 + margin))});
    }
    return out;
  }
};

void BM_CameraRender(benchmark::State& state) {
  CameraScene s(1.0);
  CameraRenderer cam(s.scene.camera);
  GrayImage frame;
  const bool regions = state.range(0);
  const auto rs = s.regions(cam.model());
  for (auto _ : state) {
    if (regions)
      cam.render_regions(s.view, 0.0, frame, {}, rs);
    else
      cam.render(s.view, 0.0, frame);
    benchmark::DoNotOptimize(frame.pixels.data());
  }
  state.SetLabel(regions ? "3 regions of " + std::to_string(rs[0].x1 - rs[0].x0) +
                               " px, as the tracker reads them"
                         : "full 960x720 frame");
}
BENCHMARK(BM_CameraRender)
    ->Arg(0)
    ->Arg(1)
    ->ArgName("regions")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_Detect(benchmark::State& state) {
  const double noise = static_cast<double>(state.range(0));
  const bool regions = state.range(1);
  CameraScene s(noise);
  CameraRenderer cam(s.scene.camera);
  DetectorOptions dopt;
  dopt.sigma = static_cast<float>(state.range(2)) / 10.0f;
  dopt.min_contrast = static_cast<int>(state.range(3));
  TagDetector det(dopt);
  const auto rs = s.regions(cam.model());
  // A set of frames with fresh noise, so that recall is measured over many.
  std::vector<GrayImage> frames(8);
  for (size_t i = 0; i < frames.size(); ++i) {
    cam.set_seed(i + 1);
    cam.render(s.view, 0.0, frames[i]);
  }
  long found = 0, tried = 0;
  size_t i = 0;
  for (auto _ : state) {
    const GrayImage& f = frames[i++ % frames.size()];
    if (regions) {
      for (const PixelRect& r : rs) found += det.detect(f, r).size();
    } else {
      found += det.detect(f).size();
    }
    tried += 3;
  }
  state.counters["recall"] = static_cast<double>(found) / tried;
  state.SetLabel(std::string(regions ? "regions" : "full frame") + ", noise " +
                 std::to_string(int(noise)) + ", quad_sigma " +
                 std::to_string(dopt.sigma).substr(0, 3) + ", min contrast " +
                 std::to_string(dopt.min_contrast));
}
// Full frame and regions at the library's default contrast (5) and the tracker's (20); quad_sigma
// 0.8 (the region_sigma option) on regions only.
void detect_args(benchmark::internal::Benchmark* b) {
  for (int noise : {0, 1, 2})
    for (int regions : {0, 1}) {
      b->Args({noise, regions, 0, 5});
      b->Args({noise, regions, 0, 20});
    }
  for (int noise : {0, 1, 2}) b->Args({noise, 1, 8, 20});
}
BENCHMARK(BM_Detect)
    ->Apply(detect_args)
    ->ArgNames({"noise", "regions", "sigma10", "contrast"})
    ->Unit(benchmark::kMillisecond);

void BM_DeliverySimPerWall(benchmark::State& state) {
  const bool camera = state.range(0);
  Setup s = load_setup("fig10", "disk");
  double sim = 0.0;
  for (auto _ : state) {
    StartPose start{{{0.1, 0.1}, 0.0}, {-0.05, 0.1}};
    std::unique_ptr<Rig> rig = camera ? make_camera_rig(s.scene, s.object, start, 11).rig
                                      : std::make_unique<Rig>(s.scene, s.object, start, 11);
    rig->tracker().set_goal({0.5, 0.35});
    DeliveryRequest p = delivery_to({0.5, 0.35});
    p.options.time_limit = 60.0;
    sim += deliver_dipole(*rig, p).time;
  }
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(sim, benchmark::Counter::kIsRate);
  state.SetLabel(camera ? "camera tracker" : "truth tracker");
}
BENCHMARK(BM_DeliverySimPerWall)
    ->Arg(0)
    ->Arg(1)
    ->ArgName("camera")
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->MinTime(2.0);

/// The camera loop on a learned delivery: the L-shape from fig10's start A to its goal with a
/// 400-sample strategy (collected once, truth tracker), the same seeds with the truth tracker
/// (arg 0), the camera tracker (arg 1) and the camera tracker detecting every marker in its region
/// instead of following it by its edges (arg 2), the rig's set-up included. Besides the rate it
/// counts what the camera tracker costs in frames and how accurate it stays: the 95th percentile
/// position and heading errors of fresh robot and object poses against the truth at exposure.
void BM_CameraLoop(benchmark::State& state) {
  const bool camera = state.range(0) != 0;
  CameraTrackerOptions tracker_options;
  tracker_options.refine = state.range(0) != 2;
  static const Setup setup = load_setup("fig10", "L-shape");
  static const std::vector<PushSample> strategy = [] {
    Rig rig(setup.scene, setup.object, setup.scene.start, 5);
    CollectParams P = collect_params_for(setup.object);
    P.samples = 400;
    KernelRegression reg({});
    Rng rng(5);
    collect_strategy(rig, reg, P, rng);
    return reg.samples();
  }();
  const CollectParams P = collect_params_for(setup.object);
  double sim = 0.0;
  long ok = 0, frames = 0, full = 0, refined = 0, trials = 0;
  std::vector<double> pos_err, head_err;
  uint64_t seed = 1;
  for (auto _ : state) {
    CameraRig cr;
    std::unique_ptr<Rig> truth_rig;
    if (camera)
      cr = make_camera_rig(setup.scene, setup.object, setup.scene.start_named("A"), seed,
                           tracker_options);
    else
      truth_rig =
          std::make_unique<Rig>(setup.scene, setup.object, setup.scene.start_named("A"), seed);
    Rig& rig = camera ? *cr.rig : *truth_rig;
    ++seed;
    // Truth by tick time; a tracked state carries the time its frame was exposed.
    std::map<long, std::pair<Pose2, Pose2>> truth;
    rig.set_tick_observer([&](const Rig& r) {
      truth[std::lround(r.time() * 1e6)] = {r.world().robot_pose(), r.world().object_marker_pose()};
      const TrackedState& s = r.state();
      auto it = truth.find(std::lround(s.time * 1e6));
      if (it == truth.end()) return;
      const Pose2* seen[2] = {s.robot_fresh ? &s.X_WR : nullptr,
                              s.object_fresh ? &s.X_WO : nullptr};
      const Pose2* real[2] = {&it->second.first, &it->second.second};
      for (int k = 0; k < 2; ++k)
        if (seen[k]) {
          pos_err.push_back(norm(seen[k]->p - real[k]->p));
          head_err.push_back(std::abs(wrap_angle(seen[k]->theta - real[k]->theta)));
        }
    });
    KernelRegression reg(strategy);
    DeliveryRequest request = delivery_to(setup.scene.goal);
    request.object_radius = P.object_radius;
    const DeliveryResult r = deliver_learned(rig, reg, request);
    rig.set_tick_observer(nullptr);
    sim += r.time;
    ok += r.success();
    ++trials;
    if (camera) {
      frames += cr.tracker->stats().frames;
      full += cr.tracker->stats().full_frame_detections;
      refined += cr.tracker->stats().refined;
    }
  }
  auto p95 = [](std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[static_cast<size_t>(0.95 * (v.size() - 1))];
  };
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(sim, benchmark::Counter::kIsRate);
  state.counters["sim_s"] = sim / std::max(1L, trials);
  state.counters["success"] = double(ok) / std::max(1L, trials);
  if (camera) {
    state.counters["full_frames"] = double(full) / std::max(1L, trials);
    state.counters["refined"] = double(refined) / std::max(1L, frames);
    state.counters["frames"] = double(frames) / std::max(1L, trials);
    state.counters["p95_mm"] = 1000.0 * p95(pos_err);
    state.counters["p95_deg"] = rad2deg(p95(head_err));
  }
  state.SetLabel(!camera                  ? "truth tracker"
                 : tracker_options.refine ? "camera tracker"
                                          : "camera tracker, detecting in regions only");
}
BENCHMARK(BM_CameraLoop)
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("camera")
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(6);
}  // namespace
