#include "engine/experiment/sweep.h"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>
#include <optional>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/core/hash.h"
#include "engine/experiment/journal.h"
#include "engine/experiment/results.h"
#include "engine/scene/assets.h"

namespace pushbench {

const std::vector<std::string>& paper_objects() {
  static const std::vector<std::string> objects = {
      "irregular", "irregular-corner", "L-shape", "wire-cutter", "scissors", "snake-shape"};
  return objects;
}

namespace {
/// Fingerprint of the scene and object files.
uint64_t input_files_hash(const std::string& kind, const SweepOptions& o) {
  Fnv1a h;
  auto add = [&](const std::string& path) {
    const std::string text = read_text_file(path);
    h.add(text.data(), text.size());
  };
  add(resolve_asset(o.scene, "scenes"));
  for (const auto& n : o.objects) add(resolve_asset(n, "objects"));
  if (kind == "obstacles")
    for (const auto& sc : o.scenes) add(resolve_asset(sc, "scenes"));
  return h.value() & 0x7fffffffffffffffull;  // fits a JSON integer everywhere
}

std::string joined(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& x : v) out += (out.empty() ? "" : ",") + x;
  return out;
}

}  // namespace

nlohmann::json sweep_identity(const std::string& kind, const SweepOptions& o) {
  nlohmann::json j = {{"kind", kind},
                      {"scene", o.scene},
                      {"objects", o.objects},
                      {"seed", o.seed},
                      {"shard", o.shard},
                      {"methods", o.methods},
                      {"k", o.k},
                      {"kw", o.kernel_width},
                      {"offset", o.offset},
                      {"tracker", o.tracker},
                      {"tracks", o.tracks},
                      {"samples", o.samples},
                      {"active_samples", o.active_samples},
                      {"collections", o.collections},
                      {"perturb", o.perturb},
                      {"input_files", input_files_hash(kind, o)}};
  // Only where asked: journals of sweeps to the paper's rule keep the identity they had.
  if (!o.tolerance.empty()) j["tolerance"] = o.tolerance;
  if (o.goal_coverage) j["goal_coverage"] = *o.goal_coverage;
  if (kind == "placement") {
    j["trials"] = o.trials;
    j["coverage"] = o.coverage;
    j["time_limit"] = o.placement_time_limit;
    if (o.edge_goals) j["goals"] = "edge";
  } else if (kind == "table" || kind == "obstacles" || kind == "headings") {
    j["starts"] = o.starts;
    j["trials"] = o.trials;
    if (kind == "obstacles") {
      j["scenes"] = o.scenes;
      if (o.random_goals > 0) j["goals"] = "random:" + std::to_string(o.random_goals);
      j["time_limit"] =
          o.obstacle_time_limit ? nlohmann::json(*o.obstacle_time_limit) : nlohmann::json("way");
    }
  } else {
    j["counts"] = o.counts;
    j["queries"] = o.queries;
  }
  return j;
}

std::string sweep_command(const std::string& kind, const SweepOptions& o) {
  std::string extra;
  if (kind == "table") {
    extra = " --methods " + joined(o.methods) + " --samples " + std::to_string(o.samples);
    if (o.active_samples > 0) extra += " --active-samples " + std::to_string(o.active_samples);
    if (!o.perturb.empty()) extra += " --perturb " + o.perturb;
  }
  if (kind == "learning") extra = " --collections " + joined(o.collections);
  if (kind == "placement") {
    char b[96];
    std::snprintf(b, sizeof b, " --trials %d --coverage %g --time-limit %g --samples %d", o.trials,
                  o.coverage, o.placement_time_limit, o.samples);
    extra = b;
    if (o.collections == std::vector<std::string>{"active"})
      extra += " --collection active --active-samples " + std::to_string(o.active_samples);
    if (o.edge_goals) extra += " --goals edge";
  }
  if (!o.tolerance.empty()) extra += " --tolerance " + o.tolerance;
  if (o.goal_coverage) {
    char b[48];
    std::snprintf(b, sizeof b, " --coverage %g", *o.goal_coverage);
    extra += b;
  }
  if (kind == "obstacles" && o.random_goals > 0)
    extra += " --goals random:" + std::to_string(o.random_goals);
  if (kind == "obstacles" && o.obstacle_time_limit) {
    char b[48];
    std::snprintf(b, sizeof b, " --time-limit %g", *o.obstacle_time_limit);
    extra += b;
  }
  return "pushbench experiment " + kind +
         (kind == "obstacles" ? " --scenes " + joined(o.scenes) + " --collect-scene "
                              : " --scene ") +
         o.scene + " --seed " + std::to_string(o.seed) + " --shard " + o.shard + extra;
}

SweepRecord sweep_record(const std::string& kind, const SweepOptions& o,
                         const std::string& appendix) {
  SweepOptions whole = o;
  whole.shard = "0/1";
  SweepRecord r;
  r.identity = sweep_identity(kind, whole);
  r.identity.erase("shard");
  r.command = sweep_command(kind, whole);
  r.appendix = appendix;
  return r;
}

void save_sweep_results(const std::string& prefix, const std::string& kind, const SweepOptions& o,
                        const std::vector<TrialOutcome>& trials, const SweepRecord& record) {
  nlohmann::json j = {
      {"kind", kind},
      {"scene", o.scene},
      {"seed", o.seed},
      {"shard", o.shard},
      {"sweep",
       {{"identity", record.identity}, {"command", record.command}, {"appendix", record.appendix}}},
      {"trials", nlohmann::json::array()}};
  for (const auto& t : trials) j["trials"].push_back(trial_json(t));
  if (kind == "obstacles") j["scenes"] = o.scenes;
  if (kind == "placement") j["coverage"] = o.coverage;
  if (!o.tolerance.empty()) j["tolerance"] = o.tolerance;
  if (o.goal_coverage) j["goal_coverage"] = *o.goal_coverage;
  make_parent_directories(prefix + ".json");
  write_file_atomically(prefix + ".json", j.dump(1) + "\n");
}

std::optional<std::vector<TrialOutcome>> finished_results(const std::string& kind,
                                                          const SweepOptions& o,
                                                          const std::string& prefix,
                                                          size_t trials) {
  if (!std::filesystem::exists(prefix + ".json")) return std::nullopt;
  try {
    ResultsFile r = load_results(prefix + ".json");
    const nlohmann::json sweep = r.meta.value("sweep", nlohmann::json::object());
    if (r.kind == kind && r.meta.value("shard", std::string()) == o.shard && sweep.is_object() &&
        sweep.value("identity", nlohmann::json()) == sweep_record(kind, o, "").identity &&
        r.trials.size() == trials)
      return std::move(r.trials);
  } catch (const InputError&) {
    // Not a results file of a sweep: the run writes one.
  }
  return std::nullopt;
}

std::vector<TrialOutcome> run_journaled(
    const std::string& kind, const SweepOptions& o, const std::string& prefix, bool resume,
    const ExperimentContext& ctx, const std::vector<TrialSpec>& specs,
    const std::function<void(const std::vector<TrialOutcome>&)>& save,
    const std::function<void(int, int, const TrialOutcome&)>& on_trial) {
  make_parent_directories(prefix + ".partial.jsonl");
  if (resume && !std::filesystem::exists(prefix + ".partial.jsonl"))
    if (auto done = finished_results(kind, o, prefix, specs.size())) {
      spdlog::info("{}.json: this sweep is done ({} trials); nothing to resume", prefix,
                   done->size());
      return std::move(*done);
    }
  SweepJournal journal(prefix + ".partial.jsonl", sweep_identity(kind, o), specs, resume,
                       ctx.wall_clock);
  if (journal.resumed() > 0)
    spdlog::info("resuming {}: {} of {} trials were done", journal.path(), journal.resumed(),
                 specs.size());
  const int before = journal.resumed();
  const auto fresh =
      run_trials(ctx, journal.remaining(), [&](int done, int total, const TrialOutcome& t) {
        journal.record(t);
        if (on_trial) on_trial(before + done, before + total, t);
      });
  const std::vector<TrialOutcome> all = journal.all(fresh);
  save(all);
  journal.remove();
  return all;
}

}  // namespace pushbench
