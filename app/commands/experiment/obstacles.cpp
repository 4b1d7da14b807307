// pushbench experiment obstacles: scenes x objects x starts x trials among obstacles, planned
// vs learned straight to the goal vs dipole; the planner's wall time printed beside the results.
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <mutex>

#include "app/commands/experiment/common.h"
#include "engine/api/params.h"
#include "engine/core/stats.h"
#include "engine/deliver/planned.h"
#include "engine/experiment/sweep.h"
#include "engine/plan/planner.h"
#include "engine/scene/assets.h"

namespace pushbench::app {

namespace {
/// --goals random:N -> N; "" -> 0. Throws InputError naming the flag.
int parse_goals(const std::string& text, bool trials_given) {
  if (text.empty()) return 0;
  int n = 0;
  char extra = 0;
  if (std::sscanf(text.c_str(), "random:%d%c", &n, &extra) != 1 || n < 1 || n > 1000)
    throw InputError("--goals: expected random:N with N in [1, 1000], got '" + text + "'");
  if (trials_given)
    throw InputError(
        "--goals: random:N gives each cell N goals of one trial each; leave out --trials");
  return n;
}

int run_obstacles(const ExperimentOptions& options) {
  ExperimentOptions o = options;
  o.random_goals = parse_goals(o.goals, o.trials_given);
  if (o.trials < 1) throw InputError("--trials: must be at least 1");
  if (o.scenes.empty()) throw InputError("--scenes: give at least one scene");
  const Shard shard = parse_shard(o.shard);
  for (const auto& m : o.methods)
    if (m != "learned" && m != "dipole" && m != "planned")
      throw InputError("--methods: 'planned', 'learned' or 'dipole', got '" + m + "'");
  spdlog::info("seed {}", o.seed);
  // The scenes first, so that a goal with no room fails before any strategy is collected.
  std::map<std::string, SceneDef> scenes;
  for (const auto& name : o.scenes) {
    SceneDef sc = load_scene(resolve_asset(name, "scenes"));
    for (const auto& st : o.starts) sc.start_named(st);  // fail early on an unknown start
    // A goal where an object has no room (the one rule's room part), or an object on an
    // obstacle at a start, is bad input, not a table of no_path.
    for (const auto& oname : o.objects) {
      const ObjectDef obj = load_object(resolve_asset(oname, "objects"));
      if (const std::string why = o.random_goals > 0 ? "" : room_problem(sc, obj, sc.goal);
          !why.empty())
        throw InputError(why);
      for (const auto& st : o.starts)
        if (const std::string why = fit_problem(sc, obj, sc.start_named(st), sc.goal, 0.0);
            !why.empty())
          throw InputError(why);
    }
    scenes[name] = std::move(sc);
  }
  if (o.obstacle_time_limit)
    if (const std::string p = range_problem(param::kTimeLimit, *o.obstacle_time_limit, "--");
        !p.empty())
      throw InputError(p);
  // Strategies come from the collection scene (an empty table, as in the paper); the trials run
  // on the obstacle scenes.
  ExperimentContext ctx = make_context(o, true, "", o.samples);
  add_outputs(ctx, o);
  ctx.plan_seed = static_cast<uint32_t>(o.seed);
  if (o.obstacle_time_limit) {
    ctx.options.time_limit = *o.obstacle_time_limit;
  } else {
    ctx.way_time_limit = true;
    spdlog::info(
        "time limit per trial: {:.0f} s per metre of the way from its start, at least {:.0f} s",
        way_time_limit(1.0), way_time_limit(0.0));
  }
  ctx.scenes = std::move(scenes);
  const auto specs = o.random_goals > 0
                         ? random_goal_specs(ctx.scenes, o.scenes, o.objects, o.starts,
                                             o.random_goals, o.methods, o.seed, shard)
                         : obstacle_specs(ctx.scenes, o.scenes, o.objects, o.starts, o.trials,
                                          o.methods, o.seed, shard);
  // The planner's wall time per query: this machine's speed, so beside the results, not in them.
  std::mutex mu;
  std::map<std::string, std::vector<double>> plan_ms;  // by scene
  ctx.planner = [&](const TrialSpec& t, const PlanRequest& r) {
    const auto t0 = std::chrono::steady_clock::now();
    PlanResult p = plan_object_path(r);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::lock_guard<std::mutex> lock(mu);
    plan_ms[t.scene].push_back(ms);
    return p;
  };
  run_sweep("obstacles", o, ctx, specs);
  for (const auto& [scene, ms] : plan_ms)
    std::printf("planning %s: %zu queries, wall time p50 %.1f / p95 %.1f / max %.1f ms\n",
                scene.c_str(), ms.size(), quantile(ms, 0.5), quantile(ms, 0.95), quantile(ms, 1.0));
  return kOk;
}

}  // namespace

void register_obstacles(CLI::App* e, const SharedOptions& o, Action& action) {
  CLI::App* ob = e->add_subcommand(
      "obstacles",
      "Among obstacles: scenes x objects x starts x trials, planned vs learned straight to the "
      "goal vs dipole (strategies collected on --collect-scene).");
  common_options(ob, *o);
  ob->remove_option(ob->get_option("--scene"));
  ob->add_option("--collect-scene", o->scene,
                 "Scene the strategies are collected on (an empty table, as in the paper)")
      ->capture_default_str();
  ob->add_option("--scenes", o->scenes, "Obstacle scenes")->delimiter(',')->capture_default_str();
  ob->add_option("--starts", o->starts, "Named starts of the scenes")
      ->delimiter(',')
      ->capture_default_str();
  ob->add_option("--trials", o->trials, "Trials per cell")->capture_default_str();
  ob->add_option("--goals", o->goals,
                 "random:N: instead of the scenes' goals, N goals per scene, object and start "
                 "drawn over the whole table (every other with a heading), one trial each; the "
                 "one rule refuses some (counted by reason, not run), the table gives the share "
                 "admitted and the share of those delivered");
  ob->add_option("--methods", o->obstacle_methods, "planned | learned (straight) | dipole")
      ->delimiter(',')
      ->capture_default_str();
  ob->add_option("--samples", o->samples, "Initial samples when a strategy must be collected")
      ->capture_default_str();
  ob->add_option("--time-limit", o->obstacle_time_limit,
                 "Simulated time per trial (s); default: Fig. 10's 480 s per 0.8 m of the trial's "
                 "planned way, at least 480 s");
  ob->callback([o, ob, &action] {
    o->trials_given = ob->count("--trials") > 0;
    action = [o] {
      ExperimentOptions x = *o;
      x.methods = x.obstacle_methods;
      return run_obstacles(x);
    };
  });
}

}  // namespace pushbench::app
