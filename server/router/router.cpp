#include "server/router/router.h"

#include <algorithm>

#include "engine/core/error.h"

namespace pushbench::server {

using json = nlohmann::json;

namespace {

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

HttpResponse ok_json(const json& j) {
  HttpResponse r;
  r.body = j.dump();
  return r;
}

}  // namespace

size_t body_limit_for(const std::string& method, const std::string& target,
                      const RouterOptions& o) {
  return method == "PUT" && split_target(target, nullptr) == "/api/strategy" ? o.max_strategy
                                                                             : o.max_body;
}

HttpResponse Router::handle(const HttpRequest& req) const {
  try {
    return route(req);
  } catch (...) {
    // Details stay in the server's log; the client learns only that it was not its fault.
    return error_response(500, "internal error: the request was not completed; the server goes on");
  }
}

HttpResponse Router::route(const HttpRequest& req) const {
  std::map<std::string, std::string> query;
  const std::string path = split_target(req.target, &query);
  if (path.empty() || path[0] != '/') return error_response(400, "bad request target", "target");
  if (const std::string* enc = header(req, "content-encoding"); enc && lower(*enc) != "identity")
    return error_response(
        415, "compressed request bodies are not accepted (Content-Encoding: " + *enc + ")",
        "content-encoding");

  // Known path, wrong method: 405 with Allow.
  const RouteInfo* info = nullptr;
  for (const RouteInfo& r : kRoutes)
    if (path == r.path) info = &r;
  const bool file = opt_.files.count(path) > 0;
  if (!info && !file) {
    // Unknown paths are not secret, but say nothing about the API before the token is checked.
    if (auto denied = check_access(req, path, query)) return *denied;
    return error_response(404, "no such resource: " + path, "path");
  }
  const std::string allow = info ? info->allow : "GET";
  const bool allowed = allow.find(req.method) != std::string::npos && !req.method.empty();
  if (!allowed) {
    HttpResponse r = error_response(
        405, req.method + " is not allowed on " + path + " (allowed: " + allow + ")", "method");
    r.headers.push_back({"Allow", allow});
    return r;
  }

  // The page logs in with ?token= and gets an HttpOnly cookie; the token leaves the address bar.
  if (file) {
    const std::string* host = header(req, "host");
    if (!host) return error_response(400, "missing Host header", "host");
    if (path == "/" && !opt_.access.token.empty() && query.count("token")) {
      if (auto denied = check_access(req, path, query)) return *denied;
      HttpResponse r;
      r.status = 303;
      r.content_type = "text/plain";
      r.body = "logged in\n";
      r.headers.push_back({"Location", "/"});
      r.headers.push_back({"Set-Cookie", std::string(kTokenCookie) + "=" + query.at("token") +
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
    r.content_type = mime_type(path);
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
        return error_response(400, "since: must be a non-negative integer", "since");
      since = std::stol(v);
    }
    HttpResponse r;
    r.body = events_json(backend_.events_since(since));
    return r;
  }
  if (path == "/api/frame.jpg" || path == "/api/frame.png") {
    const bool jpg = path == "/api/frame.jpg";
    const std::shared_ptr<const std::string> f = jpg ? backend_.frame_jpeg() : backend_.frame_png();
    if (!f) return error_response(503, "no frame rendered yet; try again", "");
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
      return error_response(400, e.what(), "body");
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
      return error_response(400, e.what(), e.field);
    }
    return ok_json({{"ok", true}});
  }
  // The commands.
  Command c;
  try {
    c = decode_command(path, req.body, backend_.geometry());
  } catch (const CommandError& e) {
    return error_response(400, e.what(), e.field);
  }
  c.source = "api";
  const bool job = c.kind != Command::Kind::kStop && c.kind != Command::Kind::kParams;
  return from_reply(backend_.submit(c), command_name(c.kind), job);
}

}  // namespace pushbench::server
