// Where a sweep's strategies come from: a strategy file is reused when it was collected the way
// the sweep wants it, otherwise a new one is collected (Algorithm 1) and saved there.
#pragma once

#include <string>
#include <vector>

#include "engine/experiment/experiment.h"

namespace pushbench {

/// The strategy in `file` if it is valid and was collected for `object`, the same way (random
/// or `active`), at the scene's physics rate, with at least `samples` initial samples;
/// otherwise collects one (Algorithm 1, with the evaluation queries if `evaluate`) and saves it
/// there. Says which it did, and why a file was not reused, in the log.
std::vector<PushSample> load_or_collect(const SceneDef& scene, const ObjectDef& object,
                                        const std::string& file, bool evaluate, int samples,
                                        uint64_t seed, bool active = false);

/// One strategy a sweep needs.
struct StrategyNeed {
  std::string object;   // a key of the context's objects
  bool active = false;  // collected with collect --active
  std::string file;     // where it is kept
  int samples = 400;    // initial samples
};
/// Every strategy in `needs`, loaded or collected on the context's scene on its workers, into
/// `ctx.strategies` under strategy_key().
void provision_strategies(ExperimentContext& ctx, const std::vector<StrategyNeed>& needs,
                          bool evaluate, uint64_t seed);

}  // namespace pushbench
