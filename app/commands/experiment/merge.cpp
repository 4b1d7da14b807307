// pushbench experiment merge: shards' result files into one result and its table.
#include <algorithm>
#include <set>
#include <tuple>

#include "app/commands/experiment/common.h"
#include "engine/experiment/results.h"

namespace pushbench::app {

namespace {
int run_merge(const ExperimentOptions& o) {
  if (o.out.empty()) throw InputError("--out: required for merge");
  std::string kind;
  std::vector<TrialOutcome> all;
  std::set<std::tuple<std::string, std::string, std::string, std::string, int, int>> seen;
  ExperimentOptions meta = o;
  for (const auto& f : o.inputs) {
    const ResultsFile r = load_results(f);
    if (!kind.empty() && r.kind != kind)
      throw InputError(f + ": kind '" + r.kind + "' differs from '" + kind + "'");
    kind = r.kind;
    meta.scene = r.scene;
    meta.seed = r.meta.value("seed", meta.seed);
    if (r.meta.contains("scenes")) meta.scenes = r.meta["scenes"].get<std::vector<std::string>>();
    meta.coverage = r.meta.value("coverage", meta.coverage);
    meta.tolerance = r.meta.value("tolerance", meta.tolerance);
    if (r.meta.contains("goal_coverage"))
      meta.goal_coverage = r.meta["goal_coverage"].get<double>();
    for (const TrialOutcome& t : r.trials)
      if (seen.insert({t.spec.scene, t.spec.object, t.spec.start, t.spec.method, t.spec.trial,
                       t.spec.samples})
              .second)
        all.push_back(t);
  }
  std::sort(all.begin(), all.end(), [](const TrialOutcome& a, const TrialOutcome& b) {
    return std::tie(a.spec.scene, a.spec.object, a.spec.samples, a.spec.start, a.spec.trial,
                    a.spec.method) < std::tie(b.spec.scene, b.spec.object, b.spec.samples,
                                              b.spec.start, b.spec.trial, b.spec.method);
  });
  meta.shard = "merged";
  write_sweep_files(o.out, kind, meta, all,
                    "pushbench experiment merge of " + std::to_string(o.inputs.size()) + " files");
  return kOk;
}

}  // namespace

void register_merge(CLI::App* e, const SharedOptions& o, Action& action) {
  CLI::App* m = e->add_subcommand("merge", "Merge shard results (JSON) into one result and table.");
  m->add_option("files", o->inputs, "Result JSON files of the shards")->required();
  m->add_option("--out", o->out, "Output prefix")->required();
  m->callback([o, &action] { action = [o] { return run_merge(*o); }; });
}

}  // namespace pushbench::app
