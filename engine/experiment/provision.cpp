#include "engine/experiment/provision.h"

#include <spdlog/spdlog.h>

#include <filesystem>
#include <mutex>

#include "engine/collect/collect.h"
#include "engine/core/error.h"
#include "engine/experiment/pool.h"
#include "engine/strategy/strategy.h"

namespace fs = std::filesystem;

namespace pushbench {

namespace {
/// The physics rate a strategy was collected at (Hz): files from before it was recorded were
/// all collected at 240 Hz.
std::string physics_rate_of(const std::map<std::string, std::string>& meta) {
  const auto it = meta.find("physics_rate");
  return it == meta.end() ? "240" : it->second;
}
}  // namespace

std::vector<PushSample> load_or_collect(const SceneDef& scene, const ObjectDef& object,
                                        const std::string& file, bool evaluate, int samples,
                                        uint64_t seed, bool active) {
  if (fs::exists(file)) {
    try {
      PushStrategy st = load_strategy(file);
      int initial = 0;
      for (const auto& s : st.samples) initial += s.source == SampleSource::kInitial;
      const auto named = st.meta.find("object");
      const auto print = st.meta.find("object_fingerprint");
      if (named != st.meta.end() && named->second != object.name) {
        spdlog::warn("{} was collected for '{}', not '{}': collecting again", file, named->second,
                     object.name);
      } else if (print != st.meta.end() && print->second != fingerprint(object)) {
        // Another object of the same name (generated shapes of another seed are all
        // unseen-NN): its strategy would push this one blind.
        spdlog::warn("{} was collected for another '{}' (its file differs): collecting again", file,
                     object.name);
      } else if (collection_of(st.meta) != (active ? "active" : "random")) {
        spdlog::warn("{} is a collection={} strategy, {} wanted: collecting again", file,
                     collection_of(st.meta), active ? "active" : "random");
      } else if (const std::string rate = physics_rate_of(st.meta),
                 want = std::to_string(scene.physics_rate());
                 rate != want) {
        spdlog::warn(
            "{} was collected with the physics at {} Hz, the scene runs {} Hz: collecting "
            "again",
            file, rate, want);
      } else if (initial >= samples) {
        spdlog::info("reusing {} ({} samples)", file, st.samples.size());
        return st.samples;
      } else {
        spdlog::warn("{} has {} initial samples, {} wanted: collecting again", file, initial,
                     samples);
      }
    } catch (const InputError& e) {
      spdlog::warn("{}: collecting again", e.what());
    }
  }
  Rig rig(scene, object, scene.start, seed);
  CollectParams cp = collect_params_for(object);
  cp.samples = samples;
  cp.evaluate = evaluate;
  cp.active = active;
  KernelRegression reg({});
  Rng rng(seed);
  PushStrategy st;
  st.meta = strategy_metadata(scene, object, cp, seed);
  const CollectResult res =
      collect_strategy(rig, reg, cp, rng, [&](const PushSample& s) { st.samples.push_back(s); });
  add_collection_summary(st.meta, res, st.samples, cp.coverage);
  save_strategy(st, file);
  spdlog::info("collected {}{}: {} samples ({} supplemental), {:.0f} simulated min{}", file,
               active ? " (active)" : "", st.samples.size(), res.progress.supplemental,
               res.progress.sim_time / 60.0,
               evaluate ? (res.converged ? ", converged" : ", evaluation did NOT converge") : "");
  return st.samples;
}

void provision_strategies(ExperimentContext& ctx, const std::vector<StrategyNeed>& needs,
                          bool evaluate, uint64_t seed) {
  std::mutex mu;
  parallel_for(needs.size(), ctx.threads, [&](size_t i) {
    const StrategyNeed& need = needs[i];
    auto samples = load_or_collect(ctx.scene, ctx.objects.at(need.object), need.file, evaluate,
                                   need.samples, seed, need.active);
    std::lock_guard<std::mutex> lock(mu);
    ctx.strategies[strategy_key(need.object, need.active ? "active" : "learned")] =
        std::move(samples);
  });
}

}  // namespace pushbench
