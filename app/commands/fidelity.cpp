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
#include "engine/fidelity/paths.h"
#include "engine/fidelity/pushes.h"
#include "engine/scene/assets.h"

namespace pushbench::app {

namespace {
struct FidelityOptions {
  std::vector<std::string> objects = {"box", "disk", "L-shape", "scissors"};
  std::string scene = "default";
  std::string out;
  bool json = false;
  double speed = 0.05;  // m/s
  // The oracle's rotation is instantaneous: measured over 5 mm after contact, where the contact
  // has not yet moved along a curved outline (the disk 3 cm off: 2.5 % at 5 mm, 5.0 % at 1 cm,
  // 9.6 % at 2 cm). Sliding needs some travel to show: the cone is found over 2 cm.
  double distance = 0.005;      // m
  double cone_distance = 0.02;  // m
  double rate = 0.0;            // physics steps per s; 0: the scene's
  std::string paths;            // write each push's path over path_distance here
  double path_distance = 0.05;  // m
};

// A contact that slides by less than this share of the pusher's travel counts as stuck: a round
// pusher on a turning object rolls a little along the face (2 cm at 2 rad/m and 5 cm radius is
// about 2 mm, 0.1 of the travel).
constexpr double kStuck = 0.15;

std::string f(const char* format, double v) {
  char b[64];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

int run_fidelity(const FidelityOptions& o) {
  if (!(o.speed > 0.0 && o.speed <= 0.2)) throw InputError("--speed: must be in (0, 0.2] m/s");
  if (!(o.distance >= 0.002 && o.distance <= 0.1))
    throw InputError("--distance: must be in [0.002, 0.1] m");
  if (!(o.cone_distance >= 0.005 && o.cone_distance <= 0.1))
    throw InputError("--cone-distance: must be in [0.005, 0.1] m");
  if (!(o.path_distance >= 0.005 && o.path_distance <= 0.3))
    throw InputError("--path-distance: must be in [0.005, 0.3] m");
  SceneDef scene = load_scene(resolve_asset(o.scene, "scenes"));
  if (o.rate != 0.0) {
    // The same rule as a scene file's physics.time_step: whole steps per camera frame.
    const double per_frame = o.rate / scene.camera.fps;
    if (!(o.rate >= 10.0 && o.rate <= 10000.0) ||
        std::abs(per_frame - std::round(per_frame)) > 1e-9)
      throw InputError(
          "--rate: must be in [10, 10000] Hz and a whole multiple of the scene's camera "
          "rate (" +
          f("%g", scene.camera.fps) + " Hz)");
    scene.time_step = 1.0 / o.rate;
  }
  std::vector<ObjectDef> objects;
  for (const auto& n : o.objects) objects.push_back(load_object(resolve_asset(n, "objects")));
  const auto pushes = canonical_pushes(objects, scene.robot.radius);
  nlohmann::json rows = nlohmann::json::array();
  std::string md =
      "| push | oracle | rotation, oracle (rad/m) | rotation, pushbench (rad/m) | error | slip, "
      "pushbench | agrees | drift after stop (mm) |\n|---|---|---|---|---|---|---|---|\n";
  int sticking = 0, within = 0, agree = 0;
  double worst_drift = 0.0, sim = 0.0, wall = 0.0;
  for (const CanonicalPush& p : pushes) {
    const ObjectDef& obj = object_of(objects, p);
    const PointPush P = analytic_push(obj, p, scene.robot.radius);
    const PushMotion a = quasi_static_push(P, rotate(p.normal, p.angle) * o.speed);
    const PushRun r = simulate_push(scene, obj, p, o.speed, o.distance);
    const bool stuck = std::abs(r.slip) < kStuck;
    const double err = a.rotation_per_metre == 0.0
                           ? std::abs(r.rotation_per_metre)
                           : std::abs(r.rotation_per_metre / a.rotation_per_metre - 1.0);
    // On a sticking push with (near) no rotation, the error is absolute (rad/m), else relative.
    const bool small = std::abs(a.rotation_per_metre) < 0.1;
    const bool ok =
        small ? std::abs(r.rotation_per_metre - a.rotation_per_metre) < 0.05 : err <= 0.05;
    if (a.sticking) {
      ++sticking;
      within += ok;
    }
    agree += stuck == a.sticking;
    worst_drift = std::max(worst_drift, r.drift);
    sim += r.sim_time;
    wall += r.wall_time;
    md += "| " + p.name + " | " + (a.sticking ? "sticks" : "slides") + " | " +
          f("%+.3f", a.rotation_per_metre) + " | " + f("%+.3f", r.rotation_per_metre) + " | " +
          (small ? f("%.3f rad/m", std::abs(r.rotation_per_metre - a.rotation_per_metre))
                 : f("%.1f %%", 100.0 * err)) +
          " | " + f("%+.2f", r.slip) + " | " + (stuck == a.sticking ? "yes" : "**no**") + " | " +
          f("%.2f", 1000.0 * r.drift) + " |\n";
    rows.push_back({{"push", p.name},
                    {"object", p.object},
                    {"oracle_sticking", a.sticking},
                    {"oracle_rotation_per_metre", a.rotation_per_metre},
                    {"rotation_per_metre", r.rotation_per_metre},
                    {"slip", r.slip},
                    {"sticking", stuck},
                    {"drift", r.drift},
                    {"sim_time", r.sim_time},
                    {"wall_time", r.wall_time}});
  }
  // The boundary of the motion cone: the box pushed at its face's centre and 2 cm off, the
  // angle where pushbench's contact starts to slide (bisection) against the oracle's.
  md +=
      "\n| face push | motion cone, oracle (deg) | sliding starts, pushbench (deg) | "
      "difference (deg) |\n|---|---|---|---|\n";
  nlohmann::json cones = nlohmann::json::array();
  double worst_cone = 0.0;
  for (const ObjectDef& obj : objects) {
    if (obj.name != "box") continue;
    for (double y : {0.0, 0.02}) {
      double left = 1e9;
      for (Vec2 q : obj.outline) left = std::min(left, q.x);
      CanonicalPush p{"", obj.name, {left, y}, {1, 0}, 0.0};
      const MotionCone cone = motion_cone(analytic_push(obj, p, scene.robot.radius));
      double lo = 0.0, hi = deg2rad(70.0);
      for (int k = 0; k < 12; ++k) {
        p.angle = 0.5 * (lo + hi);
        (std::abs(simulate_push(scene, obj, p, o.speed, o.cone_distance).slip) < kStuck ? lo : hi) =
            p.angle;
      }
      const double found = 0.5 * (lo + hi);
      const double diff = rad2deg(found - cone.left_angle);
      worst_cone = std::max(worst_cone, std::abs(diff));
      md += "| box y=" + f("%+.0f cm", 100 * y) + ", towards +y | " +
            f("%.1f", rad2deg(cone.left_angle)) + " | " + f("%.1f", rad2deg(found)) + " | " +
            f("%+.1f", diff) + " |\n";
      cones.push_back({{"offset", y},
                       {"oracle_deg", rad2deg(cone.left_angle)},
                       {"pushbench_deg", rad2deg(found)}});
    }
  }
  char b[512];
  std::snprintf(b, sizeof b,
                "\nSticking pushes within 5 %% of the oracle's rotation (0.05 rad/m where it is "
                "under 0.1): %d of %d; sticking or sliding as the oracle says: %d of %zu; largest "
                "drift after the pusher stopped %.2f mm; largest motion-cone difference %.1f deg; "
                "pushbench ran %.0f simulated s per wall s at %.0f steps per s.\n",
                within, sticking, agree, pushes.size(), 1000.0 * worst_drift, worst_cone,
                wall > 0 ? sim / wall : 0.0, 1.0 / scene.time_step);
  md += b;
  if (o.json) {
    std::cout << nlohmann::json{{"pushes", rows},
                                {"motion_cone", cones},
                                {"sticking_within_5_percent", within},
                                {"sticking", sticking},
                                {"agree", agree},
                                {"worst_drift", worst_drift},
                                {"worst_cone_deg", worst_cone},
                                {"sim_per_wall", wall > 0 ? sim / wall : 0.0},
                                {"rate", 1.0 / scene.time_step}}
                     .dump(2)
              << "\n";
  } else {
    std::printf("%s", md.c_str());
  }
  if (!o.out.empty()) {
    write_file_atomically(o.out + ".md", md);
    std::fprintf(stderr, "wrote %s.md\n", o.out.c_str());
  }
  if (!o.paths.empty()) {
    // Longer pushes than the rates' (5 mm shows nothing in a figure), one path per push.
    const std::vector<PathRun> runs =
        pushbench_paths(scene, objects, pushes, o.speed, o.path_distance);
    write_file_atomically(o.paths, push_paths_json(runs, o.path_distance));
    std::fprintf(stderr, "wrote %s (%zu paths; pushbench figure pushes --paths %s)\n",
                 o.paths.c_str(), runs.size(), o.paths.c_str());
  }
  const bool met = within == sticking && worst_drift < 0.001 && worst_cone <= 5.0;
  return met ? kOk : kJobFailed;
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
  c->add_option("--speed", o->speed, "Pusher speed (m/s)")->capture_default_str();
  c->add_option("--distance", o->distance,
                "Distance pushed after contact for the rotation rates (m)")
      ->capture_default_str();
  c->add_option("--cone-distance", o->cone_distance,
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
