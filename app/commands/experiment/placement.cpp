// pushbench experiment placement: objects x trials, each from a random start (the object
// anywhere on the table at any heading, the robot anywhere clear of it) to a random goal pose,
// judged by coverage.
#include <spdlog/spdlog.h>

#include "app/commands/experiment/common.h"
#include "engine/experiment/sweep.h"

namespace pushbench::app {

namespace {
int run_placement(const ExperimentOptions& options) {
  ExperimentOptions o = options;
  o.trials = o.placement_trials;
  if (o.trials < 1) throw InputError("--trials: must be at least 1");
  if (const std::string p = range_problem(param::kCoverage, o.coverage, "--"); !p.empty())
    throw InputError(p);
  if (const std::string p = range_problem(param::kTimeLimit, o.placement_time_limit, "--");
      !p.empty())
    throw InputError(p);
  if (o.collections.size() != 1 || (o.collections[0] != "random" && o.collections[0] != "active"))
    throw InputError("--collection: 'random' or 'active'");
  if (const std::string p = range_problem(param::kActiveSamples, o.active_samples, "--");
      !p.empty())
    throw InputError(p);
  if (!o.goals.empty() && o.goals != "anywhere" && o.goals != "edge")
    throw InputError("--goals: 'anywhere' or 'edge', got '" + o.goals + "'");
  o.edge_goals = o.goals == "edge";
  const bool active = o.collections[0] == "active";
  const Shard shard = parse_shard(o.shard);
  spdlog::info("seed {}", o.seed);
  ExperimentContext ctx =
      make_context(o, true, "", o.samples, {active ? std::string("active") : "learned"});
  // The trials ask for each object's strategy by its name: an active one stands in for it.
  if (active)
    for (const auto& n : o.objects)
      ctx.strategies[n] = ctx.strategies.at(strategy_key(n, "active"));
  add_outputs(ctx, o);
  ctx.options.time_limit = o.placement_time_limit;
  ctx.tolerance.coverage = o.coverage;  // judged by coverage; the paper's rule is reported beside
  run_sweep(
      "placement", o, ctx,
      placement_specs(ctx.scene, ctx.objects, o.objects, o.trials, o.seed, shard, o.edge_goals));
  return kOk;
}

}  // namespace

void register_placement(CLI::App* e, const SharedOptions& o, Action& action) {
  CLI::App* p = e->add_subcommand(
      "placement",
      "Placement to a pose: every object x trials, each from a random start (the object anywhere "
      "at any heading, the robot anywhere clear of it) to a random goal pose; success when the "
      "object covers --coverage of its outline at the goal pose within --time-limit; the paper's "
      "rule (2.2 cm, 10 degrees) is reported beside it.");
  common_options(p, *o);
  p->add_option("--trials", o->placement_trials, "Trials per object")->capture_default_str();
  p->add_option("--coverage", o->coverage, "Success at this coverage, in (0, 1]")
      ->capture_default_str();
  p->add_option("--time-limit", o->placement_time_limit, "Simulated time per trial (s)")
      ->capture_default_str();
  p->add_option("--samples", o->samples, "Initial samples when a strategy must be collected")
      ->capture_default_str();
  p->add_option("--collection", o->collections,
                "random (as the paper) | active (collect --active; --active-samples of them)")
      ->expected(1)
      ->capture_default_str();
  p->add_option("--goals", o->goals,
                "anywhere (the default: a goal pose anywhere on the table) | edge (beside the "
                "table's edge: the object's bounding circle 5-10 cm inside one edge)");
  p->add_option("--active-samples", o->active_samples,
                "Initial samples of the active strategies (0 = --samples)")
      ->capture_default_str();
  p->callback([o, &action] { action = [o] { return run_placement(*o); }; });
}

}  // namespace pushbench::app
