// The router without sockets: the route table (each path's methods, 405 with Allow, the token
// before anything of the API is said), each command's body decoded or refused naming its field,
// and a backend that throws answering 500 without its internals.
#include "server/router/router.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <stdexcept>

#include "tests/server/null_backend.h"

namespace pushbench::server {
namespace {

using json = nlohmann::json;

/// A backend that records the commands it is given and accepts them all.
struct RecordingBackend : Backend {
  std::vector<Command> submitted;
  Reply submit(Command c) override {
    submitted.push_back(c);
    Reply r;
    r.job = 7;
    return r;
  }
  SessionState state() override {
    SessionState s;
    s.object = "L-shape";
    return s;
  }
  std::vector<SessionEvent> events_since(long) override { return {}; }
  std::shared_ptr<const PushStrategy> strategy() override { return nullptr; }
  ViewGeometry geometry() override { return {1000, 500, 500.0, 500.0, 250.0, "[]"}; }
  std::shared_ptr<const std::string> frame_jpeg() override { return nullptr; }
  std::shared_ptr<const std::string> frame_png() override {
    return std::make_shared<const std::string>("png");
  }
  void ui_input(double, double, int, double) override {}
  std::vector<std::string> objects() override { return {"L-shape"}; }
  std::vector<std::string> scenes() override { return {"default"}; }
  int viewers() override { return 0; }
};

constexpr const char* kToken = "router-test-token";

struct Routed {
  RecordingBackend backend;
  Router router{[] {
                  RouterOptions o;
                  o.access.port = 8080;
                  o.access.hosts = {"127.0.0.1"};
                  o.access.token = kToken;
                  o.files["/"] = "<!doctype html>";
                  return o;
                }(),
                backend};
  HttpResponse send(const std::string& method, const std::string& target,
                    const std::string& body = "", bool auth = true) {
    HttpRequest r{method, target, {{"host", "127.0.0.1:8080"}}, body};
    if (auth) r.headers["authorization"] = std::string("Bearer ") + kToken;
    return router.handle(r);
  }
};

std::string allow_of(const HttpResponse& r) {
  for (const auto& [k, v] : r.headers)
    if (k == "Allow") return v;
  return "";
}

TEST(Router, EachPathAnswersItsMethodsAndNamesThemOtherwise) {
  Routed t;
  EXPECT_EQ(t.send("GET", "/api/state").status, 200);
  EXPECT_EQ(t.send("GET", "/api/frame.png").status, 200);
  EXPECT_EQ(t.send("GET", "/api/frame.jpg").status, 503);  // no frame yet
  EXPECT_EQ(t.send("GET", "/api/strategy").status, 200);
  const HttpResponse post_state = t.send("POST", "/api/state", "{}");
  EXPECT_EQ(post_state.status, 405);
  EXPECT_EQ(allow_of(post_state), "GET");
  // A path with two methods lists both; a method that is a part of one is not it.
  const HttpResponse del = t.send("DELETE", "/api/strategy");
  EXPECT_EQ(del.status, 405);
  EXPECT_EQ(allow_of(del), "GET, PUT");
  EXPECT_EQ(t.send("PU", "/api/strategy", "x").status, 405);
  EXPECT_EQ(t.send("GE", "/api/state").status, 405);
  EXPECT_EQ(t.send("GET", "/api/goal").status, 405);
  EXPECT_EQ(allow_of(t.send("GET", "/api/goal")), "POST");
  EXPECT_EQ(t.send("POST", "/", "").status, 405);
  EXPECT_EQ(t.send("GET", "/nowhere").status, 404);
  // The token is asked before anything of the API is said, 404 included.
  EXPECT_EQ(t.send("GET", "/nowhere", "", false).status, 401);
  EXPECT_EQ(t.send("GET", "/api/state", "", false).status, 401);
  EXPECT_TRUE(t.backend.submitted.empty());
}

TEST(Router, StreamsAreHandedToTheServerAfterTheChecks) {
  Routed t;
  EXPECT_EQ(t.send("GET", "/ws").upgrade, Upgrade::kWebSocket);
  EXPECT_EQ(t.send("GET", "/api/stream.mjpg").upgrade, Upgrade::kMjpeg);
  EXPECT_EQ(t.send("GET", "/ws", "", false).upgrade, Upgrade::kNone);
}

TEST(Router, TheGoalRouteDecodesMetresPixelsAndAHeading) {
  Routed t;
  const HttpResponse r = t.send("POST", "/api/goal", R"({"x": 0.2, "y": -0.1, "theta": 1.0})");
  EXPECT_EQ(r.status, 202) << r.body;
  EXPECT_EQ(json::parse(r.body)["job"], 7);
  ASSERT_EQ(t.backend.submitted.size(), 1u);
  const Command& c = t.backend.submitted[0];
  EXPECT_EQ(c.kind, Command::Kind::kDeliver);
  EXPECT_EQ(c.source, "api");
  EXPECT_DOUBLE_EQ(c.goal.x, 0.2);
  EXPECT_DOUBLE_EQ(c.goal.y, -0.1);
  ASSERT_TRUE(c.goal_heading);
  EXPECT_DOUBLE_EQ(*c.goal_heading, 1.0);
  // Pixels of the view: (u - cx) / scale, (cy - v) / scale.
  EXPECT_EQ(t.send("POST", "/api/goal", R"({"u": 600, "v": 200})").status, 202);
  EXPECT_DOUBLE_EQ(t.backend.submitted[1].goal.x, 0.2);
  EXPECT_DOUBLE_EQ(t.backend.submitted[1].goal.y, 0.1);
  // Errors name the field.
  for (const auto& [body, field] : std::vector<std::pair<std::string, std::string>>{
           {R"({"x": 0.2})", "y"},
           {R"({"x": 0.2, "y": 0, "u": 3})", "x"},
           {R"({"u": 2000, "v": 0})", "u"},
           {R"({"x": 0, "y": 0, "theta": 9})", "theta"},
           {R"({"x": 0, "y": 0, "speed": 1})", "speed"},
           {R"({"x": "0", "y": 0})", "x"},
           {R"({"x": 0, "y": 0, "tolerance": 0.005})", "tolerance"},
           {R"({"x": 0, "y": 0, "tolerance": [0.005]})", "tolerance"},
           {R"({"x": 0, "y": 0, "tolerance": ["a", 1]})", "tolerance"},
           {R"({"x": 0, "y": 0, "theta": 1, "coverage": "0.95"})", "coverage"}}) {
    const HttpResponse bad = t.send("POST", "/api/goal", body);
    EXPECT_EQ(bad.status, 400) << body;
    EXPECT_EQ(json::parse(bad.body)["field"], field) << body;
  }
  EXPECT_EQ(t.backend.submitted.size(), 2u);
  // A tolerance as deliver's flag gives it, and a coverage; their ranges are the engine's.
  EXPECT_EQ(
      t.send("POST", "/api/goal",
             R"({"x": 0.2, "y": 0, "theta": 0.5, "tolerance": [0.005, 1.5], "coverage": 0.97})")
          .status,
      202);
  ASSERT_EQ(t.backend.submitted.size(), 3u);
  const GoalTolerance& tol = t.backend.submitted[2].tolerance;
  EXPECT_DOUBLE_EQ(tol.position, 0.005);
  EXPECT_DOUBLE_EQ(tol.heading, 1.5);
  ASSERT_TRUE(tol.coverage);
  EXPECT_DOUBLE_EQ(*tol.coverage, 0.97);
  EXPECT_TRUE(GoalTolerance{}.paper());
  EXPECT_TRUE(t.backend.submitted[1].tolerance.paper()) << "none given: the paper's rule";
}

TEST(Router, EveryCommandRouteDecodesItsFields) {
  Routed t;
  EXPECT_EQ(t.send("POST", "/api/collect", R"({"samples": 50, "active": true})").status, 202);
  EXPECT_EQ(t.send("POST", "/api/reset", R"({"start": "left"})").status, 202);
  EXPECT_EQ(t.send("POST", "/api/object", R"({"name": "disk"})").status, 202);
  EXPECT_EQ(t.send("POST", "/api/scene", R"({"name": "fig10"})").status, 202);
  EXPECT_EQ(t.send("POST", "/api/params", R"({"k": 3, "kw": 0.02})").status, 200);
  EXPECT_EQ(t.send("POST", "/api/stop", "").status, 200);
  ASSERT_EQ(t.backend.submitted.size(), 6u);
  const auto& s = t.backend.submitted;
  EXPECT_EQ(s[0].kind, Command::Kind::kCollect);
  EXPECT_EQ(s[0].samples, 50);
  EXPECT_TRUE(s[0].active);
  EXPECT_EQ(s[1].kind, Command::Kind::kReset);
  EXPECT_EQ(s[1].name, "left");
  EXPECT_EQ(s[2].kind, Command::Kind::kObject);
  EXPECT_EQ(s[2].name, "disk");
  EXPECT_EQ(s[3].kind, Command::Kind::kScene);
  EXPECT_EQ(s[4].kind, Command::Kind::kParams);
  EXPECT_EQ(s[4].k, 3);
  EXPECT_DOUBLE_EQ(*s[4].kw, 0.02);
  EXPECT_FALSE(s[4].offset);
  EXPECT_EQ(s[5].kind, Command::Kind::kStop);
  for (const auto& [path, body, field] :
       std::vector<std::tuple<std::string, std::string, std::string>>{
           {"/api/collect", R"({"samples": 1.5})", "samples"},
           {"/api/collect", R"({"evaluate": 1})", "evaluate"},
           {"/api/scene", R"({})", "name"},
           {"/api/params", R"({"k": "5"})", "k"},
           {"/api/stop", R"({"now": true})", "now"},
           {"/api/reset", R"([1])", ""}}) {
    const HttpResponse bad = t.send("POST", path, body);
    EXPECT_EQ(bad.status, 400) << path << " " << body;
    const json j = json::parse(bad.body);
    // A body that is not an object has no field to name.
    if (field.empty())
      EXPECT_FALSE(j.contains("field")) << path << " " << body;
    else
      EXPECT_EQ(j["field"], field) << path << " " << body;
  }
  EXPECT_EQ(t.backend.submitted.size(), 6u);
  // Which names are assets is the session's rule, not the router's: a path is handed on, and
  // the session refuses it (resolve_asset_name).
  EXPECT_EQ(t.send("POST", "/api/object", R"({"name": "../etc/passwd"})").status, 202);
  ASSERT_EQ(t.backend.submitted.size(), 7u);
  EXPECT_EQ(t.backend.submitted.back().name, "../etc/passwd");
}

/// A backend whose every call throws: the router answers 500 and nothing else breaks.
struct ThrowingBackend : test::NullBackend {
  Reply submit(Command) override { throw std::runtime_error("boom"); }
  SessionState state() override { throw std::runtime_error("boom"); }
  std::vector<SessionEvent> events_since(long) override { throw std::logic_error("boom"); }
  std::shared_ptr<const PushStrategy> strategy() override { throw 42; }
};

TEST(Router, AHandlerThatThrowsAnswers500) {
  ThrowingBackend b;
  RouterOptions o;
  o.access.port = 80;
  o.access.hosts = {"127.0.0.1"};
  std::vector<std::string> logged;
  o.log_error = [&](const std::string& m) { logged.push_back(m); };
  Router router(o, b);
  for (const char* path : {"/api/state", "/api/events", "/api/strategy"}) {
    const HttpResponse r = router.handle({"GET", path, {{"host", "127.0.0.1"}}, ""});
    EXPECT_EQ(r.status, 500) << path;
    EXPECT_EQ(r.body.find("boom"), std::string::npos);  // no internals leak
  }
  const HttpResponse r =
      router.handle({"POST", "/api/stop?token=secret-000", {{"host", "127.0.0.1"}}, "{}"});
  EXPECT_EQ(r.status, 500);
  // The log says what was caught and where, without the query (it may hold the token).
  ASSERT_EQ(logged.size(), 4u);
  EXPECT_EQ(logged[0], "GET /api/state: boom");
  EXPECT_EQ(logged[3], "POST /api/stop: boom");
  EXPECT_EQ(router.handle({"GET", "/api/frame.jpg", {{"host", "127.0.0.1"}}, ""}).status, 503);
}

}  // namespace
}  // namespace pushbench::server
