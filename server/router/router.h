// The command socket's request router, without sockets: plain requests in, plain responses out.
// Checks Host, Origin and the token, decodes the JSON commands and maps the engine's replies to
// HTTP statuses. The server (server.cpp) does the I/O; the fuzzer and the tests call this
// directly.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "engine/command/commands.h"

namespace pushbench::server {

/// A request as the transport read it. Header names are lower-case.
struct HttpRequest {
  std::string method;  // GET, POST, ...
  std::string target;  // path and query, as sent
  std::map<std::string, std::string> headers;
  std::string body;
};

/// What the server does with a response.
enum class Upgrade { kNone, kWebSocket, kMjpeg };

struct HttpResponse {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::vector<std::pair<std::string, std::string>>
      headers;                       // extra headers (Allow, Set-Cookie, ...)
  Upgrade upgrade = Upgrade::kNone;  // auth passed: hand the connection to a stream
};

/// The view's map from table metres to streamed pixels, and where the panels are.
struct ViewGeometry {
  int width = 0, height = 0;       // px of the streamed frames
  double scale = 0;                // px per m
  double cx = 0, cy = 0;           // pixel of W's origin (y down)
  std::string panels_json = "[]";  // widget rectangles as JSON
};

/// What the router needs from the rest of the program (the session, the frames, the panels).
class Backend {
 public:
  virtual ~Backend() = default;
  virtual Reply submit(Command c) = 0;
  virtual SessionState state() = 0;
  virtual std::vector<SessionEvent> events_since(long seq) = 0;
  virtual std::shared_ptr<const PushStrategy> strategy() = 0;
  virtual ViewGeometry geometry() = 0;
  /// The latest frame as JPEG or PNG bytes (nullptr: none yet).
  virtual std::shared_ptr<const std::string> frame_jpeg() = 0;
  virtual std::shared_ptr<const std::string> frame_png() = 0;
  /// Mouse state from the page for the ImGui panels (px of the streamed view).
  virtual void ui_input(double x, double y, int buttons, double wheel) = 0;
  virtual std::vector<std::string> objects() = 0;
  virtual std::vector<std::string> scenes() = 0;
  virtual int viewers() = 0;
};

struct RouterOptions {
  std::string token;                         // "" = no authentication (loopback only)
  std::set<std::string> hosts;               // allowed Host names (no port), lower-case
  int port = 0;                              // the bound port: Host must carry it
  std::map<std::string, std::string> files;  // static files by URL path ("/", "/app.js", ...)
  size_t max_body = 64 * 1024;               // bytes (the transport enforces it; for messages)
  size_t max_strategy = 16 * 1024 * 1024;
};

/// The body limit for a request with this method and target (bytes): the strategy upload is larger.
size_t body_limit_for(const std::string& method, const std::string& target, const RouterOptions& o);

/// Constant-time comparison of two secrets (time depends on the length of `expected` only).
bool same_secret(const std::string& given, const std::string& expected);

/// A JSON error body {"error": ..., "field": ...}.
std::string error_json(const std::string& error, const std::string& field = "");

/// Decodes a JSON command body for `path` into a Command; throws CommandError (400) naming the
/// field. Pixel goals are mapped through `geometry`.
struct CommandError : std::runtime_error {
  CommandError(const std::string& what, std::string f)
      : std::runtime_error(what), field(std::move(f)) {}
  std::string field;
};
Command decode_command(const std::string& path, const std::string& body,
                       const ViewGeometry& geometry);

/// The state as the JSON `/api/state` returns.
std::string state_json(const SessionState& s, const ViewGeometry& g,
                       const std::vector<std::string>& objects,
                       const std::vector<std::string>& scenes, int viewers);
std::string events_json(const std::vector<SessionEvent>& events);

class Router {
 public:
  Router(RouterOptions options, Backend& backend) : opt_(std::move(options)), backend_(backend) {}
  /// Never throws: a handler that throws answers 500 with a generic message.
  HttpResponse handle(const HttpRequest& req) const;
  const RouterOptions& options() const { return opt_; }

 private:
  HttpResponse route(const HttpRequest& req) const;
  std::optional<HttpResponse> check_access(const HttpRequest& req, const std::string& path,
                                           const std::map<std::string, std::string>& query) const;
  RouterOptions opt_;
  Backend& backend_;
};

/// Splits "path?a=1&b=2" into the path and its (percent-decoded) query.
std::string split_target(const std::string& target, std::map<std::string, std::string>* query);

}  // namespace pushbench::server
