// An MJPEG stream of the view (/api/stream.mjpg): multipart/x-mixed-replace, one JPEG part per
// new frame, the boundary right after each; a viewer that stops reading is dropped.
#pragma once

#include <array>

#include "server/net/viewer.h"

namespace pushbench::server {

class MjpegViewer final : public Viewer {
 public:
  MjpegViewer(Server::Impl& s, beast::tcp_stream&& stream)
      : Viewer(s), stream_(std::move(stream)) {}
  net::any_io_executor executor() override { return stream_.get_executor(); }

  void start() {
    auto self = std::static_pointer_cast<MjpegViewer>(shared_from_this());
    head_ = std::make_shared<std::string>(
        "HTTP/1.1 200 OK\r\nServer: pushbench\r\nContent-Type: multipart/x-mixed-replace; "
        "boundary=frame\r\n"
        "Cache-Control: no-store\r\nConnection: close\r\n\r\n--frame\r\n");
    writing_ = true;
    stream_.expires_after(ms(s_.opt.write_timeout));
    net::async_write(stream_, net::buffer(*head_), [self](beast::error_code ec, size_t) {
      self->writing_ = false;
      if (ec) return void(self->closed_ = true);
      self->subscribe();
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
    writing_ = true;
    stream_.expires_after(ms(s_.opt.write_timeout));  // a viewer that stops reading is dropped
    auto self = std::static_pointer_cast<MjpegViewer>(shared_from_this());
    net::async_write(stream_, bufs, [self](beast::error_code ec, size_t) {
      self->writing_ = false;
      if (ec) return void(self->closed_ = true);
      self->kick();
    });
    // Notice a client that closes: a read completes (EOF) or fails then.
    if (!reading_) {
      reading_ = true;
      stream_.socket().async_wait(tcp::socket::wait_read, [self](beast::error_code) {
        char b[256];
        beast::error_code e;
        if (self->stream_.socket().available(e) == 0) {
          self->closed_ = true;
          self->stream_.socket().close(e);
        } else {
          self->stream_.socket().read_some(net::buffer(b), e);  // ignore what a viewer sends
          self->reading_ = false;
        }
      });
    }
  }

  void close() override {
    auto self = std::static_pointer_cast<MjpegViewer>(shared_from_this());
    net::post(stream_.get_executor(), [self] {
      self->closed_ = true;
      beast::error_code ec;
      self->stream_.socket().shutdown(tcp::socket::shutdown_both, ec);
      self->stream_.close();
    });
  }

 private:
  beast::tcp_stream stream_;
  std::shared_ptr<std::string> head_;
  std::string part_head_;
  std::shared_ptr<const std::string> frame_;
  bool reading_ = false;
};

}  // namespace pushbench::server
