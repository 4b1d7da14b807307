// The command socket: HTTP/1.1 and one WebSocket on Boost.Beast (asynchronous: a viewer that
// stops reading costs no thread). Requests go to the Router on a small worker pool, so no I/O
// thread ever waits for the engine. Beast and Asio types stay in server/net's .cpp files and its
// inner headers (server_impl.h, http_connection.h, viewer.h, ws_viewer.h, mjpeg_viewer.h).
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <string>

#include "server/net/frame_hub.h"
#include "server/router/router.h"

namespace pushbench::server {

struct ServerOptions {
  std::string bind = "127.0.0.1";  // address to listen on
  int port = 8080;                 // 0 = any free port (tests)
  RouterOptions router;            // token, static files; hosts and port are filled in by start()
  std::vector<std::string>
      allow_hosts;             // further Host names clients may use (a DNS name of the machine)
  int max_viewers = 16;        // WebSocket + MJPEG streams at once; more get 503
  int max_connections = 64;    // connections at once (viewers included); the next gets 503, closed
  double viewer_stall = 30.0;  // s a viewer may go without taking a frame before it is dropped
  size_t header_limit = 64 * 1024;  // bytes of request line and headers
  double read_timeout = 10.0;       // s to read one whole request (slow clients are dropped)
  double idle_timeout = 10.0;       // s a kept-alive connection may wait for its next request
  double write_timeout = 30.0;      // s an answer's write may wait for a client that does not read
  std::string tls_cert;             // PEM certificate chain: serve HTTPS ("": plain HTTP)
  std::string tls_key;              // PEM private key of tls_cert
  int io_threads = 1;               // threads running the I/O
  int workers = 2;                  // threads running the router (they may wait for the engine)
};

class Server {
 public:
  /// `state_for_ws` gives the JSON the WebSocket sends as state (it must not block for long).
  Server(ServerOptions options, Backend& backend, FrameHub& frames);
  ~Server();
  /// Binds and listens (with TLS when the options name a certificate); returns the port. Throws
  /// InputError naming the address, or the certificate or key file, on failure.
  int start();
  /// Runs the I/O until stop(); call from one thread (it starts the others).
  void run();
  /// Closes the listener and every connection; run() returns. A request already taken is answered
  /// first (within write_timeout). Thread-safe, idempotent.
  void stop();
  int viewers() const;
  int connections() const;  // open now: HTTP connections and viewers
  /// Times accept found no file descriptor (EMFILE, ENFILE) and waited before trying again.
  long accept_backoffs() const;
  /// Host names the server answers to (for messages).
  const std::set<std::string>& hosts() const;

  struct Impl;  // server.cpp's (public so that its connection classes can name it)

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace pushbench::server
