// The command socket's request router, without sockets: plain requests in, plain responses out.
// The route table: each path's methods and handler; access (access.h) before anything of the
// API is said; the API's JSON (api_json.h); the engine's replies as statuses. The server
// (server/net) does the I/O; the fuzzer and the tests call this directly.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "server/router/access.h"
#include "server/router/api_json.h"
#include "server/router/http.h"

namespace pushbench::server {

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
  AccessRules access;                        // token, Host names, port
  std::map<std::string, std::string> files;  // static files by URL path ("/", "/app.js", ...)
  size_t max_body = 64 * 1024;               // bytes (the transport enforces it; for messages)
  size_t max_strategy = 16 * 1024 * 1024;
  // Where a handler's failure is told (the answer says only that it failed); none: untold.
  std::function<void(const std::string&)> log_error;
};

/// The body limit for a request with this method and target (bytes): the strategy upload is larger.
size_t body_limit_for(const std::string& method, const std::string& target, const RouterOptions& o);

class Router {
 public:
  Router(RouterOptions options, Backend& backend) : opt_(std::move(options)), backend_(backend) {}
  /// Never throws: a handler that throws answers 500 with a generic message.
  HttpResponse handle(const HttpRequest& req) const;
  /// The refusal of a request known by its head alone (Host, Origin, token: the checks handle()
  /// makes), so that a stranger's body is never read; nothing when it may go on.
  std::optional<HttpResponse> admit(const HttpRequest& head) const;
  const RouterOptions& options() const { return opt_; }

 private:
  struct Call;
  using Handler = HttpResponse (Router::*)(const Call&) const;
  /// One row of the route table: a path, one method it answers, and the handler.
  struct Route {
    const char* path;
    const char* method;
    Handler handler;
  };
  /// The route table (router.cpp): every path of the API and its handlers.
  static const std::vector<Route>& routes();

  HttpResponse route(const HttpRequest& req) const;
  std::optional<HttpResponse> check_access(const HttpRequest& req, const std::string& path,
                                           const std::map<std::string, std::string>& query) const {
    return server::check_access(opt_.access, req, path, query);
  }
  HttpResponse get_file(const Call& c) const;
  HttpResponse upgrade(const Call& c) const;
  HttpResponse get_state(const Call& c) const;
  HttpResponse get_events(const Call& c) const;
  HttpResponse get_frame(const Call& c) const;
  HttpResponse get_strategy(const Call& c) const;
  HttpResponse put_strategy(const Call& c) const;
  HttpResponse post_ui(const Call& c) const;
  /// The commands: decode_command (api_json.cpp) turns the body into a Command for the session.
  HttpResponse post_command(const Call& c) const;

  RouterOptions opt_;
  Backend& backend_;
};

}  // namespace pushbench::server
