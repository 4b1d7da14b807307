// Rendering: the workbench view at 1280x720 with 10,000-point trajectories and 700 samples,
// per backend; video encoding; figure generation. Compare rows of one run (shared machine).
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>

#include "engine/control/scenario.h"
#include "engine/core/rng.h"
#include "render/figures.h"
#include "render/image_io.h"
#include "render/raster.h"
#include "render/sink.h"
#include "render/workbench_view.h"

namespace {

using namespace pushbench;
using namespace pushbench::render;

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
  v.notes.has_goal = true;
  v.notes.goal = s.scene.goal;
  v.notes.success_radius = 0.022;
  v.notes.has_circle = true;
  v.notes.circle_centre = v.object_marker.X_WM.p;
  v.notes.circle_radius = 0.2;
  v.notes.job = "learned";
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
BENCHMARK(BM_WorkbenchFrame)->Arg(0)->Arg(1)->ArgName("egl")->Unit(benchmark::kMillisecond)->UseRealTime();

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
  const std::string path = (std::filesystem::temp_directory_path() / (h264 ? "pb-bench.mp4" : "pb-bench.avi")).string();
  auto sink = make_video_sink(path, 30.0);
  state.SetLabel(h264 ? "H.264 mp4" : "MJPG avi");
  for (auto _ : state) sink->write(img);
  sink->finish();
  std::filesystem::remove(path);
  state.counters["fps"] = benchmark::Counter(state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_VideoEncode)->Arg(1)->Arg(0)->ArgName("h264")->Unit(benchmark::kMillisecond)->UseRealTime();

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
  for (auto _ : state) benchmark::DoNotOptimize(encode_png(r.draw(figure_strategy(samples, s.object, st)), st.dpi));
}
BENCHMARK(BM_FigureStrategy)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

namespace {
// What a frame costs before anything is drawn (clear, read-back, flip): the floor under every frame.
void BM_EmptyFrame(benchmark::State& state) {
  pushbench::render::Rasterizer r(pushbench::render::GlBackend::kOsMesa);
  pushbench::render::Canvas c;
  c.width = 1280;
  c.height = 720;
  pushbench::render::Image frame;
  for (auto _ : state) {
    r.draw(c, frame);
    benchmark::DoNotOptimize(frame.rgba.data());
  }
}
BENCHMARK(BM_EmptyFrame)->Unit(benchmark::kMillisecond)->UseRealTime();
}  // namespace
