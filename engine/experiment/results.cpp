// Experiment result files: JSON read and written by the app.
#include "engine/experiment/results.h"

#include <cmath>

#include "engine/core/error.h"
#include "engine/scene/assets.h"

namespace pushbench {

namespace {
/// An angle in degrees to 1e-6 degree: read back as radians and written again, the same bytes.
double degrees_1e6(double rad) { return std::round(rad * 180.0 / kPi * 1e6) / 1e6; }
}  // namespace

nlohmann::json delivery_json(const DeliveryResult& r, std::optional<double> heading,
                             bool among_obstacles) {
  nlohmann::json j = {{"outcome", outcome_name(r.outcome)},
                      {"success", r.success()},
                      {"time", r.time},
                      {"pushes", r.pushes},
                      {"repositions", r.repositions},
                      {"final_error", r.final_error},
                      {"closest", r.closest},
                      {"robot_path", r.robot_path},
                      {"object_path", r.object_path}};
  // The marker's pose at the end as --goal takes it: x, y (m), theta (degrees, to 1e-6 so that
  // a journal read back writes the same bytes).
  j["final_pose"] = {r.final_pose.p.x, r.final_pose.p.y, degrees_1e6(r.final_pose.theta)};
  auto time_or_null = [](double t) { return t < 0.0 ? nlohmann::json() : nlohmann::json(t); };
  j["time_to_paper"] = time_or_null(r.time_to_paper);  // s to the paper's 2.2 cm (and 10 deg)
  j["time_to_tolerance"] = time_or_null(r.time_to_tolerance);  // s to the goal's own tolerance
  if (r.coverage >= 0.0) {
    j["coverage"] = r.coverage;
    j["best_coverage"] = r.best_coverage;
    nlohmann::json c = nlohmann::json::array();
    for (double v : r.coverages) c.push_back(std::round(v * 1e4) / 1e4);
    j["coverages"] = c;  // per simulated second
  }
  // Headings in degrees, for people reading the file.
  if (heading) {
    j["goal_heading"] = degrees_1e6(*heading);
    j["final_heading_error"] = degrees_1e6(r.final_heading_error);
    j["turns"] = r.turns;
    nlohmann::json e = nlohmann::json::array();
    for (double v : r.heading_errors) e.push_back(std::round(v * 1800.0 / kPi) / 10.0);
    j["heading_errors"] = e;  // per simulated second (deg)
  }
  // Among obstacles: what the planner and the plant saw.
  if (among_obstacles) {
    j["replans"] = r.replans;
    j["side_changes"] = r.side_changes;
    j["longest_no_gain"] = r.longest_no_gain;
    j["robot_plans"] = r.robot_plans;
    j["touch_time"] = r.touch_time;
    j["way"] = r.way_length;
    j["time_limit"] = r.time_limit;
  }
  if (!r.why.empty()) j["why"] = r.why;
  if (!r.refused.empty()) j["refused"] = r.refused;
  if (!r.robot_track.empty()) {
    auto track = [](const std::vector<Vec2>& ps) {
      nlohmann::json a = nlohmann::json::array();
      // 0.1 mm is far below what any figure shows, and keeps files small.
      for (Vec2 p : ps) a.push_back({std::round(p.x * 1e4) / 1e4, std::round(p.y * 1e4) / 1e4});
      return a;
    };
    j["robot_track"] = track(r.robot_track);
    j["object_track"] = track(r.object_track);
    if (!r.planned_path.empty()) j["planned_path"] = track(r.planned_path);
  }
  return j;
}

nlohmann::json trial_json(const TrialOutcome& t) {
  const auto& s = t.spec;
  nlohmann::json j = delivery_json(t.result, s.heading, !s.scene.empty());
  j.update({{"object", s.object},
            {"start", s.start},
            {"method", s.method},
            {"trial", s.trial},
            {"samples", s.samples},
            {"goal", {s.goal.x, s.goal.y}},
            {"seed", s.seed}});
  if (!s.scene.empty()) j["scene"] = s.scene;
  return j;
}

TrialOutcome trial_from_json(const nlohmann::json& j, const std::string& file, size_t i) {
  try {
    TrialOutcome t;
    t.spec.object = j.at("object").get<std::string>();
    t.spec.start = j.at("start").get<std::string>();
    t.spec.method = j.at("method").get<std::string>();
    t.spec.trial = j.at("trial").get<int>();
    t.spec.samples = j.at("samples").get<int>();
    t.spec.goal = {j.at("goal").at(0).get<double>(), j.at("goal").at(1).get<double>()};
    t.spec.seed = j.at("seed").get<uint64_t>();
    const std::string o = j.at("outcome").get<std::string>();
    t.result.outcome = o == "success"         ? Outcome::kSuccess
                       : o == "out_of_bounds" ? Outcome::kOutOfBounds
                       : o == "timeout"       ? Outcome::kTimeout
                       : o == "tracking_lost" ? Outcome::kTrackingLost
                       : o == "no_path"       ? Outcome::kNoPath
                                              : Outcome::kStuck;
    t.spec.scene = j.value("scene", std::string());
    if (j.contains("goal_heading")) {
      t.spec.heading = j.at("goal_heading").get<double>() * kPi / 180.0;
      t.result.final_heading_error = j.at("final_heading_error").get<double>() * kPi / 180.0;
      t.result.turns = j.at("turns").get<int>();
      for (const auto& v : j.at("heading_errors"))
        t.result.heading_errors.push_back(v.get<double>() * kPi / 180.0);
    }
    t.result.replans = j.value("replans", 0);
    t.result.side_changes = j.value("side_changes", 0);
    t.result.longest_no_gain = j.value("longest_no_gain", 0.0);
    t.result.robot_plans = j.value("robot_plans", 0);
    t.result.touch_time = j.value("touch_time", 0.0);
    t.result.way_length = j.value("way", 0.0);
    t.result.time_limit = j.value("time_limit", 0.0);
    t.result.why = j.value("why", std::string());
    t.result.refused = j.value("refused", std::string());
    t.result.time = j.at("time").get<double>();
    t.result.pushes = j.at("pushes").get<int>();
    t.result.repositions = j.at("repositions").get<int>();
    t.result.final_error = j.at("final_error").get<double>();
    // Results written before "closest" existed: the final error is all that is known.
    t.result.closest = j.contains("closest") ? j.at("closest").get<double>() : t.result.final_error;
    if (j.contains("final_pose")) {
      const auto& p = j.at("final_pose");
      t.result.final_pose = {{p.at(0).get<double>(), p.at(1).get<double>()},
                             p.at(2).get<double>() * kPi / 180.0};
    }
    auto time_or_never = [&j](const char* key) {
      return j.contains(key) && !j.at(key).is_null() ? j.at(key).get<double>() : -1.0;
    };
    t.result.time_to_paper = time_or_never("time_to_paper");
    t.result.time_to_tolerance = time_or_never("time_to_tolerance");
    t.result.coverage = j.value("coverage", -1.0);
    t.result.best_coverage = j.value("best_coverage", -1.0);
    if (j.contains("coverages"))
      for (const auto& v : j.at("coverages")) t.result.coverages.push_back(v.get<double>());
    t.result.robot_path = j.at("robot_path").get<double>();
    t.result.object_path = j.at("object_path").get<double>();
    for (const char* key : {"robot_track", "object_track", "planned_path"}) {
      if (!j.contains(key)) continue;
      auto& dst = std::string(key) == "robot_track"    ? t.result.robot_track
                  : std::string(key) == "object_track" ? t.result.object_track
                                                       : t.result.planned_path;
      for (const auto& p : j.at(key)) dst.push_back({p.at(0).get<double>(), p.at(1).get<double>()});
    }
    return t;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file + ": trials[" + std::to_string(i) + "]: " + e.what());
  }
}

nlohmann::json transfer_results_json(const std::string& scene, uint64_t seed, int deliveries,
                                     const std::string& perturb,
                                     const std::vector<TransferOutcome>& results) {
  nlohmann::json j{{"kind", "transfer"},
                   {"scene", scene},
                   {"seed", seed},
                   {"deliveries", deliveries},
                   {"pairs", nlohmann::json::array()}};
  auto outcomes = [](const std::vector<TrialOutcome>& v) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& t : v)
      a.push_back({{"start", t.spec.start},
                   {"trial", t.spec.trial},
                   {"outcome", outcome_name(t.result.outcome)},
                   {"time", t.result.time}});
    return a;
  };
  for (const auto& r : results)
    j["pairs"].push_back({{"target", r.target},
                          {"source", r.source},
                          {"samples_before", r.samples_before},
                          {"samples_after", r.samples_after},
                          {"to_95", r.to_95},
                          {"frozen", outcomes(r.frozen)},
                          {"adapting", outcomes(r.adapting)}});
  if (!perturb.empty()) j["perturb"] = perturb;
  return j;
}

ResultsFile load_results(const std::string& path) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(read_text_file(path));
  } catch (const nlohmann::json::exception& e) {  // syntax, or a number out of range (1e309)
    throw InputError(path + ": invalid JSON: " + e.what());
  }
  if (!j.is_object() || !j.contains("kind") || !j.contains("trials") || !j["trials"].is_array() ||
      !j["kind"].is_string())
    throw InputError(path + ": not a pushbench experiment result (needs \"kind\" and \"trials\")");
  ResultsFile r;
  r.kind = j["kind"].get<std::string>();
  r.scene = j.value("scene", std::string("fig10"));
  for (size_t i = 0; i < j["trials"].size(); ++i)
    r.trials.push_back(trial_from_json(j["trials"][i], path, i));
  j.erase("trials");
  r.meta = j;
  return r;
}

}  // namespace pushbench
