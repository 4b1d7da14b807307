#include "camera/mjpeg.h"

#include <arpa/inet.h>
#include <netdb.h>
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

#include "engine/core/error.h"

namespace pushbench::camera {

namespace {

constexpr int kMaxStreams = 4;
constexpr size_t kMaxHead = 8 * 1024;          // bytes of an HTTP head or a part's headers
constexpr size_t kMaxPart = 32 * 1024 * 1024;  // bytes of one JPEG
constexpr char kBoundary[] = "pushbenchframe";

bool send_all(int fd, const char* p, size_t n) {
  while (n > 0) {
    const ssize_t k = ::send(fd, p, n, MSG_NOSIGNAL);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    p += k, n -= static_cast<size_t>(k);
  }
  return true;
}

/// Reads until `fd` is readable or `timeout_ms` passes; false on timeout or `stop`.
bool wait_readable(int fd, int timeout_ms, const std::atomic<bool>& stop) {
  for (int waited = 0; waited < timeout_ms && !stop; waited += 50) {
    pollfd p{fd, POLLIN, 0};
    const int r = ::poll(&p, 1, 50);
    if (r > 0) return true;
    if (r < 0 && errno != EINTR) return false;
  }
  return false;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

bool is_http_url(const std::string& source) { return source.rfind("http://", 0) == 0; }

// ---- server ----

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

// ---- source ----

struct MjpegSource::Impl {
  std::string url;
  int fd = -1;
  std::atomic<bool> stop{false};
  std::thread reader;
  mutable std::mutex mu;
  GrayImage newest;
  long seq = 0, taken = 0;
  std::string error;
  std::string buf;  // bytes read, not yet used

  // Reads at least one more byte into buf; false at the end of the stream or on stop.
  bool fill() {
    char tmp[64 * 1024];
    for (;;) {
      if (stop) return false;
      if (!wait_readable(fd, 1000, stop)) continue;  // a frozen camera: keep waiting
      const ssize_t k = ::recv(fd, tmp, sizeof tmp, 0);
      if (k < 0 && errno == EINTR) continue;
      if (k <= 0) return false;
      buf.append(tmp, static_cast<size_t>(k));
      return true;
    }
  }
  void fail(const std::string& why) {
    std::lock_guard lk(mu);
    if (error.empty()) error = url + ": " + why;
  }
  // One part: headers, then Content-Length bytes, or bytes up to the JPEG's end marker.
  bool read_part() {
    size_t end;
    while ((end = buf.find("\r\n\r\n")) == std::string::npos) {
      if (buf.size() > kMaxHead) return fail("a part's headers run past 8 KiB"), false;
      if (!fill()) return fail("the stream ended"), false;
    }
    const std::string headers = lower(buf.substr(0, end));
    buf.erase(0, end + 4);
    std::vector<uint8_t> jpeg;
    const size_t cl = headers.find("content-length:");
    if (cl != std::string::npos) {
      const long n = std::strtol(headers.c_str() + cl + 15, nullptr, 10);
      if (n <= 0 || static_cast<size_t>(n) > kMaxPart)
        return fail("a part's Content-Length is " + std::to_string(n)), false;
      while (buf.size() < static_cast<size_t>(n))
        if (!fill()) return fail("the stream ended inside a frame"), false;
      jpeg.assign(buf.begin(), buf.begin() + n);
      buf.erase(0, static_cast<size_t>(n));
    } else {
      size_t eoi;
      while ((eoi = buf.find("\xff\xd9")) == std::string::npos) {
        if (buf.size() > kMaxPart) return fail("a part runs past 32 MiB without a JPEG end"), false;
        if (!fill()) return fail("the stream ended inside a frame"), false;
      }
      jpeg.assign(buf.begin(), buf.begin() + static_cast<long>(eoi) + 2);
      buf.erase(0, eoi + 2);
    }
    const cv::Mat m = cv::imdecode(jpeg, cv::IMREAD_GRAYSCALE);
    if (m.empty() || !frame_size_problem(m.cols, m.rows).empty())
      return fail("a part is no JPEG frame the tracker can read"), false;
    GrayImage g;
    g.width = m.cols, g.height = m.rows;
    g.pixels.assign(m.data, m.data + static_cast<size_t>(m.cols) * m.rows);
    std::lock_guard lk(mu);
    newest = std::move(g);
    ++seq;
    return true;
  }
  void run() {
    for (;;) {
      // Skip to the next part's headers: past the boundary line.
      size_t b;
      while ((b = buf.find("--")) == std::string::npos ||
             buf.find("\r\n", b) == std::string::npos) {
        if (buf.size() > kMaxHead) buf.erase(0, buf.size() - 2);
        if (!fill()) return fail("the stream ended");
      }
      buf.erase(0, buf.find("\r\n", b) + 2);
      if (!read_part()) return;
    }
  }
};

MjpegSource::MjpegSource(const std::string& url) : impl_(std::make_unique<Impl>()) {
  impl_->url = url;
  if (!is_http_url(url)) throw InputError("--camera " + url + ": not an http:// URL");
  const std::string rest = url.substr(7);
  const size_t slash = rest.find('/');
  const std::string hostport = rest.substr(0, slash);
  const std::string path = slash == std::string::npos ? "/" : rest.substr(slash);
  const size_t colon = hostport.rfind(':');
  const std::string host = hostport.substr(0, colon);
  const std::string port = colon == std::string::npos ? "80" : hostport.substr(colon + 1);
  addrinfo hints{}, *res = nullptr;
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_STREAM;
  if (host.empty() || ::getaddrinfo(host.c_str(), port.c_str(), &hints, &res) != 0 || !res)
    throw InputError("--camera " + url + ": cannot resolve '" + hostport + "'");
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  const bool connected = fd >= 0 && ::connect(fd, res->ai_addr, res->ai_addrlen) == 0;
  const std::string why = std::strerror(errno);
  ::freeaddrinfo(res);
  if (!connected) {
    if (fd >= 0) ::close(fd);
    throw InputError("--camera " + url + ": cannot connect: " + why);
  }
  impl_->fd = fd;
  const std::string req = "GET " + path + " HTTP/1.0\r\nHost: " + hostport + "\r\n\r\n";
  auto refuse = [&](const std::string& what) {
    ::close(fd);
    impl_->fd = -1;
    throw InputError("--camera " + url + ": " + what);
  };
  if (!send_all(fd, req.data(), req.size())) refuse("cannot send the request");
  size_t end;
  while ((end = impl_->buf.find("\r\n\r\n")) == std::string::npos) {
    if (impl_->buf.size() > kMaxHead) refuse("the response's head runs past 8 KiB");
    if (!wait_readable(fd, 3000, impl_->stop)) refuse("no answer within 3 s");
    if (!impl_->fill()) refuse("the server closed the connection without an answer");
  }
  const std::string head = impl_->buf.substr(0, end);
  impl_->buf.erase(0, end + 4);
  const std::string status = head.substr(0, head.find("\r\n"));
  if (status.find(" 200") == std::string::npos) refuse("answered '" + status + "', not 200");
  if (lower(head).find("multipart/") == std::string::npos)
    refuse("is not an MJPEG stream (no multipart Content-Type)");
  impl_->reader = std::thread([this] { impl_->run(); });
}

MjpegSource::~MjpegSource() {
  impl_->stop = true;
  if (impl_->reader.joinable()) impl_->reader.join();
  if (impl_->fd >= 0) ::close(impl_->fd);
}

bool MjpegSource::grab(double now, GrayImage& out) {
  std::lock_guard lk(impl_->mu);
  if (impl_->seq == impl_->taken) return false;
  impl_->taken = impl_->seq;
  out = impl_->newest;  // a copy: the reader goes on into `newest`
  out.time = now;
  return true;
}

bool MjpegSource::frame_waiting() const {
  std::lock_guard lk(impl_->mu);
  return impl_->seq != impl_->taken;
}

long MjpegSource::frames() const {
  std::lock_guard lk(impl_->mu);
  return impl_->seq;
}

std::string MjpegSource::error() const {
  std::lock_guard lk(impl_->mu);
  return impl_->error;
}

}  // namespace pushbench::camera
