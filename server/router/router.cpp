#include "server/router/router.h"

#include <algorithm>

#include "engine/core/error.h"

namespace pushbench::server {

using json = nlohmann::json;

/// One request on its way through the router: the request, its path and its decoded query.
struct Router::Call {
  const HttpRequest& req;
  const std::string& path;
  const std::map<std::string, std::string>& query;
};

namespace {

HttpResponse ok_json(const json& j) {
  HttpResponse r;
  r.body = j.dump();
  return r;
}

HttpResponse method_not_allowed(const std::string& method, const std::string& path,
                                const std::string& allow) {
  HttpResponse r = error_response(
      405, method + " is not allowed on " + path + " (allowed: " + allow + ")", "method");
  r.headers.push_back({"Allow", allow});
  return r;
}

}  // namespace

const std::vector<Router::Route>& Router::routes() {
  // The API: each path with each method it answers, and the handler that answers it.
  static const std::vector<Route> table = {
      {"/api/state", "GET", &Router::get_state},
      {"/api/events", "GET", &Router::get_events},
      {"/api/frame.jpg", "GET", &Router::get_frame},
      {"/api/frame.png", "GET", &Router::get_frame},
      {"/api/stream.mjpg", "GET", &Router::upgrade},
      {"/ws", "GET", &Router::upgrade},
      {"/api/strategy", "GET", &Router::get_strategy},
      {"/api/strategy", "PUT", &Router::put_strategy},
      {"/api/ui", "POST", &Router::post_ui},
      // Commands: the body decodes to a Command (api_json.cpp, decode_command) for the session.
      {"/api/goal", "POST", &Router::post_command},
      {"/api/collect", "POST", &Router::post_command},
      {"/api/stop", "POST", &Router::post_command},
      {"/api/reset", "POST", &Router::post_command},
      {"/api/object", "POST", &Router::post_command},
      {"/api/scene", "POST", &Router::post_command},
      {"/api/params", "POST", &Router::post_command},
  };
  return table;
}

size_t body_limit_for(const std::string& method, const std::string& target,
                      const RouterOptions& o) {
  return method == "PUT" && split_target(target, nullptr) == "/api/strategy" ? o.max_strategy
                                                                             : o.max_body;
}

HttpResponse Router::handle(const HttpRequest& req) const {
  HttpResponse res;
  const auto what = escaped([&] { res = route(req); });
  if (!what) return res;
  // Details go to the server's log; the client learns only that it was not its fault.
  // The path without its query, which may hold the token.
  if (opt_.log_error)
    opt_.log_error(req.method + " " + split_target(req.target, nullptr) + ": " + *what);
  return error_response(500, "internal error: the request was not completed; the server goes on");
}

std::optional<HttpResponse> Router::admit(const HttpRequest& head) const {
  std::map<std::string, std::string> query;
  const std::string path = split_target(head.target, &query);
  if (path.empty() || path[0] != '/') return error_response(400, "bad request target", "target");
  return check_access(head, path, query);
}

HttpResponse Router::route(const HttpRequest& req) const {
  std::map<std::string, std::string> query;
  const std::string path = split_target(req.target, &query);
  if (path.empty() || path[0] != '/') return error_response(400, "bad request target", "target");
  if (const std::string* enc = header(req, "content-encoding"); enc && lower(*enc) != "identity")
    return error_response(
        415, "compressed request bodies are not accepted (Content-Encoding: " + *enc + ")",
        "content-encoding");
  const Call call{req, path, query};

  const Route* match = nullptr;
  std::string allow;  // the methods of a known path, for 405
  for (const Route& r : routes()) {
    if (path != r.path) continue;
    allow += (allow.empty() ? "" : ", ") + std::string(r.method);
    if (req.method == r.method) match = &r;
  }
  if (opt_.files.count(path)) {
    if (req.method != "GET") return method_not_allowed(req.method, path, "GET");
    return get_file(call);
  }
  if (allow.empty()) {
    // Unknown paths are not secret, but say nothing about the API before the token is checked.
    if (auto denied = check_access(req, path, query)) return *denied;
    return error_response(404, "no such resource: " + path, "path");
  }
  if (!match) return method_not_allowed(req.method, path, allow);
  if (auto denied = check_access(req, path, query)) return *denied;
  return (this->*(match->handler))(call);
}

HttpResponse Router::get_file(const Call& c) const {
  if (!header(c.req, "host")) return error_response(400, "missing Host header", "host");
  // The page logs in with ?token= and gets an HttpOnly cookie; the token leaves the address bar.
  if (c.path == "/" && !opt_.access.token.empty() && c.query.count("token")) {
    if (auto denied = check_access(c.req, c.path, c.query)) return *denied;
    HttpResponse r;
    r.status = 303;
    r.content_type = "text/plain";
    r.body = "logged in\n";
    r.headers.push_back({"Location", "/"});
    // The server's own token, which the check above found the query to hold: nothing of the
    // query reaches the header.
    r.headers.push_back({"Set-Cookie", token_cookie(opt_.access.port) + "=" + opt_.access.token +
                                           "; Path=/; HttpOnly; SameSite=Strict" +
                                           (opt_.access.tls ? "; Secure" : "")});
    return r;
  }
  if (auto denied = check_access(c.req, c.path, c.query)) {
    if (denied->status == 401 && c.path == "/") {
      denied->content_type = "text/html; charset=utf-8";
      denied->body =
          "<!doctype html><title>pushbench: token needed</title><h1>pushbench</h1><p>Open the "
          "URL that <code>pushbench serve</code> printed (it ends in "
          "<code>?token=...</code>).</p>";
    }
    return *denied;
  }
  HttpResponse r;
  r.content_type = mime_type(c.path);
  r.body = opt_.files.at(c.path);
  r.headers.push_back({"Cache-Control", "no-cache"});
  return r;
}

HttpResponse Router::upgrade(const Call& c) const {
  HttpResponse r;
  r.status = 101;
  r.upgrade = c.path == "/ws" ? Upgrade::kWebSocket : Upgrade::kMjpeg;
  return r;
}

HttpResponse Router::get_state(const Call&) const {
  HttpResponse r;
  r.body = state_json(backend_.state(), backend_.geometry(), backend_.objects(), backend_.scenes(),
                      backend_.viewers());
  r.headers.push_back({"Cache-Control", "no-store"});
  return r;
}

HttpResponse Router::get_events(const Call& c) const {
  long since = 0;
  if (auto q = c.query.find("since"); q != c.query.end()) {
    const std::string& v = q->second;
    if (v.empty() || v.size() > 18 || !std::all_of(v.begin(), v.end(), ::isdigit))
      return error_response(400, "since: must be a non-negative integer", "since");
    since = std::stol(v);
  }
  HttpResponse r;
  r.body = events_json(backend_.events_since(since));
  return r;
}

HttpResponse Router::get_frame(const Call& c) const {
  const bool jpg = c.path == "/api/frame.jpg";
  const std::shared_ptr<const std::string> f = jpg ? backend_.frame_jpeg() : backend_.frame_png();
  if (!f) return error_response(503, "no frame rendered yet; try again", "");
  HttpResponse r;
  r.content_type = jpg ? "image/jpeg" : "image/png";
  r.body = *f;
  r.headers.push_back({"Cache-Control", "no-store"});
  return r;
}

HttpResponse Router::get_strategy(const Call&) const {
  const auto st = backend_.strategy();
  HttpResponse r;
  r.content_type = "text/csv; charset=utf-8";
  r.body = st ? format_strategy(*st) : "";
  r.headers.push_back(
      {"Content-Disposition", "attachment; filename=\"" + backend_.state().object + ".csv\""});
  return r;
}

HttpResponse Router::put_strategy(const Call& c) const {
  PushStrategy st;
  try {
    st = parse_strategy(c.req.body, "PUT /api/strategy");
  } catch (const InputError& e) {
    return error_response(400, e.what(), "body");
  }
  Command cmd;
  cmd.kind = Command::Kind::kStrategy;
  cmd.strategy = std::make_shared<const PushStrategy>(std::move(st));
  return from_reply(backend_.submit(cmd), "strategy", true);
}

HttpResponse Router::post_ui(const Call& c) const {
  try {
    const json j = parse_object(c.req.body);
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

HttpResponse Router::post_command(const Call& c) const {
  Command cmd;
  try {
    cmd = decode_command(c.path, c.req.body, backend_.geometry());
  } catch (const CommandError& e) {
    return error_response(400, e.what(), e.field);
  }
  cmd.source = "api";
  const bool job = cmd.kind != Command::Kind::kStop && cmd.kind != Command::Kind::kParams;
  return from_reply(backend_.submit(cmd), command_name(cmd.kind), job);
}

}  // namespace pushbench::server
