// The command socket on an ephemeral port, through real sockets: every route, bad requests of
// every kind, the security checks, many clients and slow viewers. Waits for states, not times.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "engine/core/clock.h"
#include "engine/strategy/strategy.h"
#include "serve/serve_app.h"
#include "server/net/beast.h"
#include "server/router/router.h"
#include "tests/server/http_client.h"
#include "tests/server/ws_client.h"
#include "tests/test_util.h"

namespace pushbench::serve {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
const std::string kToken = "test-token-0123456789";
using namespace pushbench::test;
Resp request(int port, const std::string& method, const std::string& target,
             const std::string& body = "", const std::vector<std::string>& headers = {},
             bool auth = true) {
  return http_request(port, method, target, body, headers, auth ? kToken : "");
}

json body_json(const Resp& r) { return json::parse(r.body, nullptr, false); }

fs::path temp_dir(const std::string& name) { return test::fresh_temp_dir("server-" + name); }

/// A running `serve` on an ephemeral port with the L-shape and no strategy.
struct Served {
  explicit Served(double speed = 1.0, int max_viewers = 16, const std::string& object = "L-shape",
                  const MonotonicClock* engine_clock = nullptr) {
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
    app = std::make_unique<serve::ServeApp>(c);
    port = app->start();
    // The first frame is there before the tests look (a state, not a time).
    while (!app->frames().latest().jpeg) std::this_thread::yield();
  }
  ~Served() { app->stop(); }
  json state() { return body_json(request(port, "GET", "/api/state")); }
  template <class P>
  json until(P pred) {
    while (true) {
      json s = state();
      if (pred(s)) return s;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  fs::path dir;
  std::unique_ptr<serve::ServeApp> app;
  int port = 0;
};

TEST(Server, PageLoginSetsAnHttpOnlyStrictCookie) {
  Served s;
  Resp r = request(s.port, "GET", "/?token=" + kToken, "", {}, false);
  EXPECT_EQ(r.status, 303);
  EXPECT_EQ(r.headers["location"], "/");
  const std::string cookie = r.headers["set-cookie"];
  EXPECT_NE(cookie.find("pushbench_token=" + kToken), std::string::npos) << cookie;
  EXPECT_NE(cookie.find("HttpOnly"), std::string::npos);
  EXPECT_NE(cookie.find("SameSite=Strict"), std::string::npos);
  r = request(s.port, "GET", "/", "", {"Cookie: pushbench_token=" + kToken}, false);
  EXPECT_EQ(r.status, 200);
  EXPECT_NE(r.body.find("<title>pushbench workbench</title>"), std::string::npos);
  for (const char* f : {"/app.js", "/style.css"}) {
    r = request(s.port, "GET", f, "", {"Cookie: pushbench_token=" + kToken}, false);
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

TEST(Server, BadRequestsGetClearErrors) {
  Served s;
  auto expect = [&](const Resp& r, int status, const std::string& field, const std::string& part) {
    EXPECT_EQ(r.status, status) << r.body;
    const json j = body_json(r);
    ASSERT_TRUE(j.is_object()) << r.body;
    if (!field.empty()) {
      EXPECT_EQ(j.value("field", ""), field) << r.body;
    }
    EXPECT_NE(j.value("error", "").find(part), std::string::npos) << r.body;
  };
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
  expect(request(s.port, "POST", "/api/object", R"({"name": "../../etc/passwd"})"), 400, "name",
         "asset name");
  expect(request(s.port, "POST", "/api/object", R"({"name": "unicorn"})"), 422, "name", "unicorn");
  expect(request(s.port, "POST", "/api/reset", R"({"start": "Q"})"), 422, "start", "not in scene");
  expect(request(s.port, "POST", "/api/ui", R"({"buttons": 99})"), 400, "buttons", "");
  expect(request(s.port, "POST", "/api/ui", "{"), 400, "", "malformed JSON");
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
                   "\r\nContent-Length: 100\r\n\r\n{");
  const std::string rest = read_all(fd);
  ::close(fd);
  EXPECT_EQ(rest.find("202"), std::string::npos);
  // A strategy upload may be larger than a command (up to 16 MiB).
  std::string big = "# pushbench strategy v1\n# object=L-shape\npx,py,rx,ry,sx,sy,dtheta,source\n";
  while (big.size() < 200 * 1024) big += "-0.1,0.08,0.03,0,0.02,0.001,0.01,initial\n";
  r = request(s.port, "PUT", "/api/strategy", big);
  EXPECT_EQ(r.status, 202) << r.body.substr(0, 200);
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
  r = request(s.port, "GET", "/api/state?token=" + kToken, "", {}, false);
  EXPECT_EQ(r.status, 200);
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
  EXPECT_TRUE(server::same_secret("abc", "abc"));
  EXPECT_FALSE(server::same_secret("abd", "abc"));
  EXPECT_FALSE(server::same_secret("ab", "abc"));
  EXPECT_FALSE(server::same_secret("abcd", "abc"));
}

TEST(Server, ManyClientsAndViewersWhileTheRobotIsControlled) {
  // The engine at 1x on a clock the test moves: the delivery cannot end while the clients are
  // answered, and the engine's deadlines are a state the test can assert.
  ManualClock clock;
  Served s(1.0, 16, "L-shape", &clock);
  // A slow viewer that never reads: a raw WebSocket upgrade with a tiny receive buffer.
  const int stuck = ::socket(AF_INET, SOCK_STREAM, 0);
  int small = 4096;
  setsockopt(stuck, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(s.port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::connect(stuck, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  send_all(stuck, "GET /ws HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(s.port) +
                      "\r\nAuthorization: Bearer " + kToken +
                      "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Key: "
                      "dGhlIHNhbXBsZSBub25jZQ==\r\n"
                      "Sec-WebSocket-Version: 13\r\n\r\n");
  std::vector<std::unique_ptr<WsViewer>> viewers;
  for (int i = 0; i < 8; ++i) viewers.push_back(std::make_unique<WsViewer>(s.port, kToken));
  for (auto& v : viewers)
    while (!v->connected && !v->done) std::this_thread::yield();
  for (auto& v : viewers) ASSERT_TRUE(v->error.empty()) << v->error;
  // A delivery runs (the dipole needs no strategy) while 50 clients send commands at once; no
  // simulated time passes meanwhile, so every other goal finds it running.
  ASSERT_EQ(
      request(s.port, "POST", "/api/goal", R"({"x": -0.5, "y": -0.4, "method": "dipole"})").status,
      202);
  std::atomic<int> ok{0}, conflict{0}, other{0};
  std::vector<std::thread> clients;
  for (int i = 0; i < 50; ++i)
    clients.emplace_back([&, i] {
      const Resp p = request(s.port, "POST", "/api/params", json{{"k", i % 15 + 1}}.dump());
      const Resp g =
          request(s.port, "POST", "/api/goal", R"({"x": 0.1, "y": 0.1, "method": "dipole"})");
      const Resp st = request(s.port, "GET", "/api/state");
      (p.status == 200 && st.status == 200 ? ok : other)++;
      (g.status == 409 ? conflict : other)++;
    });
  for (auto& c : clients) c.join();
  EXPECT_EQ(ok.load(), 50);
  EXPECT_EQ(conflict.load(), 50);  // the delivery is running: every other goal is refused
  EXPECT_EQ(other.load(), 0);
  // Three seconds of control ticks, the clock moved a period at a time once the engine has
  // taken the last: the delivery runs on, and no tick started late.
  const long t0 = s.state()["ticks"].get<long>();
  const double period = s.state()["engine"]["period"].get<double>();
  for (long k = 1; k <= 90; ++k) {
    clock.advance(period);
    s.until([&](const json& st) { return st["ticks"].get<long>() >= t0 + k; });
  }
  // And every reading viewer has had frames and states since the commands (states of the
  // viewers, not a wall-clock wait, so a slow machine only takes longer): the stuck one held
  // nobody up.
  std::vector<long> f0;
  for (auto& v : viewers) f0.push_back(v->frames);
  s.until([&](const json&) {
    bool all = true;
    for (size_t i = 0; i < viewers.size(); ++i)
      all = all && viewers[i]->frames >= f0[i] + 10 && viewers[i]->states >= 3;
    return all;
  });
  json st = s.state();
  for (auto& v : viewers) EXPECT_TRUE(v->error.empty()) << v->error;
  EXPECT_EQ(st["viewers"], 9);
  EXPECT_EQ(st["job"]["name"], "deliver");
  EXPECT_EQ(st["engine"]["deadline_misses"], 0) << st["engine"].dump();
  EXPECT_EQ(request(s.port, "POST", "/api/stop").status, 200);
  ::close(stuck);
}

TEST(Server, TooManyViewersGet503) {
  Served s(1.0, 2);
  WsViewer a(s.port, kToken), b(s.port, kToken);
  while ((!a.connected && !a.done) || (!b.connected && !b.done)) std::this_thread::yield();
  s.until([](const json& st) { return st["viewers"] == 2; });
  const Resp r = request(s.port, "GET", "/api/stream.mjpg");
  EXPECT_EQ(r.status, 503);
  EXPECT_NE(body_json(r)["error"].get<std::string>().find("too many viewers"), std::string::npos);
}

TEST(Server, ImGuiStopButtonThroughTheView) {
  Served s(1.0);
  ASSERT_EQ(
      request(s.port, "POST", "/api/goal", R"({"x": -0.5, "y": -0.4, "method": "dipole"})").status,
      202);
  json st = s.until([](const json& st) { return st["job"]["name"] == "deliver"; });
  json stop;
  for (const json& p : st["panels"])
    if (p["id"] == "stop") stop = p;
  ASSERT_FALSE(stop.is_null()) << st["panels"].dump();
  const double x = stop["x"].get<double>() + 0.5 * stop["w"].get<double>();
  const double y = stop["y"].get<double>() + 0.5 * stop["h"].get<double>();
  // Press and release in one go, faster than a frame: the latch keeps the press for a frame.
  EXPECT_EQ(
      request(s.port, "POST", "/api/ui", json{{"x", x}, {"y", y}, {"buttons", 1}}.dump()).status,
      200);
  EXPECT_EQ(
      request(s.port, "POST", "/api/ui", json{{"x", x}, {"y", y}, {"buttons", 0}}.dump()).status,
      200);
  st = s.until([](const json& st) { return st["job"]["name"] == "idle"; });
  EXPECT_EQ(st["results"].back()["outcome"], "stopped");
  const std::string log = request(s.port, "GET", "/api/events").body;
  EXPECT_NE(log.find("stop (panel)"), std::string::npos) << log;
}

/// A backend whose every call throws: the router answers 500 and nothing else breaks.
struct ThrowingBackend : server::Backend {
  Reply submit(Command) override { throw std::runtime_error("boom"); }
  SessionState state() override { throw std::runtime_error("boom"); }
  std::vector<SessionEvent> events_since(long) override { throw std::logic_error("boom"); }
  std::shared_ptr<const PushStrategy> strategy() override { throw 42; }
  server::ViewGeometry geometry() override { return {}; }
  std::shared_ptr<const std::string> frame_jpeg() override { return nullptr; }
  std::shared_ptr<const std::string> frame_png() override { return nullptr; }
  void ui_input(double, double, int, double) override {}
  std::vector<std::string> objects() override { return {}; }
  std::vector<std::string> scenes() override { return {}; }
  int viewers() override { return 0; }
};

TEST(Router, AHandlerThatThrowsAnswers500) {
  ThrowingBackend b;
  server::RouterOptions o;
  o.access.port = 80;
  o.access.hosts = {"127.0.0.1"};
  server::Router router(o, b);
  for (const char* path : {"/api/state", "/api/events", "/api/strategy"}) {
    const server::HttpResponse r = router.handle({"GET", path, {{"host", "127.0.0.1"}}, ""});
    EXPECT_EQ(r.status, 500) << path;
    EXPECT_EQ(r.body.find("boom"), std::string::npos);  // no internals leak
  }
  const server::HttpResponse r =
      router.handle({"POST", "/api/stop", {{"host", "127.0.0.1"}}, "{}"});
  EXPECT_EQ(r.status, 500);
  EXPECT_EQ(router.handle({"GET", "/api/frame.jpg", {{"host", "127.0.0.1"}}, ""}).status, 503);
}

}  // namespace
}  // namespace pushbench::serve
