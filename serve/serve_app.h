// `pushbench serve` as an object: the session (engine thread), the workbench view (render
// thread) and the command socket (I/O threads), started and stopped together. The CLI and the
// API tests build the same thing.
#pragma once

#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "engine/session/session.h"
#include "serve/workbench.h"
#include "server/net/frame_hub.h"
#include "server/net/server.h"

namespace pushbench::serve {

struct ServeConfig {
  SessionOptions session;
  WorkbenchOptions view;
  server::ServerOptions server;
  int engine_nice = -5;  // the control loop before everything else (needs root; ignored otherwise)
  // Told once, from the failing thread, when the engine, the view or the I/O ends by an error:
  // the robot has been told to stop and the socket stops accepting; the caller is to stop()
  // and exit non-zero.
  std::function<void(const std::string&)> on_failure;
};

class ServeApp {
 public:
  /// Loads the scene, object, strategy and page; throws InputError naming what is wrong.
  explicit ServeApp(ServeConfig config);
  ~ServeApp();
  /// Listens, starts the engine, the view and the I/O; returns the port.
  int start();
  /// Stops the robot and the job first (the strategy file is finished), then the view and the
  /// socket. Idempotent.
  void stop();
  /// The URL to open (with the token when there is one).
  std::string url() const;
  /// Why a thread ended by an error, if one did.
  std::optional<std::string> failure() const;
  Session& session() { return *session_; }
  Workbench& workbench() { return *workbench_; }
  server::Server& server() { return *server_; }
  server::FrameHub& frames() { return hub_; }

 private:
  class Backend;
  ServeConfig cfg_;
  std::unique_ptr<Session> session_;
  server::FrameHub hub_;
  std::unique_ptr<Workbench> workbench_;
  std::unique_ptr<Backend> backend_;
  std::unique_ptr<server::Server> server_;
  std::thread engine_, io_;
  mutable std::mutex failure_mu_;
  std::optional<std::string> failure_;
  /// A thread ended by an error: the socket stops accepting and the caller is told.
  void fail(const std::string& why);
  int port_ = 0;
  bool started_ = false, stopped_ = false;
};

/// The page's files from `dir` (index.html, app.js, style.css) by URL path.
std::map<std::string, std::string> web_files(const std::string& dir);
/// Names of the assets of a kind ("objects", "scenes"), sorted.
std::vector<std::string> asset_names(const std::string& kind);

}  // namespace pushbench::serve
