#include "app/jobs.h"

#include <spdlog/spdlog.h>

#include <filesystem>

#include "app/render_flags.h"
#include "engine/collect/collect.h"
#include "engine/deliver/dipole.h"
#include "engine/strategy/strategy.h"

namespace fs = std::filesystem;

namespace pushbench::app {

DeliveryResult run_delivery(const Setup& setup, const StartPose& start, Vec2 goal, uint64_t seed,
                            const DeliveryJob& job, render::FrameRecorder* recorder) {
  Rig rig(setup.scene, setup.object, start, seed);
  rig.tracker().set_goal(goal);
  if (recorder) record_rig(rig, *recorder);
  DeliveryResult r;
  if (job.method == "learned") {
    DeliveryParams p;
    p.regression.k = job.k;
    p.regression.kernel_width = job.kernel_width;
    p.offset = job.offset;
    p.time_limit = job.time_limit;
    p.object_radius = setup.object.marker_bounding_radius();
    KernelRegression reg(job.samples, SearchBackend::kKdTree, p.regression);
    r = deliver_learned(rig, reg, goal, p);
  } else {
    DipoleParams p;
    p.time_limit = job.time_limit;
    r = deliver_dipole(rig, goal, p);
  }
  rig.set_tick_observer(nullptr);
  if (recorder) recorder->finish();
  return r;
}

std::vector<PushSample> load_or_collect(const SceneDef& scene, const ObjectDef& object, const std::string& file,
                                        bool evaluate, int samples, uint64_t seed) {
  if (fs::exists(file)) {
    try {
      PushStrategy st = load_strategy(file);
      int initial = 0;
      for (const auto& s : st.samples) initial += s.source == SampleSource::kInitial;
      const auto named = st.meta.find("object");
      if (named != st.meta.end() && named->second != object.name) {
        spdlog::warn("{} was collected for '{}', not '{}': collecting again", file, named->second, object.name);
      } else if (initial >= samples) {
        spdlog::info("reusing {} ({} samples)", file, st.samples.size());
        return st.samples;
      } else {
        spdlog::warn("{} has {} initial samples, {} wanted: collecting again", file, initial, samples);
      }
    } catch (const InputError& e) {
      spdlog::warn("{}: collecting again", e.what());
    }
  }
  Rig rig(scene, object, scene.start, seed);
  CollectParams cp = collect_params_for(object);
  cp.samples = samples;
  cp.evaluate = evaluate;
  KernelRegression reg({});
  Rng rng(seed);
  PushStrategy st;
  st.meta = strategy_metadata(scene, object, cp, seed);
  const CollectResult res = collect_strategy(rig, reg, cp, rng, [&](const PushSample& s) { st.samples.push_back(s); });
  add_collection_summary(st.meta, res);
  save_strategy(st, file);
  spdlog::info("collected {}: {} samples ({} supplemental), {:.0f} simulated min{}", file, st.samples.size(),
               res.progress.supplemental, res.progress.sim_time / 60.0,
               evaluate ? (res.converged ? ", converged" : ", evaluation did NOT converge") : "");
  return st.samples;
}

}  // namespace pushbench::app
