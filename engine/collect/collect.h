// Collection of a pushing strategy (paper Algorithm 1): random initial pushes with the
// reset_robot and reset_robot_obj_boundary manoeuvres, then optional experimental evaluation on
// random goal queries whose pushes become supplemental samples at once.
#pragma once

#include <functional>
#include <map>
#include <string>

#include "engine/core/rng.h"
#include "engine/deliver/deliver.h"
#include "engine/strategy/coverage.h"
#include "engine/strategy/strategy.h"

namespace pushbench {

struct CollectParams {
  int samples = 400;           // K initial samples (pushes that moved the object)
  double max_spin = 1.05;      // random spin within +-this of the current heading (rad)
  double min_distance = 0.02;  // random forward distance range (m)
  double max_distance = 0.08;
  double epsilon = 0.002;          // the object did not move if its marker moved less (m)
  bool evaluate = false;           // run the experimental evaluation after the initial pushes
  int consecutive = 10;            // stop evaluating after this many successes in a row
  int max_queries = 80;            // give up evaluating after this many queries
  double goal_min_distance = 0.3;  // random goals at least this far from the object (m)
  // The object's bounding radius about its marker (m): all the learner is told of its shape.
  double object_radius = 0.15;
  DeliveryOptions evaluation;  // the evaluation queries' offset and time limit
  // Active collection: each initial push fills the least covered stance x direction
  // bin instead of going where the last push left the robot; after a failed evaluation query,
  // `refill` pushes go to the stances that move the object the way that query needed.
  bool active = false;
  CoverageParams coverage;  // the bins
  int refill = 3;           // pushes after a failed query (active only)
};

/// Progress of a running collection, reported after each sample and each query.
struct CollectProgress {
  int initial = 0;        // initial samples so far
  int supplemental = 0;   // supplemental samples so far
  int queries = 0;        // evaluation queries run
  int in_a_row = 0;       // current run of successful queries
  double sim_time = 0.0;  // simulated collection time (s)
  int pushes = 0;         // every push made, saved or not
};

struct CollectResult {
  CollectProgress progress;
  bool converged = false;           // the evaluation reached `consecutive` successes in a row
  std::vector<bool> query_success;  // outcome of every evaluation query
  int boundary_resets = 0;
  int robot_resets = 0;
  int walks = 0;    // active: walks round the bound-all circle to a chosen stance
  int refills = 0;  // active: pushes made after failed queries
};

/// Parameters for collecting `object`: the learner is told its bounding radius (paper III-A).
CollectParams collect_params_for(const ObjectDef& object);

/// The metadata lines of a strategy collected with these inputs (object, scene, radii, seed).
std::map<std::string, std::string> strategy_metadata(const SceneDef& scene, const ObjectDef& object,
                                                     const CollectParams& params, uint64_t seed);
/// Adds what the collection did (simulated time, sample counts) to strategy metadata.
/// Adds the strategy's coverage too (the counts per bin, as numbers a reader can check).
void add_collection_summary(std::map<std::string, std::string>& meta, const CollectResult& result,
                            const std::vector<PushSample>& samples = {},
                            const CoverageParams& coverage = {});

/// Is the marker outside the table shrunk by `inset` (m)? Gives the outward normal if so.
bool outside_boundary(const SceneDef& scene, Vec2 p_W, double inset, Vec2* normal = nullptr);

/// reset_robot_obj_boundary(): go round the bound-all circle to the push-point opposite the
/// violated boundary and push the object back inside (paper Fig. 3). Returns true when inside.
bool reset_robot_obj_boundary(Rig& rig, double object_radius, double inset);

/// Runs the collection on `rig`; each saved sample goes to `on_sample` (write it to disk there)
/// and into `regression`; `on_progress` is called after each sample and query.
CollectResult collect_strategy(
    Rig& rig, KernelRegression& regression, const CollectParams& params, Rng& rng,
    const std::function<void(const PushSample&)>& on_sample = nullptr,
    const std::function<void(const CollectProgress&)>& on_progress = nullptr);

}  // namespace pushbench
