// A streaming viewer of the command socket: it holds a slot of the server's viewers while it
// lives and is woken by the frame hub; what it sends is its kind's (WebSocket or MJPEG). Newest
// frame only.
#pragma once

#include "server/net/server_impl.h"

namespace pushbench::server {

/// A streaming viewer: WebSocket (frames, state, events) or MJPEG (frames). Newest frame only.
class Viewer : public std::enable_shared_from_this<Viewer> {
 public:
  explicit Viewer(Server::Impl& s) : s_(s) { ++s_.viewers; }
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
  Server::Impl& s_;
  long sub_ = 0;
  long sent_seq_ = 0;
  bool writing_ = false;
  bool closed_ = false;
};

}  // namespace pushbench::server
