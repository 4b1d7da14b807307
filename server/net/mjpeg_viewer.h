// An MJPEG stream of the view (/api/stream.mjpg): multipart/x-mixed-replace, one JPEG part per
// new frame, the boundary right after each; a viewer that stops reading is dropped (the watch).
#pragma once

#include <array>

#include "server/net/tls.h"
#include "server/net/viewer.h"

namespace pushbench::server {

/// Stream: PlainStream or TlsStream (the TLS handshake already done).
template <class Stream>
class MjpegViewer final : public Viewer {
 public:
  MjpegViewer(Server::Impl& s, std::unique_ptr<ConnectionSlot> slot, Stream&& stream)
      : Viewer(s, std::move(slot)), stream_(std::move(stream)) {}
  net::any_io_executor executor() override { return stream_.get_executor(); }

  void start() {
    auto self = std::static_pointer_cast<MjpegViewer>(shared_from_this());
    head_ = std::make_shared<std::string>(
        "HTTP/1.1 200 OK\r\nServer: pushbench\r\nContent-Type: multipart/x-mixed-replace; "
        "boundary=frame\r\n"
        "Cache-Control: no-store\r\nConnection: close\r\n\r\n--frame\r\n");
    tcp().expires_never();  // the watch drops a viewer that stalls
    small_send_buffer(tcp().socket());
    began_write();
    watch();
    net::async_write(stream_, net::buffer(*head_), [self](beast::error_code ec, size_t) {
      self->writing_ = false;
      if (ec) return void(self->closed_ = true);
      self->subscribe();
      self->listen();
      self->kick();
    });
  }

  void kick() override {
    if (writing_ || closed_) return;
    const FrameHub::Frame f = s_.frames.latest();
    if (f.seq <= sent_seq_ || !f.jpeg) return;
    sent_seq_ = f.seq;
    frame_ = f.jpeg;
    // The boundary goes right after the frame: a browser shows a part when the next boundary
    // arrives, so a boundary sent only with the next frame would show every frame one late.
    part_head_ = "Content-Type: image/jpeg\r\nContent-Length: " + std::to_string(frame_->size()) +
                 "\r\n\r\n";
    static const std::string tail = "\r\n--frame\r\n";
    const std::array<net::const_buffer, 3> bufs{net::buffer(part_head_), net::buffer(*frame_),
                                                net::buffer(tail)};
    began_write();
    auto self = std::static_pointer_cast<MjpegViewer>(shared_from_this());
    net::async_write(stream_, bufs, [self](beast::error_code ec, size_t) {
      self->writing_ = false;
      if (ec) return void(self->closed_ = true);
      self->kick();
    });
  }

  void close() override {
    auto self = std::static_pointer_cast<MjpegViewer>(shared_from_this());
    net::post(stream_.get_executor(), [self] {
      self->closed_ = true;
      self->stop_watch();
      beast::error_code ec;
      self->tcp().socket().shutdown(tcp::socket::shutdown_both, ec);
      self->tcp().close();
    });
  }

 private:
  /// Notices a client that closes, whatever it sent after its request: reads (through TLS, if
  /// any) and drops what comes until the end of the stream or an error, then closes. Armed
  /// once, re-armed by itself, not by the frames (which may stop).
  void listen() {
    auto self = std::static_pointer_cast<MjpegViewer>(shared_from_this());
    stream_.async_read_some(net::buffer(in_), [self](beast::error_code ec, size_t) {
      if (ec) return self->close();  // the end of the stream, or the client gone
      if (!self->closed_) self->listen();
    });
  }
  beast::tcp_stream& tcp() { return beast::get_lowest_layer(stream_); }

  Stream stream_;
  std::array<char, 256> in_{};  // what a viewer sends, dropped
  std::shared_ptr<std::string> head_;
  std::string part_head_;
  std::shared_ptr<const std::string> frame_;
};

}  // namespace pushbench::server
