// pushbench fidelity: the canonical pushes in pushbench's physics against the
// quasi-static oracle computed from each object's pressure distribution.
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "app/cli.h"
#include "engine/core/atomic_file.h"
#include "engine/fidelity/check.h"
#include "engine/fidelity/paths.h"
#include "engine/scene/assets.h"

namespace pushbench::app {

namespace {
struct FidelityOptions {
  std::vector<std::string> objects = {"box", "disk", "L-shape", "scissors"};
  std::string scene = "default";
  std::string out;
  bool json = false;
  FidelityPushes pushes;
  double rate = 0.0;            // physics steps per s; 0: the scene's
  std::string paths;            // write each push's path over path_distance here
  double path_distance = 0.05;  // m
};

std::string f(const char* format, double v) {
  char b[64];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

void check_options(const FidelityOptions& o) {
  const FidelityPushes& p = o.pushes;
  if (!(p.speed > 0.0 && p.speed <= 0.2)) throw InputError("--speed: must be in (0, 0.2] m/s");
  if (!(p.distance >= 0.002 && p.distance <= 0.1))
    throw InputError("--distance: must be in [0.002, 0.1] m");
  if (!(p.cone_distance >= 0.005 && p.cone_distance <= 0.1))
    throw InputError("--cone-distance: must be in [0.005, 0.1] m");
  if (!(o.path_distance >= 0.005 && o.path_distance <= 0.3))
    throw InputError("--path-distance: must be in [0.005, 0.3] m");
}

/// The scene, at --rate when given: the same rule as a scene file's physics.time_step, whole
/// steps per camera frame.
SceneDef scene_at_rate(const FidelityOptions& o) {
  SceneDef scene = load_scene(resolve_asset(o.scene, "scenes"));
  if (o.rate == 0.0) return scene;
  const double per_frame = o.rate / scene.camera.fps;
  if (!(o.rate >= 10.0 && o.rate <= 10000.0) || std::abs(per_frame - std::round(per_frame)) > 1e-9)
    throw InputError(
        "--rate: must be in [10, 10000] Hz and a whole multiple of the scene's camera rate (" +
        f("%g", scene.camera.fps) + " Hz)");
  scene.time_step = 1.0 / o.rate;
  return scene;
}

double sim_per_wall(const FidelityCheck& c) {
  return c.wall_time > 0 ? c.sim_time / c.wall_time : 0.0;
}

std::string markdown(const FidelityCheck& c, double rate) {
  std::string md =
      "| push | oracle | rotation, oracle (rad/m) | rotation, pushbench (rad/m) | error | slip, "
      "pushbench | agrees | drift after stop (mm) |\n|---|---|---|---|---|---|---|---|\n";
  for (const PushCheck& p : c.pushes)
    md +=
        "| " + p.push.name + " | " + (p.oracle.sticking ? "sticks" : "slides") + " | " +
        f("%+.3f", p.oracle.rotation_per_metre) + " | " + f("%+.3f", p.run.rotation_per_metre) +
        " | " +
        (p.error.absolute ? f("%.3f rad/m", p.error.value) : f("%.1f %%", 100.0 * p.error.value)) +
        " | " + f("%+.2f", p.run.slip) + " | " +
        (p.sticking == p.oracle.sticking ? "yes" : "**no**") + " | " +
        f("%.2f", 1000.0 * p.run.drift) + " |\n";
  md +=
      "\n| face push | motion cone, oracle (deg) | sliding starts, pushbench (deg) | "
      "difference (deg) |\n|---|---|---|---|\n";
  for (const ConeCheck& k : c.cones)
    md += "| box y=" + f("%+.0f cm", 100 * k.offset) + ", towards +y | " + f("%.1f", k.oracle_deg) +
          " | " + f("%.1f", k.pushbench_deg) + " | " + f("%+.1f", k.difference) + " |\n";
  char b[512];
  std::snprintf(b, sizeof b,
                "\nSticking pushes within 5 %% of the oracle's rotation (0.05 rad/m where it is "
                "under 0.1): %d of %d; sticking or sliding as the oracle says: %d of %zu; largest "
                "drift after the pusher stopped %.2f mm; largest motion-cone difference %.1f deg; "
                "pushbench ran %.0f simulated s per wall s at %.0f steps per s.\n",
                c.within, c.sticking, c.agree, c.pushes.size(), 1000.0 * c.worst_drift,
                c.worst_cone, sim_per_wall(c), rate);
  return md + b;
}

nlohmann::json json_of(const FidelityCheck& c, double rate) {
  nlohmann::json rows = nlohmann::json::array(), cones = nlohmann::json::array();
  for (const PushCheck& p : c.pushes)
    rows.push_back({{"push", p.push.name},
                    {"object", p.push.object},
                    {"oracle_sticking", p.oracle.sticking},
                    {"oracle_rotation_per_metre", p.oracle.rotation_per_metre},
                    {"rotation_per_metre", p.run.rotation_per_metre},
                    {"slip", p.run.slip},
                    {"sticking", p.sticking},
                    {"drift", p.run.drift},
                    {"sim_time", p.run.sim_time},
                    {"wall_time", p.run.wall_time}});
  for (const ConeCheck& k : c.cones)
    cones.push_back(
        {{"offset", k.offset}, {"oracle_deg", k.oracle_deg}, {"pushbench_deg", k.pushbench_deg}});
  return {{"pushes", rows},
          {"motion_cone", cones},
          {"sticking_within_5_percent", c.within},
          {"sticking", c.sticking},
          {"agree", c.agree},
          {"worst_drift", c.worst_drift},
          {"worst_cone_deg", c.worst_cone},
          {"sim_per_wall", sim_per_wall(c)},
          {"rate", rate}};
}

int run_fidelity(const FidelityOptions& o) {
  check_options(o);
  const SceneDef scene = scene_at_rate(o);
  std::vector<ObjectDef> objects;
  for (const auto& n : o.objects) objects.push_back(load_object(resolve_asset(n, "objects")));
  const FidelityCheck check = check_fidelity(scene, objects, o.pushes);
  const double rate = 1.0 / scene.time_step;
  const std::string md = markdown(check, rate);
  if (o.json)
    std::cout << json_of(check, rate).dump(2) << "\n";
  else
    std::printf("%s", md.c_str());
  if (!o.out.empty()) {
    write_file_atomically(o.out + ".md", md);
    std::fprintf(stderr, "wrote %s.md\n", o.out.c_str());
  }
  if (!o.paths.empty()) {
    // Longer pushes than the rates' (5 mm shows nothing in a figure), one path per push.
    const std::vector<PathRun> runs =
        pushbench_paths(scene, objects, canonical_pushes(objects, scene.robot.radius),
                        o.pushes.speed, o.path_distance);
    write_file_atomically(o.paths, push_paths_json(runs, o.path_distance));
    std::fprintf(stderr, "wrote %s (%zu paths; pushbench figure pushes --paths %s)\n",
                 o.paths.c_str(), runs.size(), o.paths.c_str());
  }
  return check.met() ? kOk : kJobFailed;
}
}  // namespace

void register_fidelity(CLI::App& app, Action& action) {
  auto o = std::make_shared<FidelityOptions>();
  CLI::App* c = app.add_subcommand(
      "fidelity",
      "The canonical pushes (box at five offsets and four angles, disk, L-shape and scissors "
      "from four sides) in pushbench's physics against the quasi-static oracle computed from "
      "each object's pressure distribution; exit 1 when a bound (5 % rotation on sticking "
      "pushes, 5 degrees of motion cone, 1 mm drift) is missed.");
  c->add_option("--objects", o->objects, "Objects (asset names)")
      ->delimiter(',')
      ->capture_default_str();
  add_scene_option(c, o->scene, "Scene (its robot)");
  c->add_option("--speed", o->pushes.speed, "Pusher speed (m/s)")->capture_default_str();
  c->add_option("--distance", o->pushes.distance,
                "Distance pushed after contact for the rotation rates (m)")
      ->capture_default_str();
  c->add_option("--cone-distance", o->pushes.cone_distance,
                "Distance pushed for finding where sliding starts (m)")
      ->capture_default_str();
  c->add_option("--rate", o->rate,
                "Physics steps per second instead of the scene's (a whole multiple of its camera "
                "rate), to find the lowest rate that keeps the bounds");
  c->add_option("--out", o->out, "Also write the table to PREFIX.md");
  c->add_option("--paths", o->paths,
                "Also push each object --path-distance and write the paths as JSON (for "
                "`pushbench figure pushes`)");
  c->add_option("--path-distance", o->path_distance, "Distance pushed for --paths (m)")
      ->capture_default_str();
  add_json_flag(c, o->json, "Print JSON instead of the table");
  c->callback([o, &action] { action = [o] { return run_fidelity(*o); }; });
}

}  // namespace pushbench::app
