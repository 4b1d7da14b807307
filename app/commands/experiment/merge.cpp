// pushbench experiment merge: shards' result files into one result and its table.
#include <algorithm>
#include <map>
#include <set>
#include <tuple>

#include "app/commands/experiment/common.h"
#include "engine/experiment/results.h"

namespace pushbench::app {

namespace {

/// Shards of one sweep, each "i/n" once, merged in the order one process runs the trials:
/// trial k of the whole run is shard k % n's (k / n)-th. Throws InputError naming what is
/// missing, given twice or from another sweep.
std::vector<TrialOutcome> interleaved(const std::vector<std::string>& files,
                                      const std::vector<ResultsFile>& shards) {
  int count = -1;
  std::map<int, size_t> by_index;  // shard index -> position in `shards`
  for (size_t f = 0; f < shards.size(); ++f) {
    const std::string text = shards[f].meta.value("shard", std::string());
    Shard sh;
    try {
      sh = parse_shard(text);
    } catch (const InputError&) {
      throw InputError(files[f] + ": shard '" + text + "' is not 'i/n'");
    }
    if (count >= 0 && sh.count != count)
      throw InputError(files[f] + ": shard " + text + " of " + std::to_string(sh.count) + ", " +
                       files[0] + " is of " + std::to_string(count));
    count = sh.count;
    if (const auto seen = by_index.find(sh.index); seen != by_index.end())
      throw InputError("shard " + text + " given twice: " + files[seen->second] + " and " +
                       files[f]);
    by_index[sh.index] = f;
  }
  std::string missing;
  for (int i = 0; i < count; ++i)
    if (!by_index.count(i))
      missing += (missing.empty() ? "" : ", ") + std::to_string(i) + "/" + std::to_string(count);
  if (!missing.empty()) throw InputError("shard " + missing + " missing: nothing to merge it from");
  std::vector<TrialOutcome> all;
  std::vector<size_t> next(count, 0);
  for (size_t k = 0;; ++k) {
    const std::vector<TrialOutcome>& from = shards[by_index[k % count]].trials;
    if (next[k % count] >= from.size()) break;
    all.push_back(from[next[k % count]++]);
  }
  for (int i = 0; i < count; ++i)
    if (next[i] != shards[by_index[i]].trials.size())
      throw InputError(files[by_index[i]] + ": " +
                       std::to_string(shards[by_index[i]].trials.size()) + " trials, not the " +
                       std::to_string(next[i]) +
                       " its place in the sweep gives (an unfinished or edited shard)");
  return all;
}

int run_merge(const ExperimentOptions& o) {
  if (o.out.empty()) throw InputError("--out: required for merge");
  std::vector<ResultsFile> files;
  for (const auto& f : o.inputs) files.push_back(load_results(f));
  ExperimentOptions meta = o;
  const ResultsFile& first = files.at(0);
  for (size_t f = 0; f < files.size(); ++f) {
    const ResultsFile& r = files[f];
    if (r.kind != first.kind)
      throw InputError(o.inputs[f] + ": kind '" + r.kind + "' differs from '" + first.kind + "'");
  }
  meta.scene = first.scene;
  meta.seed = first.meta.value("seed", meta.seed);
  if (first.meta.contains("scenes"))
    meta.scenes = first.meta["scenes"].get<std::vector<std::string>>();
  meta.coverage = first.meta.value("coverage", meta.coverage);
  meta.tolerance = first.meta.value("tolerance", meta.tolerance);
  if (first.meta.contains("goal_coverage"))
    meta.goal_coverage = first.meta["goal_coverage"].get<double>();
  const bool recorded = std::all_of(files.begin(), files.end(), [](const ResultsFile& r) {
    return r.meta.contains("sweep") && r.meta["sweep"].is_object();
  });
  if (recorded) {
    // Shards of one sweep: the same identity, each shard once; the whole run's bytes.
    const nlohmann::json& sweep = first.meta["sweep"];
    for (size_t f = 1; f < files.size(); ++f) {
      const nlohmann::json& other = files[f].meta["sweep"];
      if (other.value("identity", nlohmann::json()) == sweep.value("identity", nlohmann::json()))
        continue;
      std::string keys;
      const nlohmann::json a = sweep.value("identity", nlohmann::json::object()),
                           b = other.value("identity", nlohmann::json::object());
      for (const auto& [k, v] : a.items())
        if (!b.contains(k) || b[k] != v) keys += (keys.empty() ? "" : ", ") + k;
      throw InputError(o.inputs[f] + ": another sweep than " + o.inputs[0] + " (" +
                       (keys.empty() ? std::string("its options") : keys) + " differ)");
    }
    SweepRecord record;
    record.identity = sweep.value("identity", nlohmann::json::object());
    record.command = sweep.value("command", std::string());
    record.appendix = sweep.value("appendix", std::string());
    meta.shard = "0/1";
    write_sweep_files(o.out, first.kind, meta, interleaved(o.inputs, files), record.command,
                      record);
    return kOk;
  }
  // Files without a sweep's record (written before it was kept): their trials, each once,
  // ordered by their keys.
  std::vector<TrialOutcome> all;
  std::set<std::tuple<std::string, std::string, std::string, std::string, int, int>> seen;
  for (const ResultsFile& r : files)
    for (const TrialOutcome& t : r.trials)
      if (seen.insert({t.spec.scene, t.spec.object, t.spec.start, t.spec.method, t.spec.trial,
                       t.spec.samples})
              .second)
        all.push_back(t);
  std::sort(all.begin(), all.end(), [](const TrialOutcome& a, const TrialOutcome& b) {
    return std::tie(a.spec.scene, a.spec.object, a.spec.samples, a.spec.start, a.spec.trial,
                    a.spec.method) < std::tie(b.spec.scene, b.spec.object, b.spec.samples,
                                              b.spec.start, b.spec.trial, b.spec.method);
  });
  meta.shard = "merged";
  // No record: the files did not keep their sweep's, and the command's defaults are not it.
  write_sweep_files(o.out, first.kind, meta, all,
                    "pushbench experiment merge of " + std::to_string(o.inputs.size()) + " files",
                    SweepRecord{});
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
