#include "engine/fidelity/paths.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "engine/core/error.h"

namespace pushbench {

namespace {
constexpr const char* kFormat = "pushbench push paths v1";
}

std::vector<PathRun> pushbench_paths(const SceneDef& scene, const std::vector<ObjectDef>& objects,
                                     const std::vector<CanonicalPush>& pushes, double speed,
                                     double distance) {
  std::vector<PathRun> runs;
  for (const CanonicalPush& p : pushes) {
    PushRun r = simulate_push(scene, object_of(objects, p), p, speed, distance);
    runs.push_back(
        {p.name, p.object, "pushbench", std::move(r.object_path), std::move(r.pusher_path)});
  }
  return runs;
}

std::string push_paths_json(const std::vector<PathRun>& runs, double distance) {
  nlohmann::json out = {{"format", kFormat}, {"distance", distance}};
  nlohmann::json list = nlohmann::json::array();
  for (const PathRun& r : runs) {
    nlohmann::json op = nlohmann::json::array(), pp = nlohmann::json::array();
    for (const Pose2& X : r.object_path) op.push_back({X.p.x, X.p.y, X.theta});
    for (Vec2 q : r.pusher_path) pp.push_back({q.x, q.y});
    list.push_back({{"push", r.push},
                    {"object", r.object},
                    {"label", r.label},
                    {"object_path", op},
                    {"pusher_path", pp}});
  }
  out["runs"] = list;
  return out.dump(1) + "\n";
}

std::vector<PathRun> parse_push_paths(const std::string& text, const std::string& where) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(where + ": not JSON (" + e.what() + ")");
  }
  if (!j.is_object() || j.value("format", "") != kFormat)
    throw InputError(where + ": not a push paths file (\"format\": \"" + kFormat + "\")");
  if (!j.contains("runs") || !j["runs"].is_array())
    throw InputError(where + ": runs: missing or not a list");
  std::vector<PathRun> out;
  const auto number = [&](const nlohmann::json& v, const std::string& at) {
    if (!v.is_number() || !std::isfinite(v.get<double>()))
      throw InputError(where + ": " + at + ": not a finite number");
    return v.get<double>();
  };
  for (size_t i = 0; i < j["runs"].size(); ++i) {
    const nlohmann::json& r = j["runs"][i];
    const std::string at = "runs[" + std::to_string(i) + "]";
    PathRun run;
    for (const char* key : {"push", "object", "label"}) {
      if (!r.is_object() || !r.contains(key) || !r[key].is_string() ||
          r[key].get<std::string>().empty())
        throw InputError(where + ": " + at + "." + key + ": missing or not a name");
    }
    run.push = r["push"];
    run.object = r["object"];
    run.label = r["label"];
    for (const char* key : {"object_path", "pusher_path"})
      if (!r.contains(key) || !r[key].is_array() || r[key].empty())
        throw InputError(where + ": " + at + "." + key + ": missing or empty");
    const auto& op = r["object_path"];
    for (size_t k = 0; k < op.size(); ++k) {
      const std::string a = at + ".object_path[" + std::to_string(k) + "]";
      if (!op[k].is_array() || op[k].size() != 3)
        throw InputError(where + ": " + a + ": not [x, y, theta]");
      run.object_path.push_back({{number(op[k][0], a), number(op[k][1], a)}, number(op[k][2], a)});
    }
    const auto& pp = r["pusher_path"];
    for (size_t k = 0; k < pp.size(); ++k) {
      const std::string a = at + ".pusher_path[" + std::to_string(k) + "]";
      if (!pp[k].is_array() || pp[k].size() != 2)
        throw InputError(where + ": " + a + ": not [x, y]");
      run.pusher_path.push_back({number(pp[k][0], a), number(pp[k][1], a)});
    }
    out.push_back(std::move(run));
  }
  return out;
}

}  // namespace pushbench
