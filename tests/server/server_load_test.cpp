// The command socket under load, through real sockets: many clients and viewers while the robot
// is controlled (the engine's deadlines asserted as a state on a clock the test moves), too many
// viewers, the ImGui panels clicked through the streamed view.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/resource.h>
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
#include "tests/server/served.h"
#include "tests/server/ws_client.h"
#include "tests/test_util.h"

namespace pushbench::serve {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using namespace pushbench::test;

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

/// A raw socket to the server with a tiny receive buffer, that sends `head` and never reads.
int stuck_client(int port, const std::string& head) {
  const int fd = connect_to(port, 4096);
  if (fd >= 0 && !head.empty()) send_all(fd, head);
  return fd;
}

TEST(Server, ViewersThatTakeNoFrameAreDroppedEvenWhilePingingAndTheNextGetsIn) {
  // The stall shortened to 2 s so that the test is quick; serve's is 30 s.
  Served s(1.0, 16, "L-shape", nullptr, [](server::ServerOptions& o) { o.viewer_stall = 2.0; });
  const std::string auth = "\r\nAuthorization: Bearer " + kToken;
  const std::string host = "Host: 127.0.0.1:" + std::to_string(s.port);
  std::vector<int> ws, mjpeg;
  for (int i = 0; i < 8; ++i) {
    ws.push_back(stuck_client(s.port, "GET /ws HTTP/1.1\r\n" + host + auth +
                                          "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                                          "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
                                          "Sec-WebSocket-Version: 13\r\n\r\n"));
    mjpeg.push_back(
        stuck_client(s.port, "GET /api/stream.mjpg HTTP/1.1\r\n" + host + auth + "\r\n\r\n"));
  }
  for (int fd : ws) ASSERT_GE(fd, 0);
  for (int fd : mjpeg) ASSERT_GE(fd, 0);
  s.until([](const json& st) { return st["viewers"] == 16; });
  // All 16 slots are taken: a 17th is refused.
  EXPECT_EQ(request(s.port, "GET", "/api/stream.mjpg").status, 503);
  // The WebSocket ones ping (a masked ping frame, no payload) while they wait; none reads.
  const std::string ping("\x89\x80\x01\x02\x03\x04", 6);
  s.until([&](const json& st) {
    for (int fd : ws) ::send(fd, ping.data(), ping.size(), MSG_NOSIGNAL);
    return st["viewers"] == 0;
  });
  // The next viewer gets in and gets frames.
  WsViewer next(s.port, kToken);
  while (!next.connected && !next.done) std::this_thread::yield();
  ASSERT_TRUE(next.error.empty()) << next.error;
  while (next.frames < 3 && !next.done) std::this_thread::yield();
  EXPECT_GE(next.frames, 3);
  for (int fd : ws) ::close(fd);
  for (int fd : mjpeg) ::close(fd);
}

TEST(Server, ConnectionsBeyondTheLimitGet503AndAreClosed) {
  Served s(1.0, 16, "L-shape", nullptr, [](server::ServerOptions& o) { o.max_connections = 8; });
  // Eight idle connections fill the server (the test's own requests come after they go).
  std::vector<int> idle;
  for (int i = 0; i < 8; ++i) idle.push_back(stuck_client(s.port, ""));
  while (s.app->server().connections() < 8) std::this_thread::yield();
  const Resp r =
      raw_request(s.port, "GET /api/state HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(s.port) +
                              "\r\nAuthorization: Bearer " + kToken + "\r\n\r\n");
  EXPECT_EQ(r.status, 503);
  EXPECT_NE(r.body.find("too many connections (8)"), std::string::npos) << r.body;
  // raw_request read to the end: the server closed it (it would hang on a kept-alive one).
  for (int fd : idle) ::close(fd);
  while (s.app->server().connections() > 0) std::this_thread::yield();
  EXPECT_EQ(request(s.port, "GET", "/api/state").status, 200);
}

TEST(Server, ElevenHundredIdleSocketsAreHeldToTheLimitRefusedBeyondAndForgottenWhenGone) {
  Served s;  // the default limit, 64 connections
  std::vector<int> idle;
  for (int i = 0; i < 1100; ++i) {
    const int fd = stuck_client(s.port, "");
    ASSERT_GE(fd, 0) << "socket " << i;
    idle.push_back(fd);
  }
  // The server holds 64 and answers the others 503 and closes them: each of those can read its
  // answer (a state, waited for: they are accepted one after another).
  const auto refused = [&] {
    int n = 0;
    for (int fd : idle) {
      pollfd p{fd, POLLIN, 0};
      if (::poll(&p, 1, 0) <= 0) continue;  // held: nothing to read
      char buf[64];
      const ssize_t got = ::recv(fd, buf, sizeof buf, MSG_PEEK);
      n += got > 0 && std::string(buf, static_cast<size_t>(got)).rfind("HTTP/1.1 503 ", 0) == 0;
    }
    return n;
  };
  while (refused() < 1100 - 64) std::this_thread::yield();
  EXPECT_EQ(s.app->server().connections(), 64);
  for (int fd : idle) ::close(fd);
  while (s.app->server().connections() > 0) std::this_thread::yield();
  EXPECT_EQ(request(s.port, "GET", "/api/state").status, 200);
}

TEST(Server, AcceptWaitsWhenFileDescriptorsRunOutAndServesOnceTheyAreBack) {
  Served s;
  // Leave the process a few descriptors more than it has, then take them all with connections:
  // the server's accept finds none for the next one.
  rlimit old{};
  ASSERT_EQ(::getrlimit(RLIMIT_NOFILE, &old), 0);
  int open_now = 0;
  for (const auto& e : fs::directory_iterator("/proc/self/fd")) (void)e, ++open_now;
  rlimit tight = old;
  tight.rlim_cur = static_cast<rlim_t>(open_now + 16);
  ASSERT_EQ(::setrlimit(RLIMIT_NOFILE, &tight), 0);
  std::vector<int> taken;
  for (int i = 0; i < 64; ++i) {
    const int fd = stuck_client(s.port, "");
    if (fd < 0) break;
    taken.push_back(fd);
  }
  // It waited and tried again (still none): two backoffs.
  while (s.app->server().accept_backoffs() < 2) std::this_thread::yield();
  for (int fd : taken) ::close(fd);
  ASSERT_EQ(::setrlimit(RLIMIT_NOFILE, &old), 0);
  // With descriptors back, the connections waiting in the backlog and new ones are served.
  EXPECT_EQ(request(s.port, "GET", "/api/state").status, 200);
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

}  // namespace
}  // namespace pushbench::serve
