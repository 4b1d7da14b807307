// libFuzzer target: raw bytes into a whole connection of the command socket (server/net): the
// request heads and bodies as Beast parses them, the access checks on the head, the routes, the
// upgrades to the WebSocket and the MJPEG stream, and WebSocket frames after an upgrade. One
// server on a loopback port serves every input; each input is one connection that sends the
// bytes (with "@PORT@" replaced by the server's port, so that a corpus can name a valid Host),
// ends its sending, and reads until the server closes. The server must answer with valid HTTP
// (or nothing), close the connection within its timeouts, and go on serving; nothing may crash,
// hang or leak (ASan + UBSan in scripts/fuzz.sh).
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cctype>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <thread>

#include "fake_backend.h"
#include "fuzz_outcome.h"
#include "server/net/server.h"

namespace {

using namespace pushbench;
using namespace pushbench::server;

struct Fixture {
  fuzz::FakeBackend backend;
  FrameHub frames;
  std::unique_ptr<Server> server;
  std::thread io;
  int port = 0;
  Fixture() {
    ServerOptions o;
    o.port = 0;
    o.router.access.token = "fuzz-token-1234";
    o.router.files = {{"/", "<html></html>"}, {"/app.js", "//"}};
    o.read_timeout = 1.0;  // bounds an input that ends mid-request (its sending is ended anyway)
    o.idle_timeout = 1.0;
    o.write_timeout = 1.0;
    o.viewer_stall = 0.2;
    o.max_connections = 64;
    frames.publish(std::make_shared<std::string>("\xff\xd8jpeg\xff\xd9"));
    server = std::make_unique<Server>(o, backend, frames);
    port = server->start();
    io = std::thread([this] { server->run(); });
  }
  ~Fixture() {
    server->stop();
    io.join();
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

/// Sends `bytes` on a new connection, ends the sending, and reads until the server closes;
/// returns what came, or aborts when the server does not close within 10 s (a hang).
std::string talk(int port, const std::string& bytes) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  // Each connection from another loopback address (127.0.0.2 to 127.0.0.251): the server's
  // TIME_WAIT sockets of a million connections would otherwise use up one address's ephemeral
  // ports.
  static unsigned next = 0;
  sockaddr_in from{};
  from.sin_family = AF_INET;
  from.sin_addr.s_addr = htonl(INADDR_LOOPBACK + 1 + next++ % 250);
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&from), sizeof from) != 0 ||
      ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    std::fprintf(stderr, "connection_fuzz: cannot connect: %s\n", std::strerror(errno));
    std::abort();
  }
  // The server may close before all is sent (a refusal on the head): then sending stops.
  for (size_t at = 0; at < bytes.size();) {
    const ssize_t n = ::send(fd, bytes.data() + at, bytes.size() - at, MSG_NOSIGNAL);
    if (n <= 0) break;
    at += static_cast<size_t>(n);
  }
  ::shutdown(fd, SHUT_WR);
  std::string got;
  char buf[65536];
  for (int waited = 0;;) {
    pollfd p{fd, POLLIN, 0};
    const int r = ::poll(&p, 1, 100);
    if (r == 0) {
      if ((waited += 100) > 10000) {
        std::fprintf(stderr, "connection_fuzz: the server kept the connection open for 10 s\n");
        std::abort();
      }
      continue;
    }
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n <= 0) break;  // closed (or reset)
    got.append(buf, static_cast<size_t>(n));
  }
  // Closed with a reset: no TIME_WAIT left behind by a million connections.
  linger l{1, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_LINGER, &l, sizeof l);
  ::close(fd);
  return got;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Fixture& f = fixture();
  std::string in(reinterpret_cast<const char*>(data), size);
  for (size_t at = in.find("@PORT@"); at != std::string::npos; at = in.find("@PORT@", at))
    in.replace(at, 6, std::to_string(f.port));
  const std::string got = talk(f.port, in);
  // Every answer starts a valid status line; the outcome is the statuses, in order.
  if (!got.empty() && got.rfind("HTTP/1.1 ", 0) != 0) std::abort();  // not HTTP
  std::string statuses;
  for (size_t at = got.find("HTTP/1.1 "); at != std::string::npos;
       at = got.find("HTTP/1.1 ", at + 9)) {
    const std::string code = got.substr(at + 9, 3);
    if (code.size() == 3 && code[0] >= '1' && code[0] <= '5' && std::isdigit(code[1]) &&
        std::isdigit(code[2]) && got.compare(at + 12, 1, " ") == 0)
      statuses += (statuses.empty() ? "" : ",") + code;
  }
  fuzz::report(statuses.empty() ? "nothing" : statuses);
  // And the server goes on: a connection is answered (every 64th input, and the first).
  static long inputs = 0;
  if (inputs++ % 64 == 0 &&
      talk(f.port, "GET /api/state HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(f.port) +
                       "\r\nAuthorization: Bearer fuzz-token-1234\r\nConnection: close\r\n\r\n")
              .rfind("HTTP/1.1 200 ", 0) != 0)
    std::abort();
  return 0;
}
