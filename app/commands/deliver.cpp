// pushbench deliver: push the object to a goal with a learned strategy or the dipole field.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <iostream>
#include <memory>

#include "app/cli.h"
#include "app/jobs.h"
#include "app/render_flags.h"
#include "engine/api/params.h"
#include "engine/control/scenario.h"
#include "engine/deliver/dipole.h"
#include "engine/deliver/planned.h"
#include "engine/experiment/results.h"
#include "engine/strategy/strategy.h"

namespace pushbench::app {

namespace {
struct DeliverOptions {
  std::string scene = "default";
  std::string object;
  std::string strategy;
  std::string goal;
  bool goal_given = false;  // --goal "" is an error, not the default goal
  std::string method = "auto";
  std::string start;
  uint64_t seed = 1;
  DeliveryOptions delivery;       // --k, --kw, --offset, --time-limit
  bool time_limit_given = false;  // among obstacles the default follows the way
  bool json = false;
  std::string tracker = "truth";
  std::string camera_video, track_log;
  std::string perturb;  // the simulated object changed after learning
  HardwareFlags hardware;
  RenderFlags render;
  ToleranceFlags tolerance;
};

/// The strategy `deliver` runs with: none for the dipole, else --strategy's samples (a
/// strategy collected for another object is warned about, not refused).
PushStrategy strategy_for(const DeliverOptions& o, const std::string& object) {
  PushStrategy strategy;
  if (o.method == "dipole") return strategy;
  if (o.strategy.empty()) throw InputError("--strategy: required with --method " + o.method);
  std::string warning;
  strategy = load_strategy(o.strategy, &warning);
  if (!warning.empty()) spdlog::warn("{}", warning);
  if (strategy.samples.empty()) throw InputError(o.strategy + ": strategy has no samples");
  if (strategy.meta.count("object") && strategy.meta["object"] != object)
    spdlog::warn("strategy was collected for '{}', delivering '{}'", strategy.meta["object"],
                 object);
  return strategy;
}

/// The result as text: the outcome, the run's figures, and the way, heading and coverage
/// where they apply.
void print_result(const DeliveryResult& r, const std::string& method, const Setup& setup,
                  const GoalArg& goal_arg, const GoalTolerance& tolerance) {
  const Vec2 goal = goal_arg.p;
  std::printf("%s: %s delivered '%s' to (%.3f, %.3f): %s\n", r.success() ? "SUCCESS" : "FAILED",
              method.c_str(), setup.object.name.c_str(), goal.x, goal.y, outcome_name(r.outcome));
  std::printf(
      "time %.1f s, %d pushes, %d re-positionings, final error %.1f mm, paths robot %.2f m "
      "object %.2f m\n",
      r.time, r.pushes, r.repositions, r.final_error * 1000, r.robot_path, r.object_path);
  if (!setup.scene.obstacles.empty())
    std::printf("time limit %.0f s, the way from the start %.2f m\n", r.time_limit, r.way_length);
  if (goal_arg.heading)
    std::printf("goal heading %.1f deg, final heading error %.1f deg, %d turning pushes\n",
                rad2deg(*goal_arg.heading), rad2deg(r.final_heading_error), r.turns);
  if (r.coverage >= 0.0) {
    std::printf("coverage %.3f at the end, %.3f at best", r.coverage, r.best_coverage);
    if (tolerance.coverage) std::printf(" (asked %.3f)", *tolerance.coverage);
    std::printf("\n");
  }
}

int run_deliver(const DeliverOptions& options) {
  DeliverOptions o = options;
  if (o.method != "auto" && o.method != "learned" && o.method != "planned" && o.method != "dipole")
    throw InputError("--method: must be 'auto', 'learned', 'planned' or 'dipole', got '" +
                     o.method + "'");
  if (const std::string p = options_problem(o.delivery, "--"); !p.empty()) throw InputError(p);
  check_tracker(o.tracker);
  check_hardware(o.hardware, o.tracker);
  if (o.hardware.real() && !o.start.empty())
    throw InputError("--start: with --robot the robot and the object start where they are");
  if (o.hardware.real() && !o.perturb.empty())
    throw InputError("--perturb: changes the simulated object; with --robot the object is real");
  Setup setup = load_setup(o.scene, o.object);
  apply_perturbation(setup.object, o.perturb, o.seed);
  const StartPose& start = setup.scene.start_named(o.start);
  const GoalArg goal_arg =
      o.goal_given ? parse_goal(o.goal, "--goal") : GoalArg{setup.scene.goal, std::nullopt};
  const Vec2 goal = goal_arg.p;
  const GoalTolerance tolerance = parse_tolerance(o.tolerance, goal_arg.heading.has_value());
  if (goal_arg.heading && o.method == "dipole")
    throw InputError(
        "--goal: a heading needs a learned method; the dipole field delivers a "
        "position only");
  PushStrategy strategy = strategy_for(o, setup.object.name);
  // Open the outputs before the run: a bad path or codec fails now, not after minutes.
  render::FrameRecorder recorder(recorder_options(o.render));
  spdlog::info("seed {}", o.seed);
  DeliveryJob job;
  job.method = o.method;
  job.samples = std::move(strategy.samples);
  job.options = o.delivery;
  if (o.time_limit_given) job.time_limit = o.delivery.time_limit;
  job.tracker = o.tracker;
  job.camera_video = o.camera_video;
  job.track_log = o.track_log;
  job.hardware = o.hardware;
  job.goal_heading = goal_arg.heading;
  job.tolerance = tolerance;
  // The goal is asked of the one rule as serve asks it: refused, the run ends with exit 2 and
  // the rule's words before anything moves.
  const DeliveryResult r = run_delivery(setup, start, goal, o.seed, job, &recorder);
  const std::string method = o.method != "auto"              ? o.method
                             : setup.scene.obstacles.empty() ? "learned"
                                                             : "planned";
  for (const std::string& line : recorder.report()) spdlog::info("{}", line);
  if (o.json) {
    nlohmann::json j = delivery_json(r, goal_arg.heading, !setup.scene.obstacles.empty());
    j.update({{"method", method},
              {"object", setup.object.name},
              {"goal", {goal.x, goal.y}},
              {"seed", o.seed}});
    std::cout << j.dump(2) << "\n";
  } else {
    print_result(r, method, setup, goal_arg, tolerance);
  }
  return r.success() ? kOk : kJobFailed;
}
}  // namespace

void register_deliver(CLI::App& app, Action& action) {
  auto o = std::make_shared<DeliverOptions>();
  CLI::App* c = app.add_subcommand("deliver",
                                   "Deliver the object to a goal with a learned strategy "
                                   "(paper Algorithm 2) or the dipole-field baseline.");
  add_scene_option(c, o->scene);
  add_object_option(c, o->object, true);
  c->add_option("--strategy", o->strategy,
                "Strategy CSV (from collect); required but for --method dipole");
  c->add_option("--goal", o->goal,
                "Goal x,y in the table frame (m), or x,y,theta with the object's heading there "
                "(degrees, the marker frame's x axis from the table's); default: the scene's goal")
      ->each([o](const std::string&) { o->goal_given = true; });
  add_tolerance_options(c, o->tolerance);
  c->add_option("--method", o->method,
                "auto (planned among obstacles, else learned) | learned (straight to the goal) | "
                "planned (learned along the planner's way) | dipole")
      ->capture_default_str();
  add_start_option(c, o->start, "Named start pose of the scene (e.g. A..F in fig10)");
  add_seed_option(c, o->seed, "Random seed");
  add_perturb_option(
      c, o->perturb,
      "Change the simulated object after learning, e.g. ground=0.7,contact=2,com=0.02 "
      "(friction factors; centre of mass moved, m, towards a direction drawn from "
      "the seed or com=0.02@90 in degrees)");
  add_regression_options(c, o->delivery.k, o->delivery.kw, o->delivery.offset);
  c->add_option("--time-limit", o->delivery.time_limit,
                "Fail after this much simulated time (s); default 480, among obstacles 480 per "
                "0.8 m of the planned way from the start (at least 480)")
      ->each([o](const std::string&) { o->time_limit_given = true; });
  add_json_flag(c, o->json);
  c->add_option("--tracker", o->tracker,
                "truth | camera (AprilTag on simulated ceiling-camera frames)")
      ->capture_default_str();
  add_hardware_options(c, o->hardware);
  c->add_option("--camera-video", o->camera_video,
                "With --tracker camera: record the camera's frames (.mp4/.avi)");
  c->add_option("--track-log", o->track_log,
                "With --tracker camera: CSV of the tracked poses per frame");
  add_render_flags(c, o->render);
  c->callback([o, &action] { action = [o] { return run_deliver(*o); }; });
}

}  // namespace pushbench::app
