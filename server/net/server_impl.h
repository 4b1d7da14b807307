// Inside the command socket (server/net only): the server's shared state, which its listener,
// connections and viewers reach, and the Beast and Asio names they use.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <vector>

#include "server/net/server.h"
#include "server/net/tls.h"

namespace pushbench::server {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;

/// Seconds as the milliseconds Beast's timers take.
inline std::chrono::milliseconds ms(double s) {
  return std::chrono::milliseconds(static_cast<long>(s * 1000.0));
}

struct Server::Impl {
  ServerOptions opt;
  Backend& backend;
  FrameHub& frames;
  net::io_context ioc;
  net::thread_pool workers;
  tcp::acceptor acceptor{ioc};
  std::unique_ptr<Router> router;
  std::atomic<int> viewers{0};
  std::atomic<int> connections{0};  // HTTP connections and viewers open (each counts itself)
  std::atomic<long> accept_backoffs{0};
  net::steady_timer accept_timer{ioc};     // the wait after accept ran out of file descriptors
  std::unique_ptr<net::ssl::context> tls;  // with --tls-cert and --tls-key: every connection TLS
  std::atomic<bool> stopping{false};
  // From the stop's sweep until run() is told to end: the answers already at the router are
  // written first, within the drain's bound (write_timeout).
  std::atomic<bool> draining{false};
  net::steady_timer drain_timer{ioc};
  // Open connections and viewers, to close on stop; entries of the ones gone are pruned.
  struct Open {
    std::weak_ptr<void> alive;
    std::function<void()> close;
  };
  std::mutex conns_mu;
  std::vector<Open> open;

  template <class T>
  void track(const std::shared_ptr<T>& c) {
    std::lock_guard lk(conns_mu);
    std::erase_if(open, [](const Open& o) { return o.alive.expired(); });
    std::weak_ptr<T> w = c;
    open.push_back({c, [w] {
                      if (auto p = w.lock()) p->close();
                    }});
  }

  Impl(ServerOptions o, Backend& b, FrameHub& f)
      : opt(std::move(o)), backend(b), frames(f), workers(std::max(1, opt.workers)) {}

  void accept();
  /// Ends run() if the stop's drain is under way (idempotent, any thread).
  void end_drain() {
    if (draining.exchange(false)) ioc.stop();
  }
  /// A connection over the limit: 503 and closed, its request unread.
  void refuse(tcp::socket socket);
};

/// Counts one open connection of the server for as long as it lives (an HTTP connection, then
/// the viewer it may become).
class ConnectionSlot {
 public:
  explicit ConnectionSlot(Server::Impl& s) : s_(&s) { ++s.connections; }
  ConnectionSlot(const ConnectionSlot&) = delete;
  ConnectionSlot& operator=(const ConnectionSlot&) = delete;
  /// The last connection gone ends the stop's drain.
  ~ConnectionSlot() {
    if (--s_->connections == 0 && s_->draining) s_->end_drain();
  }

 private:
  Server::Impl* s_;
};

}  // namespace pushbench::server
