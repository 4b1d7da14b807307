// The page's WebSocket (/ws): job events as they come, the state at 10 Hz, and the newest frame
// of the view; keep-alive pings drop a viewer that stops answering, and the viewers' watch one
// that answers pings but takes no frame.
#pragma once

#include "server/net/tls.h"
#include "server/net/viewer.h"

namespace pushbench::server {

/// Stream: PlainStream or TlsStream (the TLS handshake already done).
template <class Stream>
class WsViewer final : public Viewer {
 public:
  WsViewer(Server::Impl& s, std::unique_ptr<ConnectionSlot> slot, Stream&& stream)
      : Viewer(s, std::move(slot)), ws_(std::move(stream)) {}
  net::any_io_executor executor() override { return ws_.get_executor(); }

  void start(http::request<http::string_body> req) {
    beast::get_lowest_layer(ws_).expires_never();
    small_send_buffer(beast::get_lowest_layer(ws_).socket());
    websocket::stream_base::timeout t =
        websocket::stream_base::timeout::suggested(beast::role_type::server);
    t.idle_timeout = ms(s_.opt.write_timeout);  // a viewer that stops reading (no pong) is dropped
    t.keep_alive_pings = true;
    ws_.set_option(t);
    ws_.read_message_max(64 * 1024);
    auto self = std::static_pointer_cast<WsViewer>(shared_from_this());
    ws_.async_accept(req, [self](beast::error_code ec) {
      if (ec) return;
      self->subscribe();
      self->read();
      self->watch();
      self->kick();
    });
  }

  void kick() override {
    if (writing_ || closed_) return;
    auto self = std::static_pointer_cast<WsViewer>(shared_from_this());
    const auto now = std::chrono::steady_clock::now();
    // Events first (they are small and must not be lost), then the state at 10 Hz, then the frame.
    const std::vector<SessionEvent> ev = s_.backend.events_since(last_event_);
    if (!ev.empty()) {
      last_event_ = ev.back().seq;
      send_text("{\"type\":\"events\",\"events\":" + events_json(ev) + "}");
      return;
    }
    if (now - last_state_ > std::chrono::milliseconds(100)) {
      last_state_ = now;
      send_text("{\"type\":\"state\",\"state\":" +
                state_json(s_.backend.state(), s_.backend.geometry(), s_.backend.objects(),
                           s_.backend.scenes(), s_.viewers.load()) +
                "}");
      return;
    }
    const FrameHub::Frame f = s_.frames.latest();
    if (f.seq <= sent_seq_ || !f.jpeg) return;
    sent_seq_ = f.seq;
    began_write();
    frame_ = f.jpeg;  // kept alive until written
    ws_.binary(true);
    ws_.async_write(net::buffer(*frame_),
                    [self](beast::error_code ec, size_t) { self->written(ec); });
  }

  void close() override {
    auto self = std::static_pointer_cast<WsViewer>(shared_from_this());
    net::post(ws_.get_executor(), [self] {
      if (self->closed_) return;
      self->closed_ = true;
      self->stop_watch();
      beast::error_code ec;
      beast::get_lowest_layer(self->ws_).socket().shutdown(tcp::socket::shutdown_both, ec);
      beast::get_lowest_layer(self->ws_).close();
    });
  }

 private:
  void send_text(std::string text) {
    auto self = std::static_pointer_cast<WsViewer>(shared_from_this());
    began_write();
    text_ = std::make_shared<std::string>(std::move(text));
    ws_.binary(false);
    ws_.async_write(net::buffer(*text_),
                    [self](beast::error_code ec, size_t) { self->written(ec); });
  }
  void written(beast::error_code ec) {
    writing_ = false;
    if (ec) {
      closed_ = true;
      return;
    }
    kick();
  }
  void read() {
    auto self = std::static_pointer_cast<WsViewer>(shared_from_this());
    in_.clear();
    // The page sends nothing that matters; reading keeps control frames (ping, close) flowing.
    ws_.async_read(in_, [self](beast::error_code ec, size_t) {
      if (ec) return self->close();  // the viewer closed, went, or broke the protocol
      self->read();
    });
  }
  websocket::stream<Stream> ws_;
  beast::flat_buffer in_;
  std::shared_ptr<const std::string> frame_;
  std::shared_ptr<std::string> text_;
  long last_event_ = 0;
  std::chrono::steady_clock::time_point last_state_{};
};

}  // namespace pushbench::server
