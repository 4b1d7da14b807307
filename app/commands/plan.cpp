// pushbench plan: the one rule's answer for a goal from a start (or any pose), and the way among
// the scene's obstacles it is admitted with, printed as text or JSON.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

#include "app/cli.h"
#include "engine/control/scenario.h"
#include "engine/deliver/admission.h"
#include "engine/plan/planner.h"

namespace pushbench::app {

namespace {
struct PlanOptions {
  std::string scene = "corridor";
  std::string object;
  std::string start;  // named start of the scene
  std::string from;   // x,y,theta_deg instead of a start
  std::string goal;   // x,y or x,y,theta_deg; default the scene's
  // The planner's own settings; none given, the way is the one rule's (admit).
  std::optional<double> clearance, ramp, weight, spin;  // m, m per m, 1, m
  std::optional<unsigned> iterations;
  uint64_t seed = 1;
  bool json = false;
  bool expert() const { return clearance || ramp || weight || spin || iterations; }
};

Pose2 parse_pose(const std::string& text) {
  double x = 0, y = 0, th = 0;
  char extra = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf%c", &x, &y, &th, &extra) != 3 || !std::isfinite(x) ||
      !std::isfinite(y) || !std::isfinite(th))
    throw InputError("--from: expected x,y,theta_deg (m, m, degrees), got '" + text + "'");
  return {{x, y}, wrap_angle(deg2rad(th))};
}

void check_ranges(const PlanOptions& o) {
  if (o.clearance && !(*o.clearance >= 0.0 && *o.clearance <= 0.5))
    throw InputError("--clearance: must be in [0, 0.5] m");
  if (o.ramp && !(*o.ramp >= 0.0 && *o.ramp <= 100.0))
    throw InputError("--ramp: must be in [0, 100]");
  if (o.weight && !(*o.weight >= 0.0 && *o.weight <= 100.0))
    throw InputError("--clearance-weight: must be in [0, 100]");
  if (o.spin && !(*o.spin >= 0.0 && *o.spin <= 0.5))
    throw InputError("--spin-clearance: must be in [0, 0.5] m");
  if (o.iterations && (*o.iterations < 1 || *o.iterations > 10000000))
    throw InputError("--iterations: must be in [1, 10000000]");
  if (!o.from.empty() && !o.start.empty()) throw InputError("--from and --start: give one");
}

/// The planner's answer with the settings the flags change from the rule's request.
Admission expert_plan(const Setup& setup, const PlanOptions& o, const Pose2& from,
                      const GoalArg& goal) {
  PlanRequest r = way_request(setup.scene.table_size, setup.scene.obstacles,
                              setup.object.marker_footprint(), from, goal.p, goal.heading);
  if (o.clearance) r.clearance = *o.clearance;
  if (o.ramp) r.start_ramp = *o.ramp;
  if (o.weight) r.clearance_weight = *o.weight;
  if (o.spin) r.spin_clearance = *o.spin;
  r.iterations = o.iterations.value_or(kAdmitIterations);
  r.seed = static_cast<uint32_t>(o.seed);
  Admission a;
  a.way = plan_object_path(r);
  if (!a.way.found()) {
    a.verdict = Admission::Verdict::kNoWay;
    a.why = a.way.why;
  }
  return a;
}

int run_plan(const PlanOptions& o) {
  check_ranges(o);
  const Setup setup = load_setup(o.scene, o.object);
  // A named start gives the object's body pose; the planner plans for the marker frame.
  const Pose2 from = o.from.empty() ? setup.scene.start_named(o.start).object * setup.object.X_BO()
                                    : parse_pose(o.from);
  const GoalArg goal =
      o.goal.empty() ? GoalArg{setup.scene.goal, std::nullopt} : parse_goal(o.goal, "--goal");
  if (!setup.scene.on_table(from.p)) throw InputError("--from: lies outside the table");
  if (!setup.scene.on_table(goal.p)) throw InputError("--goal: lies outside the table");
  const auto t0 = std::chrono::steady_clock::now();
  Admission a;
  if (o.expert()) {
    a = expert_plan(setup, o, from, goal);
  } else {
    Goal g;
    g.position = goal.p;
    g.heading = goal.heading;
    a = admit(setup.scene, setup.object, from, g,
              {kAdmitIterations, static_cast<uint32_t>(o.seed)});
  }
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const PlanResult& p = a.way;
  if (o.json) {
    nlohmann::json path = nlohmann::json::array();
    for (const Pose2& X : p.path) path.push_back(pose_json(X));
    std::cout << nlohmann::json{{"scene", setup.scene.name},
                                {"object", setup.object.name},
                                {"rule", o.expert() ? "the flags' planner" : "admit"},
                                {"admitted", a.admitted()},
                                {"verdict", verdict_name(a.verdict)},
                                {"why", a.why},
                                {"status", plan_status_name(p.status)},
                                {"length", p.length},
                                {"min_clearance", p.found() ? p.min_clearance : 0.0},
                                {"mean_clearance", p.mean_clearance},
                                {"resolution", p.resolution},
                                {"ms", ms},
                                {"path", path}}
                     .dump(2)
              << "\n";
  } else if (o.expert() && !p.found()) {
    std::printf("%s: %s (%.1f ms)\n", plan_status_name(p.status), p.why.c_str(), ms);
  } else if (!a.admitted()) {
    std::printf("refused (%s): %s (%.1f ms)\n", verdict_name(a.verdict), a.why.c_str(), ms);
  } else if (!p.found()) {
    std::printf("admitted: no obstacles, the delivery goes straight to the goal (%.1f ms)\n", ms);
  } else {
    std::printf(
        "%s: %zu poses, %.3f m, clearance least %.3f m mean %.3f m, check step %.4f m, %.1f ms\n",
        o.expert() ? "found" : "admitted", p.path.size(), p.length, p.min_clearance,
        p.mean_clearance, p.resolution, ms);
    for (const Pose2& X : p.path) std::printf("  %.3f %.3f %.1f\n", X.p.x, X.p.y, rad2deg(X.theta));
  }
  return a.admitted() ? kOk : kJobFailed;
}
}  // namespace

void register_plan(CLI::App& app, Action& action) {
  auto o = std::make_shared<PlanOptions>();
  CLI::App* c = app.add_subcommand(
      "plan",
      "Ask the one rule whether the object can be delivered to the goal from a start (or any "
      "pose) and print the way among the scene's obstacles (OMPL) it is admitted with, as "
      "deliver and serve ask it; exit 1, with the reason, when the goal is refused. Any of the "
      "planner's flags plans with them instead.");
  add_scene_option(c, o->scene);
  add_object_option(c, o->object, true);
  add_start_option(c, o->start, "Named start of the scene (default: the scene's start)");
  c->add_option("--from", o->from, "The object's marker pose instead: x,y,theta_deg (m, m, deg)");
  c->add_option("--goal", o->goal,
                "Goal x,y (m), or x,y,theta_deg with the object's heading there; default: the "
                "scene's goal");
  c->add_option("--clearance", o->clearance,
                "Instead of the rule's: least footprint-obstacle distance (m; the rule's 0.12, "
                "0.02 at a goal that has no more)");
  c->add_option("--ramp", o->ramp,
                "Instead of the rule's 0.5: a start nearer than the clearance may leave, m of "
                "clearance per m travelled (0: the start must have it all)");
  c->add_option("--spin-clearance", o->spin,
                "Also keep the object's bounding circle about its marker this far from obstacles "
                "(and the edge clearance from the table's edge), so that it may turn anywhere on "
                "the way (m; a planned delivery asks 0.06 first, then 0.01, then 0)");
  c->add_option("--clearance-weight", o->weight,
                "Instead of the rule's 2: extra cost per metre of path near an obstacle (0: the "
                "path's length alone)");
  c->add_option("--iterations", o->iterations,
                "Planner iterations before no_path (the rule's 100000)");
  add_seed_option(c, o->seed, "The planner's random seed");
  add_json_flag(c, o->json);
  c->callback([o, &action] { action = [o] { return run_plan(*o); }; });
}

}  // namespace pushbench::app
