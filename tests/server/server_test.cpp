// The command socket on an ephemeral port, through real sockets: every route, bad requests of
// every kind, the security checks. Waits for states, not times.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <future>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "engine/control/plant.h"
#include "engine/control/rig.h"
#include "engine/control/truth_tracker.h"
#include "engine/core/clock.h"
#include "engine/scene/assets.h"
#include "engine/strategy/strategy.h"
#include "serve/serve_app.h"
#include "serve/stop_signals.h"
#include "server/net/beast.h"
#include "server/router/router.h"
#include "tests/server/http_client.h"
#include "tests/server/null_backend.h"
#include "tests/server/served.h"
#include "tests/server/ws_client.h"
#include "tests/test_util.h"

namespace pushbench::serve {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using namespace pushbench::test;

TEST(Server, PageLoginSetsAnHttpOnlyStrictCookie) {
  Served s;
  Resp r = request(s.port, "GET", "/?token=" + kToken, "", {}, false);
  EXPECT_EQ(r.status, 303);
  EXPECT_EQ(r.headers["location"], "/");
  const std::string cookie = r.headers["set-cookie"];
  // Named with the port, so that two servers on one machine keep their own.
  const std::string name = "pushbench_token_" + std::to_string(s.port);
  EXPECT_EQ(cookie.rfind(name + "=" + kToken + ";", 0), 0u) << cookie;
  EXPECT_NE(cookie.find("HttpOnly"), std::string::npos);
  EXPECT_NE(cookie.find("SameSite=Strict"), std::string::npos);
  r = request(s.port, "GET", "/", "", {"Cookie: " + name + "=" + kToken}, false);
  EXPECT_EQ(r.status, 200);
  EXPECT_NE(r.body.find("<title>pushbench workbench</title>"), std::string::npos);
  // Another port's cookie, or the name without a port, is no login here.
  for (const std::string& other : {"pushbench_token=" + kToken,
                                   "pushbench_token_" + std::to_string(s.port + 1) + "=" + kToken})
    EXPECT_EQ(request(s.port, "GET", "/", "", {"Cookie: " + other}, false).status, 401) << other;
  // Nothing of the query reaches a header: a percent-encoded CR LF is a wrong token, no header.
  r = request(s.port, "GET", "/?token=x%0d%0aX-Injected:%201", "", {}, false);
  EXPECT_EQ(r.status, 403);
  EXPECT_EQ(r.headers.count("x-injected"), 0u);
  EXPECT_EQ(r.headers.count("set-cookie"), 0u);
  r = request(s.port, "GET", "/?token=" + kToken + "%0d%0aX-Injected:%201", "", {}, false);
  EXPECT_EQ(r.status, 403);
  EXPECT_EQ(r.headers.count("x-injected"), 0u);
  for (const char* f : {"/app.js", "/style.css"}) {
    r = request(s.port, "GET", f, "", {"Cookie: " + name + "=" + kToken}, false);
    EXPECT_EQ(r.status, 200) << f;
    EXPECT_GT(r.body.size(), 500u) << f;
  }
  // Without a token: 401 and a page that says what to do.
  r = request(s.port, "GET", "/", "", {}, false);
  EXPECT_EQ(r.status, 401);
  EXPECT_NE(r.body.find("?token="), std::string::npos);
}

TEST(Server, EveryReadRouteAnswers) {
  Served s;
  const json st = s.state();
  for (const char* key :
       {"job", "robot", "object_pose", "goal", "tracking", "strategy", "results", "view", "panels"})
    EXPECT_TRUE(st.contains(key)) << key;
  EXPECT_EQ(st["object"], "L-shape");
  EXPECT_EQ(st["job"]["name"], "idle");
  EXPECT_GT(st["view"]["scale"].get<double>(), 100.0);
  Resp r = request(s.port, "GET", "/api/frame.jpg");
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(r.headers["content-type"], "image/jpeg");
  ASSERT_GT(r.body.size(), 1000u);
  EXPECT_EQ(static_cast<unsigned char>(r.body[0]), 0xFF);
  EXPECT_EQ(static_cast<unsigned char>(r.body[1]), 0xD8);
  r = request(s.port, "GET", "/api/frame.png");
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(r.body.substr(1, 3), "PNG");
  r = request(s.port, "GET", "/api/events?since=0");
  EXPECT_EQ(r.status, 200);
  EXPECT_TRUE(body_json(r).is_array());
  r = request(s.port, "GET", "/api/events?since=abc");
  EXPECT_EQ(r.status, 400);
  r = request(s.port, "GET", "/api/strategy");
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(r.body.rfind("# pushbench strategy v1", 0), 0u) << r.body.substr(0, 80);
}

TEST(Server, MjpegStreamSendsTheBoundaryRightAfterEachFrame) {
  Served s;
  const int fd = connect_to(s.port);
  ASSERT_GE(fd, 0);
  send_all(fd, "GET /api/stream.mjpg?token=" + kToken +
                   " HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(s.port) + "\r\n\r\n");
  std::string got;
  char buf[65536];
  // Read until the first part's head, its JPEG and 11 bytes more are in.
  size_t need = std::string::npos;
  while (need == std::string::npos || got.size() < need) {
    pollfd p{fd, POLLIN, 0};
    ASSERT_GT(::poll(&p, 1, 30000), 0) << "no MJPEG data";
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    ASSERT_GT(n, 0);
    got.append(buf, static_cast<size_t>(n));
    const size_t at = got.find("Content-Length: ");
    const size_t head_end = at == std::string::npos ? at : got.find("\r\n\r\n", at);
    if (head_end != std::string::npos) need = head_end + 4 + std::stoul(got.substr(at + 16)) + 11;
  }
  ::close(fd);
  EXPECT_NE(got.find("multipart/x-mixed-replace; boundary=frame"), std::string::npos);
  const size_t len_at = got.find("Content-Length: ");
  ASSERT_NE(len_at, std::string::npos);
  const size_t len = std::stoul(got.substr(len_at + 16));
  const size_t data = got.find("\r\n\r\n", len_at) + 4;
  ASSERT_GE(got.size(), data + len + 11);
  EXPECT_EQ(static_cast<unsigned char>(got[data]), 0xFF);  // a JPEG
  // The boundary follows the frame at once, not with the next frame.
  EXPECT_EQ(got.substr(data + len, 11), "\r\n--frame\r\n");
}

TEST(Server, CommandsRunJobsAndABusyEngineAnswers409) {
  Served s(8.0);
  Resp r = request(s.port, "POST", "/api/goal", R"({"x": 0.3, "y": 0.2, "method": "dipole"})");
  ASSERT_EQ(r.status, 202) << r.body;
  EXPECT_EQ(body_json(r)["job"], 1);
  s.until([](const json& st) { return st["job"]["name"] == "deliver"; });
  for (const char* path : {"/api/collect", "/api/reset", "/api/goal"}) {
    r = request(s.port, "POST", path, std::string(path) == "/api/goal" ? R"({"x":0,"y":0})" : "{}");
    EXPECT_EQ(r.status, 409) << path;
    EXPECT_NE(body_json(r)["error"].get<std::string>().find("deliver (job 1)"), std::string::npos)
        << r.body;
  }
  r = request(s.port, "POST", "/api/object", R"({"name": "disk"})");
  EXPECT_EQ(r.status, 409);
  r = request(s.port, "POST", "/api/params", R"({"k": 7, "kw": 0.02, "speed": 8})");
  EXPECT_EQ(r.status, 200) << r.body;
  r = request(s.port, "POST", "/api/stop");
  EXPECT_EQ(r.status, 200);
  json st =
      s.until([](const json& st) { return st["job"]["name"] == "idle" && !st["results"].empty(); });
  EXPECT_EQ(st["results"].back()["outcome"], "stopped");
  EXPECT_EQ(st["params"]["k"], 7);
  // Reset, another object and scene, a goal in pixels of the view.
  r = request(s.port, "POST", "/api/reset", R"({"start": "default"})");
  EXPECT_EQ(r.status, 202) << r.body;
  s.until([](const json& st) { return st["job"]["name"] == "idle" && st["results"].size() >= 2; });
  r = request(s.port, "POST", "/api/object", R"({"name": "disk"})");
  EXPECT_EQ(r.status, 202) << r.body;
  st =
      s.until([](const json& st) { return st["object"] == "disk" && st["job"]["name"] == "idle"; });
  r = request(s.port, "POST", "/api/scene", R"({"name": "fig10"})");
  EXPECT_EQ(r.status, 202) << r.body;
  st =
      s.until([](const json& st) { return st["scene"] == "fig10" && st["job"]["name"] == "idle"; });
  const json v = st["view"];
  const double u = v["cx"].get<double>() + 0.25 * v["scale"].get<double>();
  const double vv = v["cy"].get<double>() - 0.10 * v["scale"].get<double>();
  r = request(s.port, "POST", "/api/goal", json{{"u", u}, {"v", vv}, {"method", "dipole"}}.dump());
  EXPECT_EQ(r.status, 202) << r.body;
  st = s.until([](const json& st) { return !st["goal"].is_null(); });
  EXPECT_NEAR(st["goal"]["x"].get<double>(), 0.25, 1e-6);
  EXPECT_NEAR(st["goal"]["y"].get<double>(), 0.10, 1e-6);
  EXPECT_EQ(request(s.port, "POST", "/api/stop").status, 200);
}

/// The answer has `status` and a JSON error naming `field` (unless empty) with `part` in it.
void expect(const Resp& r, int status, const std::string& field, const std::string& part) {
  EXPECT_EQ(r.status, status) << r.body;
  const json j = body_json(r);
  ASSERT_TRUE(j.is_object()) << r.body;
  if (!field.empty()) {
    EXPECT_EQ(j.value("field", ""), field) << r.body;
  }
  EXPECT_NE(j.value("error", "").find(part), std::string::npos) << r.body;
}

TEST(Server, BadCommandsGetClearErrorsNamingTheField) {
  Served s;
  expect(request(s.port, "POST", "/api/goal", "{\"x\": 0.3,"), 400, "", "malformed JSON");
  expect(request(s.port, "POST", "/api/goal", "[1, 2]"), 400, "", "JSON object");
  expect(request(s.port, "POST", "/api/goal", R"({"x": "left", "y": 0})"), 400, "x", "number");
  expect(request(s.port, "POST", "/api/goal", R"({"x": 1e309, "y": 0})"), 400, "", "");
  expect(request(s.port, "POST", "/api/goal", R"({"x": 0.1})"), 400, "y", "both");
  expect(request(s.port, "POST", "/api/goal", R"({"x": 0.1, "y": 0.1, "z": 1})"), 400, "z",
         "unknown field");
  expect(request(s.port, "POST", "/api/goal", R"({"x": 3.0, "y": 0.1})"), 422, "goal",
         "off the table");
  expect(request(s.port, "POST", "/api/goal", R"({"u": 5000, "v": 10})"), 400, "u", "outside");
  expect(request(s.port, "POST", "/api/goal", R"({"x": 0.1, "y": 0.1, "theta": "north"})"), 400,
         "theta", "number");
  expect(request(s.port, "POST", "/api/goal", R"({"x": 0.1, "y": 0.1, "theta": 7})"), 400, "theta",
         "[-2 pi, 2 pi] rad");
  expect(request(s.port, "POST", "/api/goal",
                 R"({"x": 0.1, "y": 0.1, "theta": 1.5, "method": "dipole"})"),
         400, "theta", "a heading needs a learned method");
  // Tolerances: the engine's ranges, named as deliver's flags are (without the dashes).
  expect(request(s.port, "POST", "/api/goal", R"({"x": 0.1, "y": 0.1, "coverage": 0.95})"), 400,
         "coverage", "needs a goal heading");
  expect(
      request(s.port, "POST", "/api/goal", R"({"x": 0.1, "y": 0.1, "theta": 1, "coverage": 1.5})"),
      400, "coverage", "must be in (0, 1]");
  expect(request(s.port, "POST", "/api/goal", R"({"x": 0.1, "y": 0.1, "tolerance": [-0.01, 2]})"),
         400, "tolerance", "must be in (0, 1] m");
  expect(request(s.port, "POST", "/api/goal", R"({"x": 0.1, "y": 0.1})"), 409, "strategy",
         "collect one first");
  expect(request(s.port, "POST", "/api/collect", R"({"samples": 2.5})"), 400, "samples", "integer");
  expect(request(s.port, "POST", "/api/collect", R"({"samples": -3})"), 400, "samples",
         "[1, 1000000]");
  expect(request(s.port, "POST", "/api/collect", R"({"evaluate": "yes"})"), 400, "evaluate",
         "true or false");
  expect(request(s.port, "POST", "/api/collect", R"({"active": 1})"), 400, "active",
         "true or false");
  expect(request(s.port, "POST", "/api/params", R"({"k": 99})"), 400, "k", "[1, 15]");
  expect(request(s.port, "POST", "/api/params", R"({"speed": 0})"), 400, "speed", "");
  expect(request(s.port, "POST", "/api/object", R"({"name": "../../etc/passwd"})"), 422, "name",
         "is not an asset name");
  expect(request(s.port, "POST", "/api/object", R"({"name": "unicorn"})"), 422, "name", "unicorn");
  expect(request(s.port, "POST", "/api/reset", R"({"start": "Q"})"), 422, "start", "not in scene");
  expect(request(s.port, "POST", "/api/ui", R"({"buttons": 99})"), 400, "buttons", "");
  expect(request(s.port, "POST", "/api/ui", "{"), 400, "", "malformed JSON");
  // The server goes on.
  EXPECT_EQ(request(s.port, "GET", "/api/state").status, 200);
}

/// Sets $PUSHBENCH_ASSETS and the working directory for a test and puts both back, whatever
/// happens (the other tests of the process share them).
struct AssetsAndCwd {
  AssetsAndCwd(const fs::path& assets, const fs::path& cwd) : back(fs::current_path()) {
    if (const char* was = std::getenv("PUSHBENCH_ASSETS")) saved = was;
    ::setenv("PUSHBENCH_ASSETS", assets.c_str(), 1);
    fs::current_path(cwd);
  }
  ~AssetsAndCwd() {
    fs::current_path(back);
    if (saved)
      ::setenv("PUSHBENCH_ASSETS", saved->c_str(), 1);
    else
      ::unsetenv("PUSHBENCH_ASSETS");
  }
  fs::path back;
  std::optional<std::string> saved;
};

/// A simulated plant whose link fails once the robot is told to move: every command after that
/// throws, the stop included (a link error while stopping). It counts the stops asked of it then.
class FailingPlant final : public Plant {
 public:
  FailingPlant(std::unique_ptr<World> world, std::atomic<int>& stops)
      : sim_(std::move(world)), stops_(stops) {}
  const SceneDef& scene() const override { return sim_.scene(); }
  const ObjectDef& object() const override { return sim_.object(); }
  void command(double v, double omega) override {
    if (v != 0.0 || omega != 0.0) failed_ = true;
    if (failed_) {
      if (v == 0.0 && omega == 0.0) ++stops_;
      throw PlantFault("robot link lost while stopping");
    }
    sim_.command(v, omega);
  }
  void advance(int substeps) override { sim_.advance(substeps); }
  double time() const override { return sim_.time(); }
  std::optional<PlantTruth> truth() const override { return sim_.truth(); }
  World* sim_world() const override { return sim_.sim_world(); }

 private:
  SimPlant sim_;
  std::atomic<int>& stops_;
  bool failed_ = false;
};

/// A serve whose rig's plant is a FailingPlant counting into `stops`.
serve::ServeConfig failing_config(std::atomic<int>& stops, const std::string& dir_name) {
  serve::ServeConfig c;
  const fs::path dir = temp_dir(dir_name);
  c.session.object = "L-shape";
  c.session.strategy_dir = dir.string();
  c.session.speed = 0.0;
  c.session.sync = false;
  c.session.make_rig = [&stops](const SceneDef& scene, const ObjectDef& object, const StartPose& at,
                                uint64_t seed) {
    WorldOptions wo;
    wo.seed = seed;
    auto world = std::make_unique<World>(scene, object, at, wo);
    auto tracker = std::make_unique<TruthTracker>(*world, scene.tracking, scene.goal, Rng(seed));
    return std::make_unique<Rig>(std::make_unique<FailingPlant>(std::move(world), stops),
                                 std::move(tracker));
  };
  c.server.port = 0;
  c.server.router.access.token = kToken;
  return c;
}

TEST(Server, AnEngineThatEndsByAnErrorStopsTheRobotAndTheServer) {
  // The job's own stop throws as well, so the exception leaves the engine thread: the robot is
  // told to stop again from there, the socket stops accepting and the caller is told why.
  std::atomic<int> stops{0};
  std::promise<std::string> failed;
  serve::ServeConfig c = failing_config(stops, "failing-plant");
  c.on_failure = [&failed](const std::string& why) { failed.set_value(why); };
  serve::ServeApp app(c);
  const int port = app.start();
  EXPECT_EQ(request(port, "POST", "/api/collect", R"({"samples": 10})").status, 202);
  const std::string why = failed.get_future().get();
  EXPECT_EQ(why, "engine: robot link lost while stopping");
  EXPECT_EQ(app.failure(), why);
  // The job's stop, then the engine thread's two.
  EXPECT_EQ(stops.load(), 3);
  // Nothing more is taken: the connection is refused or closed, or the engine's end is said.
  const Resp r = request(port, "POST", "/api/collect", R"({"samples": 10})");
  EXPECT_NE(r.status, 202) << r.body;
  app.stop();
}

TEST(Server, AFailedEngineWakesServesMainThreadAsASignalWould) {
  // The way `pushbench serve` waits: signals blocked before the threads start, the failure
  // raising SIGUSR1. The wait ends by the failure (0), not by a signal, so serve exits 1.
  // (Like serve, this needs no thread started before the block: ctest runs each test alone.)
  const serve::StopSignals signals;
  std::atomic<int> stops{0};
  serve::ServeConfig c = failing_config(stops, "failing-plant-signal");
  c.on_failure = serve::StopSignals::waker();
  serve::ServeApp app(c);
  const int port = app.start();
  EXPECT_EQ(request(port, "POST", "/api/collect", R"({"samples": 10})").status, 202);
  EXPECT_EQ(signals.wait(app), 0);
  EXPECT_EQ(app.failure(), "engine: robot link lost while stopping");
  EXPECT_EQ(stops.load(), 3);
  app.stop();
}

/// A backend whose command stops the server before it is answered, as an engine that fails at
/// once does (the failure stops the server while the 202 is on its way).
struct StopsTheServerBackend : test::NullBackend {
  server::Server* server = nullptr;
  int port = 0;
  Reply submit(Command) override {
    server->stop();
    // Returns once the stop's sweep has run (the listener refuses): the sweep comes first.
    for (int fd; (fd = test::connect_to(port)) >= 0;) ::close(fd);
    Reply r;
    r.job = 1;
    return r;
  }
};

TEST(Server, ACommandTakenAsTheServerStopsIsStillAnsweredThenTheServerEnds) {
  // The order is fixed: the stop comes while the command is at the router, before its answer
  // reaches the connection. The job started, so the client is told so; then run() returns.
  StopsTheServerBackend backend;
  server::FrameHub frames;
  server::ServerOptions o;
  o.port = 0;
  o.router.access.token = kToken;
  server::Server s(o, backend, frames);
  backend.server = &s;
  const int port = s.start();
  backend.port = port;
  std::thread io([&s] { s.run(); });
  const Resp r = request(port, "POST", "/api/collect", R"({"samples": 10})");
  EXPECT_EQ(r.status, 202) << r.body;
  EXPECT_EQ(body_json(r).value("job", 0), 1);
  io.join();  // run() ends once the answer is written
  // Nothing more is taken.
  EXPECT_EQ(request(port, "POST", "/api/collect", R"({"samples": 10})").status, 0);
}

TEST(Server, SigtermEndsServesWaitWithNoFailure) {
  const serve::StopSignals signals;
  std::atomic<int> stops{0};
  serve::ServeConfig c = failing_config(stops, "sigterm");
  c.on_failure = serve::StopSignals::waker();
  serve::ServeApp app(c);
  app.start();
  // SIGUSR1 alone (no failure) does not end the wait; SIGTERM does.
  ::kill(::getpid(), SIGUSR1);
  ::kill(::getpid(), SIGTERM);
  EXPECT_EQ(signals.wait(app), SIGTERM);
  EXPECT_FALSE(app.failure());
  EXPECT_EQ(stops.load(), 0);  // the robot was never told to move
  app.stop();
}

TEST(Server, NamesFromTheApiAreAssetNamesNeverFiles) {
  // An asset directory of the test's own, with a link out of it; the working directory holds
  // valid object files named as a client might name them.
  const fs::path dir = temp_dir("asset-names");
  const fs::path assets = dir / "assets", cwd = dir / "cwd";
  fs::copy(asset_dir(), assets, fs::copy_options::recursive);
  fs::create_directories(cwd);
  const std::string disk = read_text_file((assets / "objects" / "disk.json").string());
  for (const char* name : {"CMakeLists.txt", "evil.json", "x"}) std::ofstream(cwd / name) << disk;
  fs::create_symlink(cwd / "evil.json", assets / "objects" / "linked.json");
  const AssetsAndCwd here(assets, cwd);
  Served s;
  const auto mtime = fs::last_write_time(cwd / "evil.json");
  for (const char* name : {"CMakeLists.txt", "evil.json", "../cwd/x", "/etc/passwd", "linked"}) {
    const Resp r = request(s.port, "POST", "/api/object", json{{"name", name}}.dump());
    EXPECT_EQ(r.status, 422) << name << ": " << r.body;
    EXPECT_EQ(body_json(r)["field"], "name") << name;
  }
  EXPECT_EQ(s.state()["object"], "L-shape") << "the table keeps its object";
  EXPECT_EQ(fs::last_write_time(cwd / "evil.json"), mtime);
  // No strategy file was written outside the strategies directory.
  for (const auto& e : fs::recursive_directory_iterator(dir))
    EXPECT_NE(e.path().extension(), ".csv") << e.path();
  // An asset by its name is taken.
  EXPECT_EQ(request(s.port, "POST", "/api/object", R"({"name": "disk"})").status, 202);
  s.until([](const json& st) { return st["object"] == "disk"; });
}

TEST(Server, WrongMethodsPathsEncodingsAndStrategyUploadsGetClearErrors) {
  Served s;
  // Wrong methods name the allowed ones.
  Resp r = request(s.port, "DELETE", "/api/state");
  expect(r, 405, "method", "allowed: GET");
  EXPECT_EQ(r.headers["allow"], "GET");
  r = request(s.port, "GET", "/api/goal");
  EXPECT_EQ(r.status, 405);
  EXPECT_EQ(r.headers["allow"], "POST");
  EXPECT_EQ(request(s.port, "POST", "/api/strategy", "x").headers["allow"], "GET, PUT");
  expect(request(s.port, "GET", "/api/nothing"), 404, "path", "no such resource");
  // Compressed bodies are refused, not decoded.
  expect(request(s.port, "POST", "/api/stop", "{}", {"Content-Encoding: gzip"}), 415,
         "content-encoding", "compressed");
  // A strategy upload is validated like a file and refused whole, naming the line.
  const std::string bad =
      "# pushbench strategy v1\n# object=L-shape\npx,py,rx,ry,sx,sy,dtheta,source\n"
      "0.1,0.1,0.01,0,0.01,0,0,initial\n0.1,abc,0.01,0,0.01,0,0,initial\n";
  expect(request(s.port, "PUT", "/api/strategy", bad), 400, "body", "PUT /api/strategy:5:");
  EXPECT_EQ(s.state()["strategy"]["samples"], 0);
  // One that belongs to another object is refused as well.
  const std::string other =
      "# pushbench strategy v1\n# object=disk\npx,py,rx,ry,sx,sy,dtheta,source\n"
      "0.1,0.1,0.01,0,0.01,0,0,initial\n";
  expect(request(s.port, "PUT", "/api/strategy", other), 422, "object", "disk");
  // A good one is taken and saved.
  const std::string good =
      "# pushbench strategy v1\n# object=L-shape\npx,py,rx,ry,sx,sy,dtheta,source\n"
      "-0.1,0.08,0.03,0,0.02,0.001,0.01,initial\n-0.1,0.02,0.03,0,0.02,-0.001,-0.01,initial\n";
  r = request(s.port, "PUT", "/api/strategy", good);
  EXPECT_EQ(r.status, 202) << r.body;
  s.until([](const json& st) { return st["strategy"]["samples"] == 2; });
  EXPECT_EQ(load_strategy((s.dir / "L-shape.csv").string()).samples.size(), 2u);
  // The server goes on.
  EXPECT_EQ(request(s.port, "GET", "/api/state").status, 200);
}

TEST(Server, SizeLimitsAndSlowClients) {
  Served s;
  // A body over 64 KiB on a command: 413 before it is read whole.
  Resp r = request(s.port, "POST", "/api/goal", std::string(70 * 1024, ' '));
  EXPECT_EQ(r.status, 413) << r.body;
  // The same in chunks (no Content-Length to check up front).
  std::string chunked = "POST /api/goal HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(s.port) +
                        "\r\nAuthorization: Bearer " + kToken +
                        "\r\nTransfer-Encoding: chunked\r\nConnection: close\r\n\r\n";
  for (int i = 0; i < 20; ++i) chunked += "1000\r\n" + std::string(4096, ' ') + "\r\n";
  chunked += "0\r\n\r\n";
  r = raw_request(s.port, chunked);
  EXPECT_EQ(r.status, 413) << r.body;
  // A small chunked body is fine.
  r = raw_request(s.port, "POST /api/params HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(s.port) +
                              "\r\nAuthorization: Bearer " + kToken +
                              "\r\nTransfer-Encoding: chunked\r\nConnection: "
                              "close\r\n\r\n8\r\n{\"k\": 6}\r\n0\r\n\r\n");
  EXPECT_EQ(r.status, 200) << r.body;
  // Headers over 64 KiB.
  r = request(s.port, "GET", "/api/state", "", {"X-Padding: " + std::string(70 * 1024, 'a')});
  EXPECT_EQ(r.status, 431);
  // Garbage instead of HTTP.
  r = raw_request(s.port, "HELLO\r\n\r\n");
  EXPECT_EQ(r.status, 400);
  // A client that sends half a request and waits is dropped after the read timeout (2 s here):
  // the connection is closed by the server, the test only waits for that.
  const int fd = connect_to(s.port);
  send_all(fd, "POST /api/goal HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(s.port) +
                   "\r\nAuthorization: Bearer " + kToken + "\r\nContent-Length: 100\r\n\r\n{");
  const std::string rest = read_all(fd);
  ::close(fd);
  EXPECT_EQ(rest, "") << "dropped without an answer";
  // A strategy upload may be larger than a command (up to 16 MiB).
  std::string big = "# pushbench strategy v1\n# object=L-shape\npx,py,rx,ry,sx,sy,dtheta,source\n";
  while (big.size() < 200 * 1024) big += "-0.1,0.08,0.03,0,0.02,0.001,0.01,initial\n";
  r = request(s.port, "PUT", "/api/strategy", big);
  EXPECT_EQ(r.status, 202) << r.body.substr(0, 200);
}

/// Reads what the server sends until it closes the connection; `closed` says whether it did (a
/// 30 s poll without a byte ends the wait instead: a hang fails the test, it does not block it).
std::string read_until_closed(int fd, bool& closed) {
  std::string out;
  char buf[65536];
  closed = false;
  while (true) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 30000) <= 0) return out;
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n <= 0) {
      closed = true;
      return out;
    }
    out.append(buf, static_cast<size_t>(n));
  }
}

TEST(Server, AStrangerIsRefusedOnTheRequestsHeadAndTheConnectionClosed) {
  Served s;
  const std::string host = "Host: 127.0.0.1:" + std::to_string(s.port) + "\r\n";
  // A 16 MiB strategy upload with no token, its head alone sent: the 401 comes without the
  // body, and the connection is closed (kept alive by HTTP/1.1's default otherwise). The body
  // was never sent, so a server that waited for it would answer nothing before the read timeout.
  for (const std::string& who :
       {std::string(), std::string("Authorization: Bearer wrong-token-000000\r\n")}) {
    const int fd = connect_to(s.port);
    send_all(fd,
             "PUT /api/strategy HTTP/1.1\r\n" + host + who + "Content-Length: 16777216\r\n\r\n");
    bool closed = false;
    const Resp r = parse(read_until_closed(fd, closed));
    ::close(fd);
    EXPECT_EQ(r.status, who.empty() ? 401 : 403) << r.body;
    EXPECT_TRUE(closed) << "the connection is closed after the refusal";
  }
  // A kept-alive request without a body that is refused closes its connection too.
  {
    const int fd = connect_to(s.port);
    send_all(fd, "GET /api/state HTTP/1.1\r\n" + host + "\r\n");
    bool closed = false;
    const Resp r = parse(read_until_closed(fd, closed));
    ::close(fd);
    EXPECT_EQ(r.status, 401);
    EXPECT_TRUE(closed);
  }
  // With the token the connection is kept for the next request.
  {
    const int fd = connect_to(s.port);
    const std::string get =
        "GET /api/state HTTP/1.1\r\n" + host + "Authorization: Bearer " + kToken + "\r\n\r\n";
    send_all(fd, get);
    // One whole answer, by its Content-Length, with the connection left open.
    std::string got;
    char buf[65536];
    auto whole = [&] {
      const size_t end = got.find("\r\n\r\n");
      if (end == std::string::npos) return false;
      const Resp r = parse(got);
      const auto len = r.headers.find("content-length");
      return len != r.headers.end() && got.size() >= end + 4 + std::stoul(len->second);
    };
    while (!whole()) {
      pollfd p{fd, POLLIN, 0};
      if (::poll(&p, 1, 30000) <= 0) break;
      const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
      if (n <= 0) break;
      got.append(buf, static_cast<size_t>(n));
    }
    EXPECT_EQ(parse(got).status, 200);
    send_all(fd, "GET /api/state HTTP/1.1\r\n" + host + "Authorization: Bearer " + kToken +
                     "\r\nConnection: close\r\n\r\n");
    bool closed = false;
    const Resp second = parse(read_until_closed(fd, closed));
    ::close(fd);
    EXPECT_EQ(second.status, 200) << "a second request on the kept connection";
  }
}

/// The process's resident memory (bytes), from /proc/self/statm.
long resident_bytes() {
  std::ifstream in("/proc/self/statm");
  long size = 0, resident = 0;
  in >> size >> resident;
  return resident * ::sysconf(_SC_PAGESIZE);
}

TEST(Server, SixtyFourAnonymousUploadsOf16MiBAtOnceCostTheServerNoMemory) {
  Served s;
  const std::string head =
      "PUT /api/strategy HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(s.port) +
      "\r\nContent-Length: 16777216\r\n\r\n";
  const std::string body(16u << 20, 'x');  // one buffer all the clients send from, touched now
  const long before = resident_bytes();
  std::vector<std::thread> clients;
  std::atomic<int> refused{0};
  for (int i = 0; i < 64; ++i)
    clients.emplace_back([&] {
      const int fd = connect_to(s.port);
      send_all(fd, head);
      // As much of the body as the server lets in before it closes.
      for (size_t at = 0; at < body.size();) {
        const ssize_t n = ::send(fd, body.data() + at, body.size() - at, MSG_NOSIGNAL);
        if (n <= 0) break;
        at += static_cast<size_t>(n);
      }
      bool closed = false;
      const std::string got = read_until_closed(fd, closed);
      ::close(fd);
      // 401 on the head (503 if the connections are all taken); a reset may eat the answer.
      if (got.rfind("HTTP/1.1 401 ", 0) == 0 || got.rfind("HTTP/1.1 503 ", 0) == 0 || got.empty())
        ++refused;
    });
  for (auto& c : clients) c.join();
  const long after = resident_bytes();
  EXPECT_EQ(refused.load(), 64);
  EXPECT_LE(after - before, 8l << 20)
      << "resident memory grew by " << (after - before) / 1024 << " KiB";
  EXPECT_EQ(request(s.port, "GET", "/api/state").status, 200);
}

TEST(Server, TokensHostsAndOrigins) {
  Served s;
  const std::string host = "Host: 127.0.0.1:" + std::to_string(s.port);
  Resp r = request(s.port, "GET", "/api/state", "", {}, false);
  EXPECT_EQ(r.status, 401);
  r = raw_request(s.port, "GET /api/state HTTP/1.1\r\n" + host +
                              "\r\nAuthorization: Bearer wrong-token-000000\r\n"
                              "Connection: close\r\n\r\n");
  EXPECT_EQ(r.status, 403);
  r = raw_request(s.port, "GET /api/state HTTP/1.1\r\n" + host +
                              "\r\nAuthorization: Basic abc\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(r.status, 401);
  // ?token= is the login page's and the MJPEG stream's only: elsewhere it is not taken, and
  // the 401 says where it is.
  r = request(s.port, "GET", "/api/state?token=" + kToken, "", {}, false);
  EXPECT_EQ(r.status, 401);
  EXPECT_NE(body_json(r)["error"].get<std::string>().find(
                "?token= is taken on / (the login) and /api/stream.mjpg only"),
            std::string::npos)
      << r.body;
  r = request(s.port, "POST", "/api/params?token=" + kToken, R"({"k": 4})", {}, false);
  EXPECT_EQ(r.status, 401);
  r = request(s.port, "GET", "/?token=" + kToken, "", {}, false);
  EXPECT_EQ(r.status, 303);  // the login: the cookie set, on to the page
  // DNS rebinding: a foreign name (or a wrong port) in Host is refused, even with the token.
  r = raw_request(s.port,
                  "GET /api/state HTTP/1.1\r\nHost: evil.example:" + std::to_string(s.port) +
                      "\r\nAuthorization: Bearer " + kToken + "\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(r.status, 403);
  EXPECT_EQ(body_json(r)["field"], "host");
  r = raw_request(s.port, "GET /api/state HTTP/1.1\r\nHost: 127.0.0.1:1\r\nAuthorization: Bearer " +
                              kToken + "\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(r.status, 403);
  r = raw_request(s.port, "GET /api/state HTTP/1.1\r\nAuthorization: Bearer " + kToken +
                              "\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(r.status, 400);
  // localhost is this server too.
  r = raw_request(s.port, "GET /api/state HTTP/1.1\r\nHost: localhost:" + std::to_string(s.port) +
                              "\r\nAuthorization: Bearer " + kToken +
                              "\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(r.status, 200);
  // A command from another site's page is refused; from this server's page it is taken.
  r = request(s.port, "POST", "/api/params", R"({"k": 4})", {"Origin: http://evil.example"});
  EXPECT_EQ(r.status, 403);
  EXPECT_EQ(body_json(r)["field"], "origin");
  r = request(s.port, "POST", "/api/params", R"({"k": 4})", {"Origin: null"});
  EXPECT_EQ(r.status, 403);
  r = request(s.port, "POST", "/api/params", R"({"k": 4})",
              {"Origin: http://127.0.0.1:" + std::to_string(s.port)});
  EXPECT_EQ(r.status, 200);
  // The WebSocket upgrade checks the Origin too.
  r = request(s.port, "GET", "/ws", "",
              {"Origin: http://evil.example", "Upgrade: websocket", "Connection: Upgrade",
               "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==", "Sec-WebSocket-Version: 13"});
  EXPECT_EQ(r.status, 403);
  // The streams are this server's page's only: a page of another site (or of another port of
  // this machine) may not embed them, even when the browser sends the cookie with them.
  for (const char* path : {"/api/stream.mjpg", "/api/frame.jpg", "/api/frame.png", "/ws"}) {
    for (const std::string site : {"cross-site", "same-site"}) {
      r = request(s.port, "GET", path, "", {"Sec-Fetch-Site: " + site});
      EXPECT_EQ(r.status, 403) << path << " " << site;
      EXPECT_EQ(body_json(r)["field"], "sec-fetch-site") << path;
    }
    r = request(s.port, "GET", path, "", {"Origin: http://evil.example"});
    EXPECT_EQ(r.status, 403) << path << " from a foreign Origin";
  }
  // The page's own (same-origin) and the user's own navigation ("none") get the frame.
  for (const std::string site : {"same-origin", "none"}) {
    r = request(s.port, "GET", "/api/frame.jpg", "", {"Sec-Fetch-Site: " + site});
    EXPECT_NE(r.status, 403) << site;
  }
  EXPECT_TRUE(server::same_secret("abc", "abc"));
  EXPECT_FALSE(server::same_secret("abd", "abc"));
  EXPECT_FALSE(server::same_secret("ab", "abc"));
  EXPECT_FALSE(server::same_secret("abcd", "abc"));
}

}  // namespace
}  // namespace pushbench::serve
