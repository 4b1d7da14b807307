#include "camera/mjpeg_server.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <thread>
#include <vector>

#include "camera/mjpeg_wire.h"
#include "engine/core/error.h"

namespace pushbench::camera {

using namespace mjpeg;

namespace {
constexpr int kMaxStreams = 4;
}  // namespace

struct MjpegServer::Impl {
  int listen_fd = -1;
  uint16_t port = 0;
  std::atomic<bool> stop{false};
  std::thread acceptor;
  std::mutex mu;
  std::condition_variable cv;
  std::shared_ptr<const std::vector<uint8_t>> latest;  // JPEG
  long seq = 0;
  int streams = 0;
  std::vector<std::thread> clients;

  void serve(int fd) {
    // The request line and headers, up to the blank line.
    std::string head;
    char buf[1024];
    while (head.find("\r\n\r\n") == std::string::npos && head.size() < kMaxHead) {
      if (!wait_readable(fd, 2000, stop)) break;
      const ssize_t k = ::recv(fd, buf, sizeof buf, 0);
      if (k <= 0) break;
      head.append(buf, static_cast<size_t>(k));
    }
    const bool stream = head.rfind("GET /stream.mjpg", 0) == 0;
    const bool still = head.rfind("GET /frame.jpg", 0) == 0;
    auto answer = [&](const std::string& status, const std::string& text) {
      const std::string r = "HTTP/1.0 " + status +
                            "\r\nContent-Type: text/plain\r\nConnection: close\r\n\r\n" + text +
                            "\n";
      send_all(fd, r.data(), r.size());
    };
    if (!stream && !still) {
      answer("404 Not Found", "robot-sim's camera: GET /stream.mjpg or /frame.jpg");
    } else if (still) {
      std::shared_ptr<const std::vector<uint8_t>> f;
      {
        std::lock_guard lk(mu);
        f = latest;
      }
      if (!f) {
        answer("503 Service Unavailable", "no frame yet");
      } else {
        const std::string h = "HTTP/1.0 200 OK\r\nContent-Type: image/jpeg\r\nContent-Length: " +
                              std::to_string(f->size()) + "\r\nConnection: close\r\n\r\n";
        if (send_all(fd, h.data(), h.size()))
          send_all(fd, reinterpret_cast<const char*>(f->data()), f->size());
      }
    } else {
      bool admitted = false;
      {
        std::lock_guard lk(mu);
        if (streams < kMaxStreams) ++streams, admitted = true;
      }
      if (!admitted) {
        answer("503 Service Unavailable", "too many streams");
      } else {
        const std::string h = std::string(
                                  "HTTP/1.0 200 OK\r\nContent-Type: "
                                  "multipart/x-mixed-replace; boundary=") +
                              kBoundary +
                              "\r\nCache-Control: no-cache\r\nConnection: close\r\n\r\n";
        bool ok = send_all(fd, h.data(), h.size());
        long sent = 0;
        while (ok && !stop) {
          std::shared_ptr<const std::vector<uint8_t>> f;
          {
            std::unique_lock lk(mu);
            cv.wait_for(lk, std::chrono::milliseconds(200), [&] { return stop || seq > sent; });
            if (stop) break;
            if (seq <= sent) continue;
            f = latest;
            sent = seq;
          }
          const std::string part =
              std::string("--") + kBoundary +
              "\r\nContent-Type: image/jpeg\r\nContent-Length: " + std::to_string(f->size()) +
              "\r\n\r\n";
          ok = send_all(fd, part.data(), part.size()) &&
               send_all(fd, reinterpret_cast<const char*>(f->data()), f->size()) &&
               send_all(fd, "\r\n", 2);
        }
        std::lock_guard lk(mu);
        --streams;
      }
    }
    ::close(fd);
  }

  void accept_loop() {
    while (!stop) {
      pollfd p{listen_fd, POLLIN, 0};
      if (::poll(&p, 1, 100) <= 0) continue;
      const int fd = ::accept(listen_fd, nullptr, nullptr);
      if (fd < 0) continue;
      std::lock_guard lk(mu);
      clients.emplace_back([this, fd] { serve(fd); });
    }
  }
};

MjpegServer::MjpegServer(uint16_t port) : impl_(std::make_unique<Impl>()) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) throw InputError(std::string("camera stream: socket: ") + std::strerror(errno));
  const int one = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || ::listen(fd, 8) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd);
    throw InputError("camera stream: cannot listen on 127.0.0.1:" + std::to_string(port) + ": " +
                     why);
  }
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  impl_->listen_fd = fd;
  impl_->port = ntohs(a.sin_port);
  impl_->acceptor = std::thread([this] { impl_->accept_loop(); });
}

MjpegServer::~MjpegServer() {
  impl_->stop = true;
  impl_->cv.notify_all();
  impl_->acceptor.join();
  std::vector<std::thread> clients;
  {
    std::lock_guard lk(impl_->mu);
    clients.swap(impl_->clients);
  }
  for (auto& t : clients) t.join();
  ::close(impl_->listen_fd);
}

uint16_t MjpegServer::port() const { return impl_->port; }

void MjpegServer::publish(const GrayImage& frame, int quality) {
  const cv::Mat m(frame.height, frame.width, CV_8UC1, const_cast<uint8_t*>(frame.pixels.data()));
  auto jpeg = std::make_shared<std::vector<uint8_t>>();
  cv::imencode(".jpg", m, *jpeg, {cv::IMWRITE_JPEG_QUALITY, quality});
  {
    std::lock_guard lk(impl_->mu);
    impl_->latest = std::move(jpeg);
    ++impl_->seq;
  }
  impl_->cv.notify_all();
}

}  // namespace pushbench::camera
