// pushbench experiment learning: Fig. 9, success on the same goal queries against the number of
// samples, per collection.
#include <spdlog/spdlog.h>

#include <algorithm>

#include "app/commands/experiment/common.h"
#include "engine/experiment/sweep.h"

namespace pushbench::app {

namespace {
int run_learning(const ExperimentOptions& o) {
  if (o.queries < 1) throw InputError("--queries: must be at least 1");
  if (o.counts.empty()) throw InputError("--counts: give at least one sample count");
  for (int c : o.counts)
    if (c < 1) throw InputError("--counts: every count must be at least 1");
  const Shard shard = parse_shard(o.shard);
  spdlog::info("seed {}", o.seed);
  std::vector<std::string> methods;  // the collections, as the trials' methods
  for (const auto& c : o.collections) {
    if (c != "random" && c != "active")
      throw InputError("--collections: 'random' or 'active', got '" + c + "'");
    const std::string m = c == "random" ? "learned" : "active";
    if (std::find(methods.begin(), methods.end(), m) == methods.end()) methods.push_back(m);
  }
  if (methods.empty()) throw InputError("--collections: give at least one");
  const int max_count = *std::max_element(o.counts.begin(), o.counts.end());
  ExperimentContext ctx = make_context(o, false, "-initial", max_count, methods);
  add_outputs(ctx, o);
  const auto specs =
      learning_specs(ctx.scene, o.objects, o.counts, o.queries, o.seed, shard, methods);
  run_sweep("learning", o, ctx, specs);
  return kOk;
}

}  // namespace

void register_learning(CLI::App* e, const SharedOptions& o, Action& action) {
  CLI::App* l = e->add_subcommand(
      "learning", "Fig. 9: success on the same goal queries against the number of samples.");
  common_options(l, *o);
  l->add_option("--counts", o->counts, "Sample counts")->delimiter(',')->capture_default_str();
  l->add_option("--queries", o->queries, "Goal queries per count")->capture_default_str();
  l->add_option("--collections", o->collections,
                "random (the paper's initial pushes) and/or active (collect --active), side by "
                "side on the same queries")
      ->delimiter(',')
      ->capture_default_str();
  l->callback([o, &action] { action = [o] { return run_learning(*o); }; });
}

}  // namespace pushbench::app
