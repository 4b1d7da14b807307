#include "server/router/router.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <nlohmann/json.hpp>

#include "engine/core/error.h"

namespace pushbench::server {

using json = nlohmann::json;

namespace {

constexpr const char* kCookie = "pushbench_token";

HttpResponse error(int status, const std::string& message, const std::string& field = "") {
  HttpResponse r;
  r.status = status;
  r.body = error_json(message, field);
  return r;
}

HttpResponse ok_json(const json& j, int status = 200) {
  HttpResponse r;
  r.status = status;
  r.body = j.dump();
  return r;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

const std::string* header(const HttpRequest& r, const std::string& name) {
  auto it = r.headers.find(name);
  return it == r.headers.end() ? nullptr : &it->second;
}

/// "host:port" -> host (lower-case, IPv6 brackets kept) and port (-1 when absent or bad).
std::pair<std::string, int> split_host(const std::string& hp) {
  std::string host = hp, port;
  if (!hp.empty() && hp[0] == '[') {
    const size_t close = hp.find(']');
    if (close == std::string::npos) return {"", -1};
    host = hp.substr(0, close + 1);
    if (close + 1 < hp.size()) {
      if (hp[close + 1] != ':') return {"", -1};
      port = hp.substr(close + 2);
    }
  } else if (const size_t colon = hp.rfind(':'); colon != std::string::npos) {
    host = hp.substr(0, colon);
    port = hp.substr(colon + 1);
  }
  int p = port.empty() ? 80 : -1;
  if (!port.empty() && port.size() <= 5 && std::all_of(port.begin(), port.end(), ::isdigit))
    p = std::stoi(port);
  return {lower(host), p};
}

std::string cookie_value(const std::string& cookies, const std::string& name) {
  size_t pos = 0;
  while (pos < cookies.size()) {
    size_t end = cookies.find(';', pos);
    if (end == std::string::npos) end = cookies.size();
    std::string item = cookies.substr(pos, end - pos);
    const size_t b = item.find_first_not_of(' ');
    item = b == std::string::npos ? "" : item.substr(b);
    if (item.rfind(name + "=", 0) == 0) return item.substr(name.size() + 1);
    pos = end + 1;
  }
  return "";
}

int hex(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::string percent_decode(const std::string& s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && hex(s[i + 1]) >= 0 && hex(s[i + 2]) >= 0) {
      out += static_cast<char>(hex(s[i + 1]) * 16 + hex(s[i + 2]));
      i += 2;
    } else {
      out += s[i] == '+' ? ' ' : s[i];
    }
  }
  return out;
}

json pose(const Pose2& X) { return {{"x", X.p.x}, {"y", X.p.y}, {"theta", X.theta}}; }

/// A JSON object body; an empty body is an empty object.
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
  if (!r.ok()) return error(reply_status(r), r.error, r.field);
  json j{{"ok", true}, {"command", command}};
  if (r.job) j["job"] = r.job;
  // A job was accepted and runs on: 202; a command done at once (stop, params): 200.
  return ok_json(j, starts_job ? 202 : 200);
}

/// Only names the page's own files may have: no path tricks reach the disk (files are cached).
const char* mime(const std::string& path) {
  auto ends = [&](const char* e) {
    const std::string s(e);
    return path.size() >= s.size() && path.compare(path.size() - s.size(), s.size(), s) == 0;
  };
  if (ends(".js")) return "text/javascript; charset=utf-8";
  if (ends(".css")) return "text/css; charset=utf-8";
  if (ends(".svg")) return "image/svg+xml";
  if (ends(".png")) return "image/png";
  return "text/html; charset=utf-8";
}

struct RouteInfo {
  const char* path;
  const char* allow;  // methods, for 405
};
constexpr RouteInfo kRoutes[] = {
    {"/api/state", "GET"},     {"/api/events", "GET"},      {"/api/frame.jpg", "GET"},
    {"/api/frame.png", "GET"}, {"/api/stream.mjpg", "GET"}, {"/ws", "GET"},
    {"/api/goal", "POST"},     {"/api/collect", "POST"},    {"/api/stop", "POST"},
    {"/api/reset", "POST"},    {"/api/object", "POST"},     {"/api/scene", "POST"},
    {"/api/params", "POST"},   {"/api/ui", "POST"},         {"/api/strategy", "GET, PUT"},
};

}  // namespace

std::string split_target(const std::string& target, std::map<std::string, std::string>* query) {
  const size_t q = target.find('?');
  const std::string path = target.substr(0, q);
  if (query && q != std::string::npos) {
    const std::string qs = target.substr(q + 1);
    size_t pos = 0;
    while (pos <= qs.size()) {
      size_t amp = qs.find('&', pos);
      if (amp == std::string::npos) amp = qs.size();
      const std::string item = qs.substr(pos, amp - pos);
      const size_t eq = item.find('=');
      if (!item.empty())
        (*query)[percent_decode(item.substr(0, eq))] =
            eq == std::string::npos ? "" : percent_decode(item.substr(eq + 1));
      pos = amp + 1;
    }
  }
  return path;
}

size_t body_limit_for(const std::string& method, const std::string& target,
                      const RouterOptions& o) {
  return method == "PUT" && split_target(target, nullptr) == "/api/strategy" ? o.max_strategy
                                                                             : o.max_body;
}

bool same_secret(const std::string& given, const std::string& expected) {
  // Every byte of `expected` is compared whatever `given` is; only the length leaks.
  unsigned diff = given.size() != expected.size();
  for (size_t i = 0; i < expected.size(); ++i) {
    const unsigned char g = i < given.size() ? static_cast<unsigned char>(given[i]) : 0;
    diff |= g ^ static_cast<unsigned char>(expected[i]);
  }
  return diff == 0;
}

std::string error_json(const std::string& message, const std::string& field) {
  json j{{"error", message}};
  if (!field.empty()) j["field"] = field;
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

Command decode_command(const std::string& path, const std::string& body, const ViewGeometry& g) {
  const json j = parse_object(body);
  Command c;
  try {
    if (path == "/api/goal") {
      c.kind = Command::Kind::kDeliver;
      only_fields(j, {"x", "y", "u", "v", "theta", "method"});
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
          throw CommandError("u, v: outside the " + std::to_string(g.width) + "x" +
                                 std::to_string(g.height) + " view",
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
    } else if (path == "/api/collect") {
      c.kind = Command::Kind::kCollect;
      only_fields(j, {"samples", "evaluate", "active"});
      if (j.contains("samples")) {
        if (!j["samples"].is_number_integer())
          throw CommandError("samples: must be an integer", "samples");
        const long long n = j["samples"].get<long long>();
        if (n < 1 || n > 100000) throw CommandError("samples: must be in [1, 100000]", "samples");
        c.samples = static_cast<int>(n);
      }
      if (j.contains("evaluate")) {
        if (!j["evaluate"].is_boolean())
          throw CommandError("evaluate: must be true or false", "evaluate");
        c.evaluate = j["evaluate"].get<bool>();
      }
      if (j.contains("active")) {
        if (!j["active"].is_boolean())
          throw CommandError("active: must be true or false", "active");
        c.active = j["active"].get<bool>();
      }
    } else if (path == "/api/stop") {
      c.kind = Command::Kind::kStop;
      only_fields(j, {});
    } else if (path == "/api/reset") {
      c.kind = Command::Kind::kReset;
      only_fields(j, {"start"});
      if (j.contains("start")) c.name = text(j, "start", 64);
    } else if (path == "/api/object" || path == "/api/scene") {
      c.kind = path == "/api/object" ? Command::Kind::kObject : Command::Kind::kScene;
      only_fields(j, {"name"});
      if (!j.contains("name")) throw CommandError("name: required", "name");
      c.name = text(j, "name", 100);
      // Asset names only: a path would let a page read any JSON file of the machine.
      if (c.name.empty() || c.name.find_first_of("/\\") != std::string::npos || c.name[0] == '.')
        throw CommandError("name: must be an asset name (see /api/state: objects, scenes)", "name");
    } else if (path == "/api/params") {
      c.kind = Command::Kind::kParams;
      only_fields(j, {"k", "kw", "offset", "speed"});
      if (j.contains("k")) {
        if (!j["k"].is_number_integer()) throw CommandError("k: must be an integer", "k");
        const long long k = j["k"].get<long long>();
        if (k < 1 || k > 15) throw CommandError("k: must be in [1, 15]", "k");
        c.k = static_cast<int>(k);
      }
      c.kw = opt_number(j, "kw");
      c.offset = opt_number(j, "offset");
      c.speed = opt_number(j, "speed");
    } else {
      throw CommandError("no command at " + path, "");
    }
  } catch (const json::exception& e) {
    throw CommandError(std::string("bad command: ") + e.what(), "");
  }
  return c;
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
      if (r.goal_heading)
        e["goal_heading"] = *r.goal_heading, e["final_heading_error"] = r.final_heading_error;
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

HttpResponse Router::handle(const HttpRequest& req) const {
  try {
    return route(req);
  } catch (...) {
    // Details stay in the server's log; the client learns only that it was not its fault.
    return error(500, "internal error: the request was not completed; the server goes on");
  }
}

std::optional<HttpResponse> Router::check_access(
    const HttpRequest& req, const std::string& path,
    const std::map<std::string, std::string>& query) const {
  // DNS rebinding: a page on another name that resolves here must not reach the API.
  const std::string* host = header(req, "host");
  if (!host) return error(400, "missing Host header", "host");
  const auto [name, port] = split_host(*host);
  if (port != opt_.port || !opt_.hosts.count(name))
    return error(403, "Host '" + *host + "' is not a name of this server", "host");
  // Cross-site requests: the browser names the page that sent them.
  const bool command = req.method != "GET" && req.method != "HEAD";
  if (const std::string* origin = header(req, "origin"); origin && (command || path == "/ws")) {
    const std::string o = lower(*origin);
    bool same = false;
    if (o.rfind("http://", 0) == 0) {
      const auto [oname, oport] = split_host(o.substr(7));
      same = oport == opt_.port && opt_.hosts.count(oname);
    }
    if (!same) return error(403, "Origin '" + *origin + "' is not this server's page", "origin");
  }
  if (opt_.token.empty()) return std::nullopt;
  std::string given;
  if (const std::string* auth = header(req, "authorization")) {
    if (auth->rfind("Bearer ", 0) != 0)
      return error(401, "Authorization: expected 'Bearer TOKEN'", "authorization");
    given = auth->substr(7);
  } else if (auto q = query.find("token"); q != query.end()) {
    given = q->second;
  } else if (const std::string* cookies = header(req, "cookie")) {
    given = cookie_value(*cookies, kCookie);
  }
  if (given.empty())
    return error(
        401,
        "a token is needed: open the URL the server printed, or send 'Authorization: Bearer TOKEN'",
        "token");
  if (!same_secret(given, opt_.token)) return error(403, "wrong token", "token");
  return std::nullopt;
}

HttpResponse Router::route(const HttpRequest& req) const {
  std::map<std::string, std::string> query;
  const std::string path = split_target(req.target, &query);
  if (path.empty() || path[0] != '/') return error(400, "bad request target", "target");
  if (const std::string* enc = header(req, "content-encoding"); enc && lower(*enc) != "identity")
    return error(415, "compressed request bodies are not accepted (Content-Encoding: " + *enc + ")",
                 "content-encoding");

  // Known path, wrong method: 405 with Allow.
  const RouteInfo* info = nullptr;
  for (const RouteInfo& r : kRoutes)
    if (path == r.path) info = &r;
  const bool file = opt_.files.count(path) > 0;
  if (!info && !file) {
    // Unknown paths are not secret, but say nothing about the API before the token is checked.
    if (auto denied = check_access(req, path, query)) return *denied;
    return error(404, "no such resource: " + path, "path");
  }
  const std::string allow = info ? info->allow : "GET";
  const bool allowed = allow.find(req.method) != std::string::npos && !req.method.empty();
  if (!allowed) {
    HttpResponse r = error(
        405, req.method + " is not allowed on " + path + " (allowed: " + allow + ")", "method");
    r.headers.push_back({"Allow", allow});
    return r;
  }

  // The page logs in with ?token= and gets an HttpOnly cookie; the token leaves the address bar.
  if (file) {
    const std::string* host = header(req, "host");
    if (!host) return error(400, "missing Host header", "host");
    if (path == "/" && !opt_.token.empty() && query.count("token")) {
      if (auto denied = check_access(req, path, query)) return *denied;
      HttpResponse r;
      r.status = 303;
      r.content_type = "text/plain";
      r.body = "logged in\n";
      r.headers.push_back({"Location", "/"});
      r.headers.push_back({"Set-Cookie", std::string(kCookie) + "=" + query.at("token") +
                                             "; Path=/; HttpOnly; SameSite=Strict"});
      return r;
    }
    if (auto denied = check_access(req, path, query)) {
      if (denied->status == 401 && path == "/") {
        denied->content_type = "text/html; charset=utf-8";
        denied->body =
            "<!doctype html><title>pushbench: token needed</title><h1>pushbench</h1><p>Open the "
            "URL that "
            "<code>pushbench serve</code> printed (it ends in <code>?token=...</code>).</p>";
      }
      return *denied;
    }
    HttpResponse r;
    r.content_type = mime(path);
    r.body = opt_.files.at(path);
    r.headers.push_back({"Cache-Control", "no-cache"});
    return r;
  }
  if (auto denied = check_access(req, path, query)) return *denied;

  if (path == "/ws" || path == "/api/stream.mjpg") {
    HttpResponse r;
    r.status = 101;
    r.upgrade = path == "/ws" ? Upgrade::kWebSocket : Upgrade::kMjpeg;
    return r;
  }
  if (path == "/api/state") {
    HttpResponse r;
    r.body = state_json(backend_.state(), backend_.geometry(), backend_.objects(),
                        backend_.scenes(), backend_.viewers());
    r.headers.push_back({"Cache-Control", "no-store"});
    return r;
  }
  if (path == "/api/events") {
    long since = 0;
    if (auto q = query.find("since"); q != query.end()) {
      const std::string& v = q->second;
      if (v.empty() || v.size() > 18 || !std::all_of(v.begin(), v.end(), ::isdigit))
        return error(400, "since: must be a non-negative integer", "since");
      since = std::stol(v);
    }
    HttpResponse r;
    r.body = events_json(backend_.events_since(since));
    return r;
  }
  if (path == "/api/frame.jpg" || path == "/api/frame.png") {
    const bool jpg = path == "/api/frame.jpg";
    const std::shared_ptr<const std::string> f = jpg ? backend_.frame_jpeg() : backend_.frame_png();
    if (!f) return error(503, "no frame rendered yet; try again", "");
    HttpResponse r;
    r.content_type = jpg ? "image/jpeg" : "image/png";
    r.body = *f;
    r.headers.push_back({"Cache-Control", "no-store"});
    return r;
  }
  if (path == "/api/strategy") {
    if (req.method == "GET") {
      const auto st = backend_.strategy();
      HttpResponse r;
      r.content_type = "text/csv; charset=utf-8";
      r.body = st ? format_strategy(*st) : "";
      r.headers.push_back(
          {"Content-Disposition", "attachment; filename=\"" + backend_.state().object + ".csv\""});
      return r;
    }
    PushStrategy st;
    try {
      st = parse_strategy(req.body, "PUT /api/strategy");
    } catch (const InputError& e) {
      return error(400, e.what(), "body");
    }
    Command c;
    c.kind = Command::Kind::kStrategy;
    c.strategy = std::make_shared<const PushStrategy>(std::move(st));
    return from_reply(backend_.submit(c), "strategy", true);
  }
  if (path == "/api/ui") {
    try {
      const json j = parse_object(req.body);
      only_fields(j, {"x", "y", "buttons", "wheel"});
      const double x = j.contains("x") ? number(j, "x") : -1,
                   y = j.contains("y") ? number(j, "y") : -1;
      int buttons = 0;
      if (j.contains("buttons")) {
        if (!j["buttons"].is_number_integer())
          throw CommandError("buttons: must be an integer bit mask", "buttons");
        const long long b = j["buttons"].get<long long>();
        if (b < 0 || b > 7)
          throw CommandError("buttons: must be in [0, 7] (1 left, 2 right, 4 middle)", "buttons");
        buttons = static_cast<int>(b);
      }
      const double wheel = j.contains("wheel") ? std::clamp(number(j, "wheel"), -10.0, 10.0) : 0.0;
      backend_.ui_input(x, y, buttons, wheel);
    } catch (const CommandError& e) {
      return error(400, e.what(), e.field);
    }
    return ok_json({{"ok", true}});
  }
  // The commands.
  Command c;
  try {
    c = decode_command(path, req.body, backend_.geometry());
  } catch (const CommandError& e) {
    return error(400, e.what(), e.field);
  }
  c.source = "api";
  const bool job = c.kind != Command::Kind::kStop && c.kind != Command::Kind::kParams;
  return from_reply(backend_.submit(c), command_name(c.kind), job);
}

}  // namespace pushbench::server
