// Experiment result files (JSON): one trial per object, written by `experiment` and read back by
// `experiment merge` and `figure`.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/experiment/experiment.h"

namespace pushbench {

/// A trial as JSON; the tracks ("robot_track", "object_track": [[x, y], ...] in m) only if kept.
nlohmann::json trial_json(const TrialOutcome& t);
/// Parses trials[i] of `file`; throws InputError naming the file, the index and the field.
TrialOutcome trial_from_json(const nlohmann::json& j, const std::string& file, size_t i);

struct ResultsFile {
  std::string kind;     // "table" | "learning"
  std::string scene;    // scene asset name
  nlohmann::json meta;  // everything but the trials
  std::vector<TrialOutcome> trials;
};
/// Loads a result file; throws InputError for a missing, malformed or foreign file.
ResultsFile load_results(const std::string& path);

}  // namespace pushbench
