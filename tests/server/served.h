// A running `pushbench serve` for the server's tests: an ephemeral port, the L-shape, no
// strategy, and requests to it with the test's token. States are waited for, never times.
#pragma once

#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "engine/core/clock.h"
#include "serve/serve_app.h"
#include "tests/server/http_client.h"
#include "tests/test_util.h"

namespace pushbench::serve {

namespace fs = std::filesystem;
using json = nlohmann::json;
using test::Resp;

/// The token every Served takes.
inline const std::string kToken = "test-token-0123456789";

/// A request to the server on `port`, with the token unless `auth` is false.
inline Resp request(int port, const std::string& method, const std::string& target,
                    const std::string& body = "", const std::vector<std::string>& headers = {},
                    bool auth = true) {
  return test::http_request(port, method, target, body, headers, auth ? kToken : "");
}

inline json body_json(const Resp& r) { return json::parse(r.body, nullptr, false); }

inline fs::path temp_dir(const std::string& name) { return test::fresh_temp_dir("server-" + name); }

/// A running `serve` on an ephemeral port with the L-shape and no strategy.
struct Served {
  explicit Served(double speed = 1.0, int max_viewers = 16, const std::string& object = "L-shape",
                  const MonotonicClock* engine_clock = nullptr,
                  const std::function<void(server::ServerOptions&)>& tweak = {}) {
    dir = temp_dir(object + std::to_string(speed));
    serve::ServeConfig c;
    c.session.object = object;
    c.session.clock = engine_clock;
    // On a clock the test moves, every tick is published: the ticks it waits for are the engine's.
    if (engine_clock) c.session.publish_period = 0.0;
    c.session.strategy_dir = dir.string();
    c.session.speed = speed;
    c.session.sync = false;
    c.server.port = 0;
    c.server.router.access.token = kToken;
    c.server.max_viewers = max_viewers;
    c.server.read_timeout = 2.0;
    if (tweak) tweak(c.server);
    app = std::make_unique<serve::ServeApp>(c);
    port = app->start();
    // The first frame is there before the tests look (a state, not a time).
    while (!app->frames().latest().jpeg) std::this_thread::yield();
  }
  ~Served() { app->stop(); }
  json state() { return body_json(request(port, "GET", "/api/state")); }
  /// Waits for a state, not a time: asks for it until `pred` holds (each answer is a round trip
  /// to the server, which paces the asking).
  template <class P>
  json until(P pred) {
    while (true) {
      json s = state();
      if (pred(s)) return s;
      std::this_thread::yield();
    }
  }
  fs::path dir;
  std::unique_ptr<serve::ServeApp> app;
  int port = 0;
};

}  // namespace pushbench::serve
