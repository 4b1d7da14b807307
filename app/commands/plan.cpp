// pushbench plan: the object's planned way among the scene's obstacles, as the planned delivery
// would plan it from a start (or any pose), printed as text or JSON.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

#include "app/cli.h"
#include "engine/control/scenario.h"
#include "engine/deliver/planned.h"
#include "engine/plan/planner.h"

namespace pushbench::app {

namespace {
struct PlanOptions {
  std::string scene = "corridor";
  std::string object;
  std::string start;  // named start of the scene
  std::string from;   // x,y,theta_deg instead of a start
  std::string goal;   // x,y; default the scene's
  double clearance = 0.12;
  double ramp = 0.5;
  double weight = PlanRequest{}.clearance_weight;
  double spin = 0.0;  // m
  unsigned iterations = 20000;
  uint64_t seed = 1;
  bool json = false;
};

Pose2 parse_pose(const std::string& text) {
  double x = 0, y = 0, th = 0;
  char extra = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf%c", &x, &y, &th, &extra) != 3 || !std::isfinite(x) ||
      !std::isfinite(y) || !std::isfinite(th))
    throw InputError("--from: expected x,y,theta_deg (m, m, degrees), got '" + text + "'");
  return {{x, y}, wrap_angle(deg2rad(th))};
}

int run_plan(const PlanOptions& o) {
  if (!(o.clearance >= 0.0 && o.clearance <= 0.5))
    throw InputError("--clearance: must be in [0, 0.5] m");
  if (!(o.ramp >= 0.0 && o.ramp <= 100.0)) throw InputError("--ramp: must be in [0, 100]");
  if (!(o.weight >= 0.0 && o.weight <= 100.0))
    throw InputError("--clearance-weight: must be in [0, 100]");
  if (!(o.spin >= 0.0 && o.spin <= 0.5))
    throw InputError("--spin-clearance: must be in [0, 0.5] m");
  if (o.iterations < 1 || o.iterations > 10000000)
    throw InputError("--iterations: must be in [1, 10000000]");
  if (!o.from.empty() && !o.start.empty()) throw InputError("--from and --start: give one");
  const Setup setup = load_setup(o.scene, o.object);
  PlanRequest r;
  // A named start gives the object's body pose; the planner plans for the marker frame.
  r.start = o.from.empty() ? setup.scene.start_named(o.start).object * setup.object.X_BO()
                           : parse_pose(o.from);
  r.goal = o.goal.empty() ? setup.scene.goal : parse_vec2(o.goal, "--goal");
  if (!setup.scene.on_table(r.start.p)) throw InputError("--from: lies outside the table");
  if (!setup.scene.on_table(r.goal)) throw InputError("--goal: lies outside the table");
  r.footprint = setup.object.marker_footprint();
  r.clearance = o.clearance;
  r.start_ramp = o.ramp;
  r.clearance_weight = o.weight;
  r.spin_clearance = o.spin;
  r.table_size = setup.scene.table_size;
  r.obstacles = setup.scene.obstacles;
  r.iterations = o.iterations;
  r.seed = static_cast<uint32_t>(o.seed);
  const auto t0 = std::chrono::steady_clock::now();
  const PlanResult p = plan_object_path(r);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (o.json) {
    nlohmann::json path = nlohmann::json::array();
    for (const Pose2& X : p.path) path.push_back(pose_json(X));
    std::cout << nlohmann::json{{"scene", setup.scene.name},
                                {"object", setup.object.name},
                                {"status", plan_status_name(p.status)},
                                {"why", p.why},
                                {"length", p.length},
                                {"min_clearance", p.found() ? p.min_clearance : 0.0},
                                {"mean_clearance", p.mean_clearance},
                                {"resolution", p.resolution},
                                {"ms", ms},
                                {"path", path}}
                     .dump(2)
              << "\n";
  } else if (p.found()) {
    std::printf(
        "found: %zu poses, %.3f m, clearance least %.3f m mean %.3f m, check step %.4f m, %.1f "
        "ms\n",
        p.path.size(), p.length, p.min_clearance, p.mean_clearance, p.resolution, ms);
    for (const Pose2& X : p.path) std::printf("  %.3f %.3f %.1f\n", X.p.x, X.p.y, rad2deg(X.theta));
  } else {
    std::printf("%s: %s (%.1f ms)\n", plan_status_name(p.status), p.why.c_str(), ms);
  }
  return p.found() ? kOk : kJobFailed;
}
}  // namespace

void register_plan(CLI::App& app, Action& action) {
  auto o = std::make_shared<PlanOptions>();
  CLI::App* c = app.add_subcommand(
      "plan",
      "Plan the object's way to the goal among the scene's obstacles (OMPL), as the "
      "planned delivery does; exit 1 when there is none.");
  add_scene_option(c, o->scene);
  add_object_option(c, o->object, true);
  add_start_option(c, o->start, "Named start of the scene (default: the scene's start)");
  c->add_option("--from", o->from, "The object's marker pose instead: x,y,theta_deg (m, m, deg)");
  c->add_option("--goal", o->goal, "Goal x,y (m); default: the scene's goal");
  c->add_option("--clearance", o->clearance, "Least footprint-obstacle distance (m)")
      ->capture_default_str();
  c->add_option("--ramp", o->ramp,
                "A start nearer than the clearance may leave: m of clearance per m travelled "
                "(0: the start must have it all)")
      ->capture_default_str();
  c->add_option("--spin-clearance", o->spin,
                "Also keep the object's bounding circle about its marker this far from obstacles "
                "(and the edge clearance from the table's edge), so that it may turn anywhere on "
                "the way (m; a planned delivery asks 0.06 first, then 0.01, then 0)")
      ->capture_default_str();
  c->add_option("--clearance-weight", o->weight,
                "Extra cost per metre of path near an obstacle (0: the path's length alone)")
      ->capture_default_str();
  c->add_option("--iterations", o->iterations, "Planner iterations before no_path")
      ->capture_default_str();
  add_seed_option(c, o->seed, "The planner's random seed");
  add_json_flag(c, o->json);
  c->callback([o, &action] { action = [o] { return run_plan(*o); }; });
}

}  // namespace pushbench::app
