// pushbench experiment transfer: a strategy learned on one object, started on another (scaled
// copies, the next object, or the same object changed), frozen and adapting.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <optional>

#include "app/commands/experiment/common.h"
#include "app/jobs.h"
#include "engine/api/params.h"
#include "engine/experiment/results.h"
#include "engine/report/sweeps.h"
#include "engine/scene/random_object.h"
#include "engine/sim/perturb.h"

namespace pushbench::app {

namespace {
/// The pairs: each source's strategy on its scaled copies and on the next object of the list;
/// with --perturb, on the same object changed after learning, only. The copies join `ctx`'s
/// objects; a start where a copy would lie on the robot is left out for it (logged).
std::vector<TransferPair> transfer_pairs(const ExperimentOptions& o, const std::string& method,
                                         bool perturbed, ExperimentContext& ctx) {
  std::vector<std::pair<std::string, std::string>> pairs;  // (target, source)
  for (size_t i = 0; i < o.objects.size() && perturbed; ++i) {
    ObjectDef changed = ctx.objects.at(o.objects[i]);
    apply_perturbation(changed, o.perturb, o.seed);
    changed.name += "-perturbed";
    ctx.objects[changed.name] = changed;
    pairs.push_back({changed.name, strategy_key(o.objects[i], method)});
  }
  for (size_t i = 0; i < o.objects.size() && !perturbed; ++i) {
    const std::string& src = o.objects[i];
    for (double k : o.scales) {
      const ObjectDef copy = scaled_object(ctx.objects.at(src), k);
      ctx.objects[copy.name] = copy;
      pairs.push_back({copy.name, strategy_key(src, method)});
    }
    pairs.push_back({o.objects[(i + 1) % o.objects.size()], strategy_key(src, method)});
  }
  std::vector<TransferPair> work;
  for (const auto& [target, source] : pairs) {
    std::vector<std::string> starts;
    for (const auto& s : o.starts) {
      const std::string why =
          start_problem(ctx.scene, ctx.objects.at(target), ctx.scene.start_named(s));
      if (why.empty())
        starts.push_back(s);
      else
        spdlog::warn("{}: start {} left out: {}", target, s, why);
    }
    if (starts.empty()) throw InputError(target + ": no start of the scene fits it");
    work.push_back({target, source, starts});
  }
  return work;
}

int run_transfer_sweep(const ExperimentOptions& o) {
  if (o.out.empty()) throw InputError("--out: required");
  if (o.deliveries < 20 || o.deliveries > 10000)
    throw InputError("--deliveries: must be in [20, 10000]");
  if (o.objects.size() < 2 && o.perturb.empty())
    throw InputError("--objects: give at least two (a shape's neighbour)");
  const std::optional<Perturbation> perturb =
      o.perturb.empty() ? std::nullopt : std::optional(parse_perturbation(o.perturb));
  if (o.collections.size() != 1 || (o.collections[0] != "random" && o.collections[0] != "active"))
    throw InputError("--collections: 'random' or 'active' (one of them) for transfer");
  const std::string method = o.collections[0] == "active" ? "active" : "learned";
  if (const std::string p = range_problem(param::kActiveSamples, o.active_samples, "--");
      !p.empty())
    throw InputError(p);
  spdlog::info("seed {}", o.seed);
  ExperimentContext ctx = make_context(o, true, "", o.samples, {method});
  for (const auto& s : o.starts) ctx.scene.start_named(s);  // fail early on an unknown start
  const std::vector<TransferPair> work = transfer_pairs(o, method, perturb.has_value(), ctx);
  const std::vector<TransferOutcome> results =
      run_transfers(ctx, work, o.deliveries, o.seed, [&](int done, const TransferOutcome& r) {
        int f = 0, a = 0;
        for (const auto& t : r.frozen) f += t.result.success();
        for (const auto& t : r.adapting) a += t.result.success();
        std::printf("pair %d/%zu  %s with the strategy of %s: frozen %d/%d, adapting %d/%d\n", done,
                    work.size(), r.target.c_str(), r.source.c_str(), f, o.deliveries, a,
                    o.deliveries);
        std::fflush(stdout);
      });
  const nlohmann::json j = transfer_results_json(o.scene, o.seed, o.deliveries, o.perturb, results);
  const std::string md = "<!-- pushbench experiment transfer --scene " + o.scene + " --seed " +
                         std::to_string(o.seed) +
                         (perturb ? " --perturb " + o.perturb : std::string()) + " -->\n" +
                         transfer_markdown(results);
  write_file(o.out + ".json", j.dump(1) + "\n");
  write_file(o.out + ".md", md);
  std::printf("%s", md.c_str());
  std::printf("wrote %s.json (%zu pairs) and %s.md\n", o.out.c_str(), results.size(),
              o.out.c_str());
  return kOk;
}

}  // namespace

void register_transfer(CLI::App* e, const SharedOptions& o, Action& action) {
  CLI::App* tr = e->add_subcommand(
      "transfer",
      "A strategy learned on one object, started on another: each object's strategy on its "
      "scaled copies (--scales) and on the next object of --objects, as it is (frozen) and "
      "adapting (each delivery's supplemental samples kept for the next).");
  common_options(tr, *o);
  tr->remove_option(tr->get_option("--shard"));
  tr->remove_option(tr->get_option("--resume"));
  for (const char* f : {"--slurm", "--slurm-dry-run", "--slurm-args", "--collect-only"})
    tr->remove_option(tr->get_option(f));
  tr->add_option("--starts", o->starts, "Named starts, in turn")
      ->delimiter(',')
      ->capture_default_str();
  tr->add_option("--scales", o->scales, "Scaled copies of each object")
      ->delimiter(',')
      ->capture_default_str();
  tr->add_option("--deliveries", o->deliveries, "Deliveries per pair, frozen and adapting")
      ->capture_default_str();
  tr->add_option("--samples", o->samples, "Initial samples when a strategy must be collected")
      ->capture_default_str();
  tr->add_option("--collections", o->collections,
                 "The strategies' collection: random (the paper's) or active (collect --active)")
      ->capture_default_str();
  tr->add_option("--active-samples", o->active_samples,
                 "Initial samples of the active strategies (0 = --samples)")
      ->capture_default_str();
  add_perturb_option(tr, o->perturb,
                     "Instead: each object's strategy on the object changed after learning (see "
                     "deliver --help), frozen and adapting");
  tr->callback([o, &action] { action = [o] { return run_transfer_sweep(*o); }; });
}

}  // namespace pushbench::app
