// A streaming viewer of the command socket: it holds a slot of the server's viewers while it
// lives and is woken by the frame hub; what it sends is its kind's (WebSocket or MJPEG). Newest
// frame only. A viewer that takes no frame (a write not done) for the server's viewer_stall is
// dropped, whatever else it sends, and its socket buffers little, so that "taken" is close to
// "read".
#pragma once

#include <algorithm>
#include <chrono>
#include <optional>

#include "server/net/server_impl.h"

namespace pushbench::server {

/// A streaming viewer: WebSocket (frames, state, events) or MJPEG (frames). Newest frame only.
class Viewer : public std::enable_shared_from_this<Viewer> {
 public:
  Viewer(Server::Impl& s, std::unique_ptr<ConnectionSlot> slot) : s_(s), slot_(std::move(slot)) {
    ++s_.viewers;
  }
  virtual ~Viewer() {
    if (sub_) s_.frames.unsubscribe(sub_);
    --s_.viewers;
  }
  void subscribe() {
    std::weak_ptr<Viewer> self = shared_from_this();
    sub_ = s_.frames.subscribe([self, this] {
      if (auto p = self.lock()) net::post(executor(), [p] { p->kick(); });
    });
  }
  virtual net::any_io_executor executor() = 0;
  virtual void kick() = 0;  // on the connection's executor: send what is newest, if idle
  virtual void close() = 0;

 protected:
  /// A write starts now (on the executor): the stall counts from here until it is done.
  void began_write() {
    writing_ = true;
    write_started_ = std::chrono::steady_clock::now();
  }
  /// Keeps the socket's send buffer small (the kernel doubles it): a viewer that stops reading
  /// then stalls a write within a frame or two, not after megabytes.
  static void small_send_buffer(tcp::socket& socket) {
    beast::error_code ec;
    socket.set_option(net::socket_base::send_buffer_size(128 * 1024), ec);
  }
  /// Starts the watch, on the executor: every quarter of the stall (at most 1 s) it looks
  /// whether a write has waited longer than the stall, and closes the viewer if so.
  void watch() {
    if (!watchdog_) watchdog_.emplace(executor());
    const double period = std::min(1.0, s_.opt.viewer_stall / 4);
    watchdog_->expires_after(ms(period));
    auto self = shared_from_this();
    watchdog_->async_wait([self](beast::error_code ec) {
      if (ec || self->closed_) return;
      if (self->writing_ &&
          std::chrono::steady_clock::now() - self->write_started_ > ms(self->s_.opt.viewer_stall))
        return self->close();
      self->watch();
    });
  }
  void stop_watch() {
    if (watchdog_) watchdog_->cancel();
  }

  Server::Impl& s_;
  std::unique_ptr<ConnectionSlot> slot_;
  std::optional<net::steady_timer> watchdog_;
  std::chrono::steady_clock::time_point write_started_{};
  long sub_ = 0;
  long sent_seq_ = 0;
  bool writing_ = false;
  bool closed_ = false;
};

}  // namespace pushbench::server
