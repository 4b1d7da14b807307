// pushbench experiment table: Fig. 11, every object x starts x trials, each method.
#include <algorithm>

#include "app/commands/experiment/common.h"
#include "app/jobs.h"
#include "engine/experiment/sweep.h"
#include "engine/scene/assets.h"
#include "engine/sim/perturb.h"

namespace pushbench::app {

namespace {
int run_table(const ExperimentOptions& o) {
  for (const auto& m : o.methods)
    if (m != "learned" && m != "dipole" && m != "active")
      throw InputError("--methods: 'learned', 'active' or 'dipole', got '" + m + "'");
  if (o.methods.empty()) throw InputError("--methods: give at least one");
  if (!o.perturb.empty()) {  // bad input fails before any strategy is collected
    const Perturbation p = parse_perturbation(o.perturb);
    for (const auto& n : o.objects)
      perturbed_object(load_object(resolve_asset(n, "objects")), p, o.seed);
  }
  ExperimentContext ctx = starts_context(o, o.methods);
  // Strategies were learned on the objects as they are; the trials run on the changed ones.
  for (auto& [name, object] : ctx.objects) apply_perturbation(object, o.perturb, o.seed);
  const Shard shard = parse_shard(o.shard);
  // In the order dipole, learned, active whatever the flag's order, so that a trial's index
  // (its shard) does not depend on how the flag was written.
  std::vector<std::string> methods;
  for (const char* m : {"dipole", "learned", "active"})
    if (std::find(o.methods.begin(), o.methods.end(), m) != o.methods.end()) methods.push_back(m);
  const auto specs =
      table_specs(o.objects, o.starts, o.trials, ctx.scene.goal, o.seed, shard, methods);
  run_sweep("table", o, ctx, specs);
  return kOk;
}

}  // namespace

void register_table(CLI::App* e, const SharedOptions& o, Action& action) {
  CLI::App* t =
      e->add_subcommand("table", "Fig. 11: every object x starts x trials, learned vs dipole.");
  common_options(t, *o);
  t->add_option("--starts", o->starts, "Named starts of the scene")
      ->delimiter(',')
      ->capture_default_str();
  t->add_option("--trials", o->trials, "Trials per cell")->capture_default_str();
  t->add_option("--methods", o->methods,
                "Methods to run: dipole, learned (a strategy collected at random, as in the "
                "paper), active (one collected with collect --active)")
      ->delimiter(',')
      ->capture_default_str();
  t->add_option("--samples", o->samples, "Initial samples when a strategy must be collected")
      ->capture_default_str();
  t->add_option("--active-samples", o->active_samples,
                "Initial samples of the active strategies (0 = --samples)")
      ->capture_default_str();
  add_perturb_option(
      t, o->perturb,
      "Deliver objects changed after their strategies were learned, e.g. ground=0.7, "
      "contact=2, com=0.02 (see deliver --help)");
  t->callback([o, &action] { action = [o] { return run_table(*o); }; });
}

}  // namespace pushbench::app
