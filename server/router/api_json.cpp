#include "server/router/api_json.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pushbench::server {

using json = nlohmann::json;

namespace {
/// A whole number as an int, out-of-range values kept out of range.
int whole(long long v) {
  return static_cast<int>(
      std::clamp<long long>(v, std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
}

json pose(const Pose2& X) { return {{"x", X.p.x}, {"y", X.p.y}, {"theta", X.theta}}; }

std::optional<double> opt_number(const json& j, const char* field) {
  if (!j.contains(field)) return std::nullopt;
  return number(j, field);
}

std::string text(const json& j, const char* field, size_t max_len = 200) {
  const json& v = j.at(field);
  if (!v.is_string()) throw CommandError(std::string(field) + ": must be a string", field);
  std::string s = v.get<std::string>();
  if (s.size() > max_len)
    throw CommandError(std::string(field) + ": longer than " + std::to_string(max_len), field);
  return s;
}

HttpResponse ok_json(const json& j, int status = 200) {
  HttpResponse r;
  r.status = status;
  r.body = j.dump();
  return r;
}
}  // namespace

json parse_object(const std::string& body) {
  if (body.find_first_not_of(" \t\r\n") == std::string::npos) return json::object();
  json j;
  try {
    j = json::parse(body);
  } catch (const json::exception& e) {
    // nlohmann's message names the byte; it carries no file names or user text beyond that.
    throw CommandError(std::string("malformed JSON: ") + e.what(), "");
  }
  if (!j.is_object()) throw CommandError("the body must be a JSON object", "");
  return j;
}

void only_fields(const json& j, std::initializer_list<const char*> allowed) {
  for (const auto& [key, value] : j.items()) {
    bool known = false;
    for (const char* a : allowed) known = known || key == a;
    if (!known) throw CommandError("unknown field '" + key + "'", key);
  }
}

double number(const json& j, const char* field) {
  const json& v = j.at(field);
  if (!v.is_number()) throw CommandError(std::string(field) + ": must be a number", field);
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw CommandError(std::string(field) + ": must be finite", field);
  return d;
}

int reply_status(const Reply& r) {
  switch (r.code) {
    case Reply::Code::kOk:
      return 200;
    case Reply::Code::kBadInput:
      return 400;
    case Reply::Code::kConflict:
      return 409;
    case Reply::Code::kUnprocessable:
      return 422;
    case Reply::Code::kShutdown:
      return 503;
  }
  return 500;
}

HttpResponse from_reply(const Reply& r, const char* command, bool starts_job) {
  if (!r.ok()) return error_response(reply_status(r), r.error, r.field);
  json j{{"ok", true}, {"command", command}};
  if (r.job) j["job"] = r.job;
  // A job was accepted and runs on: 202; a command done at once (stop, params): 200.
  return ok_json(j, starts_job ? 202 : 200);
}

namespace {

Command decode_goal(const json& j, const ViewGeometry& g) {
  Command c;
  c.kind = Command::Kind::kDeliver;
  only_fields(j, {"x", "y", "u", "v", "theta", "method", "tolerance", "coverage"});
  const bool metres = j.contains("x") || j.contains("y");
  const bool pixels = j.contains("u") || j.contains("v");
  if (metres == pixels)
    throw CommandError("give either x, y (table metres) or u, v (pixels of the view)", "x");
  if (metres) {
    if (!j.contains("x") || !j.contains("y"))
      throw CommandError("x and y: both are needed", j.contains("x") ? "y" : "x");
    c.goal = {number(j, "x"), number(j, "y")};
  } else {
    if (!j.contains("u") || !j.contains("v"))
      throw CommandError("u and v: both are needed", j.contains("u") ? "v" : "u");
    if (!(g.scale > 0)) throw CommandError("no view yet to map pixels onto the table", "u");
    const double u = number(j, "u"), v = number(j, "v");
    if (u < 0 || v < 0 || u > g.width || v > g.height)
      throw CommandError(
          "u, v: outside the " + std::to_string(g.width) + "x" + std::to_string(g.height) + " view",
          "u");
    c.goal = {(u - g.cx) / g.scale, (g.cy - v) / g.scale};
  }
  // The heading, as in /api/state's poses: radians in the table frame.
  if (j.contains("theta")) {
    const double theta = number(j, "theta");
    if (std::abs(theta) > 2 * kPi)
      throw CommandError("theta: the heading must be in [-2 pi, 2 pi] rad", "theta");
    c.goal_heading = wrap_angle(theta);
  }
  if (j.contains("method")) c.method = text(j, "method");
  // As deliver's flags: tolerance [POS_M, ANGLE_DEG], coverage C (the ranges are the engine's).
  if (j.contains("tolerance")) {
    const json& t = j.at("tolerance");
    if (!t.is_array() || t.size() != 2 || !t[0].is_number() || !t[1].is_number())
      throw CommandError("tolerance: must be [position m, heading degrees], e.g. [0.005, 1.5]",
                         "tolerance");
    c.tolerance.position = t[0].get<double>();
    c.tolerance.heading = t[1].get<double>();
  }
  if (j.contains("coverage")) c.tolerance.coverage = number(j, "coverage");
  return c;
}

bool flag(const json& j, const char* field) {
  if (!j[field].is_boolean())
    throw CommandError(std::string(field) + ": must be true or false", field);
  return j[field].get<bool>();
}

/// A whole number; its range is validate()'s.
int integer(const json& j, const char* field) {
  if (!j[field].is_number_integer())
    throw CommandError(std::string(field) + ": must be an integer", field);
  return whole(j[field].get<long long>());
}

Command decode_collect(const json& j) {
  Command c;
  c.kind = Command::Kind::kCollect;
  only_fields(j, {"samples", "evaluate", "active"});
  if (j.contains("samples")) c.samples = integer(j, "samples");
  if (j.contains("evaluate")) c.evaluate = flag(j, "evaluate");
  if (j.contains("active")) c.active = flag(j, "active");
  return c;
}

Command decode_reset(const json& j) {
  Command c;
  c.kind = Command::Kind::kReset;
  only_fields(j, {"start"});
  if (j.contains("start")) c.name = text(j, "start", 64);
  return c;
}

Command decode_asset(const json& j, Command::Kind kind) {
  Command c;
  c.kind = kind;
  only_fields(j, {"name"});
  if (!j.contains("name")) throw CommandError("name: required", "name");
  // Which names are assets is the session's rule (resolve_asset_name): never a path.
  c.name = text(j, "name", 100);
  return c;
}

Command decode_params(const json& j) {
  Command c;
  c.kind = Command::Kind::kParams;
  only_fields(j, {"k", "kw", "offset", "speed"});
  if (j.contains("k")) c.k = integer(j, "k");
  c.kw = opt_number(j, "kw");
  c.offset = opt_number(j, "offset");
  c.speed = opt_number(j, "speed");
  return c;
}

}  // namespace

Command decode_command(const std::string& path, const std::string& body, const ViewGeometry& g) {
  const json j = parse_object(body);
  try {
    if (path == "/api/goal") return decode_goal(j, g);
    if (path == "/api/collect") return decode_collect(j);
    if (path == "/api/reset") return decode_reset(j);
    if (path == "/api/object") return decode_asset(j, Command::Kind::kObject);
    if (path == "/api/scene") return decode_asset(j, Command::Kind::kScene);
    if (path == "/api/params") return decode_params(j);
    if (path == "/api/stop") {
      only_fields(j, {});
      Command c;
      c.kind = Command::Kind::kStop;
      return c;
    }
  } catch (const json::exception& e) {
    throw CommandError(std::string("bad command: ") + e.what(), "");
  }
  throw CommandError("no command at " + path, "");
}

std::string state_json(const SessionState& s, const ViewGeometry& g,
                       const std::vector<std::string>& objects,
                       const std::vector<std::string>& scenes, int viewers) {
  json results = json::array();
  for (const JobResult& r : s.results) {
    json e{{"job", r.job},
           {"kind", r.kind},
           {"outcome", r.outcome},
           {"time", r.time},
           {"pushes", r.pushes}};
    if (r.kind == "deliver") {
      e["goal"] = {r.goal.x, r.goal.y};
      e["final_error"] = r.final_error;
      e["time_limit"] = r.time_limit;
      if (r.way > 0.0) e["way"] = r.way, e["side_changes"] = r.side_changes;
      if (!r.why.empty()) e["why"] = r.why;
      if (r.goal_heading)
        e["goal_heading"] = *r.goal_heading, e["final_heading_error"] = r.final_heading_error;
      e["final_pose"] = {r.final_pose.p.x, r.final_pose.p.y, r.final_pose.theta * 180.0 / kPi};
      if (r.coverage >= 0.0) e["coverage"] = r.coverage, e["best_coverage"] = r.best_coverage;
      e["time_to_tolerance"] =
          r.time_to_tolerance < 0.0 ? json(nullptr) : json(r.time_to_tolerance);
      e["tolerance"] = {r.tolerance.position, r.tolerance.heading};
      if (r.tolerance.coverage) e["asked_coverage"] = *r.tolerance.coverage;
    }
    if (r.kind == "collect") e["samples"] = r.samples;
    results.push_back(e);
  }
  json j{
      {"scene", s.scene},
      {"object", s.object},
      {"start", s.start},
      {"tracker", s.tracker},
      {"table", {{"width", s.table_size.x}, {"height", s.table_size.y}}},
      {"time", s.sim_time},
      {"ticks", s.ticks},
      {"speed", s.speed},
      {"job", {{"name", s.job}, {"id", s.job_id}, {"phase", s.phase}, {"progress", s.progress}}},
      {"robot", pose(s.robot)},
      {"object_pose", pose(s.object_pose)},
      {"goal", !s.has_goal      ? json(nullptr)
               : s.goal_heading ? json{{"x", s.goal.x}, {"y", s.goal.y}, {"theta", *s.goal_heading}}
                                : json{{"x", s.goal.x}, {"y", s.goal.y}}},
      {"goal_tolerance",
       {{"position", s.goal_tolerance.position},
        {"heading", s.goal_tolerance.heading},
        {"coverage",
         s.goal_tolerance.coverage ? json(*s.goal_tolerance.coverage) : json(nullptr)}}},
      {"coverage", s.coverage ? json(*s.coverage) : json(nullptr)},
      {"goal_room", s.room_cells.empty() ? json(nullptr)
                                         : json{{"step", s.room_step},
                                                {"columns", s.room_columns},
                                                {"rows", s.room_rows},
                                                {"cells", s.room_cells}}},
      {"tracking",
       {{"robot_fresh", s.tracking.robot_fresh},
        {"object_fresh", s.tracking.object_fresh},
        {"robot_age", s.tracking.robot_age},
        {"object_age", s.tracking.object_age},
        {"deadman_stops", s.tracking.deadman_stops},
        {"deadman_time", s.tracking.deadman_time},
        {"lost", s.tracking.lost},
        {"rejections", s.tracking.rejections}}},
      {"strategy",
       {{"path", s.strategy_path},
        {"samples", s.samples},
        {"initial", s.initial},
        {"supplemental", s.supplemental},
        {"collection", s.collection}}},
      {"collect",
       {{"target", s.collect_target},
        {"queries", s.queries},
        {"in_a_row", s.in_a_row},
        {"success_curve", s.success_curve},
        {"curve_samples", s.curve_samples}}},
      {"params", {{"k", s.k}, {"kw", s.kw}, {"offset", s.offset}, {"speed", s.speed}}},
      {"results", results},
      {"engine",
       {{"deadline_misses", s.deadline_misses},
        {"max_lateness", s.max_lateness},
        {"period", s.period}}},
      {"view",
       {{"width", g.width}, {"height", g.height}, {"scale", g.scale}, {"cx", g.cx}, {"cy", g.cy}}},
      {"panels", json::parse(g.panels_json, nullptr, false)},
      {"objects", objects},
      {"scenes", scenes},
      {"starts", s.starts},
      {"viewers", viewers},
      {"last_event", s.last_event},
  };
  if (j["panels"].is_discarded()) j["panels"] = json::array();
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string events_json(const std::vector<SessionEvent>& events) {
  json a = json::array();
  for (const SessionEvent& e : events)
    a.push_back(
        {{"seq", e.seq}, {"time", e.sim_time}, {"kind", e.kind}, {"text", e.text}, {"job", e.job}});
  return a.dump(-1, ' ', false, json::error_handler_t::replace);
}

}  // namespace pushbench::server
