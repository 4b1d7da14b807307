// pushbench experiment headings: goals with an orientation, position only against heading.
#include "app/commands/experiment/common.h"
#include "engine/experiment/sweep.h"

namespace pushbench::app {

namespace {
int run_headings(const ExperimentOptions& o) {
  ExperimentContext ctx = starts_context(o);
  const Shard shard = parse_shard(o.shard);
  run_sweep("headings", o, ctx,
            heading_specs(o.objects, o.starts, o.trials, ctx.scene.goal, o.seed, shard));
  return kOk;
}

}  // namespace

void register_headings(CLI::App* e, const SharedOptions& o, Action& action) {
  CLI::App* h = e->add_subcommand(
      "headings",
      "Goals with an orientation: every object x starts x trials, the learned method to the goal's "
      "position only against the same to the goal with a heading (0, 90, 180, 270 degrees in "
      "turn; success within 2.2 cm and 10 degrees).");
  common_options(h, *o);
  h->add_option("--starts", o->starts, "Named starts of the scene")
      ->delimiter(',')
      ->capture_default_str();
  h->add_option("--trials", o->trials, "Trials per cell")->capture_default_str();
  h->add_option("--coverage", o->goal_coverage,
                "Goals with a heading succeed when the object covers at least this share of its "
                "outline placed at the goal pose, in (0, 1]; replaces --tolerance for them");
  h->add_option("--samples", o->samples, "Initial samples when a strategy must be collected")
      ->capture_default_str();
  h->callback([o, &action] { action = [o] { return run_headings(*o); }; });
}

}  // namespace pushbench::app
