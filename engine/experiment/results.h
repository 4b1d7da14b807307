// Experiment result files (JSON): one trial per object, written by `experiment` and read back by
// `experiment merge` and `figure`; the one JSON form of a delivery's result.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "engine/experiment/experiment.h"

namespace pushbench {

/// What a delivery did, as JSON: the outcome, time, pushes, errors (m) and paths (m), the final
/// pose ([x, y, theta]: m, m, degrees), the times to the paper's rule and to the goal's own
/// tolerance (s, null: never); the coverage and best coverage where judged; with a goal
/// `heading` (rad) the goal's heading, the final heading error and the error per simulated second
/// (deg), and the turning pushes; `among_obstacles`, the re-plans, the robot's own plans and the
/// time the object touched an obstacle (s); the tracks ([[x, y], ...] in m) when they were kept.
/// The one writer of a DeliveryResult: `deliver --json` and the sweeps' trials.
nlohmann::json delivery_json(const DeliveryResult& r, std::optional<double> heading,
                             bool among_obstacles);
/// A trial as JSON: its spec and delivery_json; the tracks ("robot_track", "object_track": [[x, y],
/// ...] in m) only if kept.
nlohmann::json trial_json(const TrialOutcome& t);
/// Parses trials[i] of `file`; throws InputError naming the file, the index and the field.
TrialOutcome trial_from_json(const nlohmann::json& j, const std::string& file, size_t i);

/// A transfer sweep's result file: its scene, seed, deliveries per pair and perturbation ("" when
/// none), and per pair the strategy's samples before and after, the deliveries to 95 % and each
/// delivery's start, trial, outcome and time (s), frozen and adapting.
nlohmann::json transfer_results_json(const std::string& scene, uint64_t seed, int deliveries,
                                     const std::string& perturb,
                                     const std::vector<TransferOutcome>& results);

struct ResultsFile {
  std::string kind;     // "table" | "learning"
  std::string scene;    // scene asset name
  nlohmann::json meta;  // everything but the trials
  std::vector<TrialOutcome> trials;
};
/// Loads a result file; throws InputError for a missing, malformed or foreign file.
ResultsFile load_results(const std::string& path);

}  // namespace pushbench
