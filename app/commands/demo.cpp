// pushbench demo: the main job. Collects (or reuses) a strategy for the default object, delivers
// it to three goals with the learned method and with the dipole field, and writes the strategy
// figure, a trajectories figure, one video and a Markdown summary.
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "app/cli.h"
#include "app/jobs.h"
#include "app/render_flags.h"
#include "engine/core/atomic_file.h"
#include "engine/experiment/provision.h"
#include "media/image_io.h"
#include "render/figures/figures.h"
#include "render/gl/raster.h"

namespace fs = std::filesystem;

namespace pushbench::app {

namespace {

struct DemoOptions {
  std::string scene = "fig10";
  std::string object = "L-shape";
  std::string out = "out";
  std::string strategies = "out/strategies";
  uint64_t seed = 1;
  int samples = 400;
  RenderFlags render;
};

/// Fig. 7 (the strategy) and Fig. 8 (the deliveries' paths) as PNG in --out; what was written.
std::vector<std::string> write_figures(const DemoOptions& o, const Setup& setup,
                                       const std::vector<PushSample>& samples,
                                       const std::vector<render::TrajectoryPanel>& panels,
                                       render::Rasterizer& raster) {
  std::vector<std::string> wrote;
  const render::FigureStyle fig{6.0, 5.0, 150.0};
  const std::string fig_strategy = (fs::path(o.out) / "demo-strategy.png").string();
  media::write_png(fig_strategy, raster.draw(render::figure_strategy(samples, setup.object, fig)),
                   fig.dpi);
  wrote.push_back(fig_strategy + "  (Fig. 7: the strategy)");
  const render::FigureStyle fig8{9.0, 6.0, 150.0};
  const std::string fig_traj = (fs::path(o.out) / "demo-trajectories.png").string();
  media::write_png(fig_traj,
                   raster.draw(render::figure_trajectories(panels, setup.scene.table_size,
                                                           setup.scene.obstacles, 0.022, fig8)),
                   fig8.dpi);
  wrote.push_back(fig_traj + "  (Fig. 8: robot and object paths)");
  return wrote;
}

int run_demo(const DemoOptions& o) {
  const auto wall0 = std::chrono::steady_clock::now();
  const Setup setup = load_setup(o.scene, o.object);
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (!fs::is_directory(o.out)) throw InputError("--out: cannot create directory '" + o.out + "'");
  fs::create_directories(o.strategies, ec);
  const std::string video = (fs::path(o.out) / "demo.mp4").string();
  // Opened first: an unwritable output or a missing codec fails before minutes of work.
  render::FrameRecorder recorder(recorder_options(o.render, video, o.render.frames));
  render::Rasterizer raster(backend_of(o.render.gl));
  spdlog::info("seed {}", o.seed);

  const std::string strategy_file =
      (fs::path(o.strategies) / (setup.object.name + ".csv")).string();
  DeliveryJob learned;
  learned.samples =
      load_or_collect(setup.scene, setup.object, strategy_file, true, o.samples, o.seed);
  DeliveryJob dipole;
  dipole.method = "dipole";

  const StartPose& start = setup.scene.start;
  const std::vector<Vec2> goals{{0.40, 0.00}, {0.25, 0.35}, {0.20, -0.35}};
  std::vector<render::TrajectoryPanel> panels;
  std::string md =
      "# pushbench demo\n\nObject `" + setup.object.name + "` on scene `" + setup.scene.name +
      "`, strategy `" + strategy_file + "` (" + std::to_string(learned.samples.size()) +
      " samples), seed " + std::to_string(o.seed) +
      ".\n\n"
      "| method | goal (m) | result | time (s) | pushes | re-positionings | final error (mm) |\n"
      "|---|---|---|---|---|---|---|\n";
  int ok = 0;
  for (const DeliveryJob* job : {&learned, &dipole}) {
    for (size_t g = 0; g < goals.size(); ++g) {
      // The first learned delivery is the one filmed.
      render::FrameRecorder* rec = job == &learned && g == 0 ? &recorder : nullptr;
      const uint64_t seed = o.seed * 1000 + g;
      DeliveryResult r = run_delivery(setup, start, goals[g], seed, *job, rec);
      ok += r.success();
      const std::string name = job->method == "learned" ? "ours" : "dipole";
      std::printf(
          "%-7s goal (%.2f, %.2f): %-13s %6.1f s  %3d pushes  %2d re-positionings  error %5.1f "
          "mm\n",
          name.c_str(), goals[g].x, goals[g].y, outcome_name(r.outcome), r.time, r.pushes,
          r.repositions, r.final_error * 1000);
      char row[256];
      std::snprintf(row, sizeof row, "| %s | (%.2f, %.2f) | %s | %.1f | %d | %d | %.1f |\n",
                    name.c_str(), goals[g].x, goals[g].y, outcome_name(r.outcome), r.time, r.pushes,
                    r.repositions, r.final_error * 1000);
      md += row;
      char title[64];
      std::snprintf(title, sizeof title, "%s, goal (%.2f, %.2f)", name.c_str(), goals[g].x,
                    goals[g].y);
      panels.push_back(
          {title, r.robot_track, r.object_track, goals[g], r.success(), r.planned_path});
    }
  }
  std::vector<std::string> wrote = write_figures(o, setup, learned.samples, panels, raster);
  for (const std::string& line : recorder.report())
    wrote.push_back(line.rfind("wrote ", 0) == 0 ? line.substr(6) : line);
  const std::string summary = (fs::path(o.out) / "demo.md").string();
  md += "\nFiles: `demo-strategy.png`, `demo-trajectories.png`, `" +
        fs::path(recorder.report().back().substr(6)).filename().string() +
        "` (the first learned delivery).\n";
  write_file_atomically(summary, md);
  wrote.push_back(summary + "  (summary)");
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  std::printf("\n%d of %zu deliveries succeeded; %.0f s wall. Wrote:\n", ok, 2 * goals.size(),
              wall);
  for (const auto& w : wrote) std::printf("  %s\n", w.c_str());
  return kOk;
}

}  // namespace

void register_demo(CLI::App& app, Action& action) {
  auto o = std::make_shared<DemoOptions>();
  o->render.speed = 8.0;
  CLI::App* c =
      app.add_subcommand("demo",
                         "The main job: learn (or reuse) a strategy, deliver to three goals with "
                         "ours and the dipole, write figures, a video and a summary.");
  add_scene_option(c, o->scene);
  add_object_option(c, o->object, false);
  c->add_option("--out", o->out, "Output directory")->capture_default_str();
  c->add_option("--strategies", o->strategies, "Where the strategy is reused from or saved")
      ->capture_default_str();
  add_seed_option(c, o->seed, "Random seed");
  c->add_option("--samples", o->samples, "Initial samples when the strategy must be collected")
      ->capture_default_str();
  c->add_option("--speed", o->render.speed, "Video time-lapse: simulated s per video s")
      ->capture_default_str();
  c->add_option("--codec", o->render.codec, "Video fourcc instead of H.264");
  c->add_option("--gl", o->render.gl, "Off-screen GL backend: osmesa | egl");
  c->callback([o, &action] { action = [o] { return run_demo(*o); }; });
}

}  // namespace pushbench::app
