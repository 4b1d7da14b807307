// A strategy collected as the experiments collect it, for the scenarios that deliver with one.
#pragma once

#include <vector>

#include "engine/collect/collect.h"

namespace pushbench::test {

/// Collected on `scene`'s default start (400 pushes, then evaluated on goal queries).
inline std::vector<PushSample> collected(const SceneDef& scene, const ObjectDef& o, uint64_t seed) {
  Rig rig(scene, o, scene.start, seed);
  CollectParams P = collect_params_for(o);
  P.samples = 400;
  P.evaluate = true;
  KernelRegression reg({});
  Rng rng(seed);
  collect_strategy(rig, reg, P, rng);
  return reg.samples();
}

}  // namespace pushbench::test
