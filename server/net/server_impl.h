// Inside the command socket (server/net only): the server's shared state, which its listener,
// connections and viewers reach, and the Beast and Asio names they use.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <vector>

#include "server/net/beast.h"
#include "server/net/server.h"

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
  std::atomic<bool> stopping{false};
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
};

}  // namespace pushbench::server
