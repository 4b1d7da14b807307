#include "camera/mjpeg_source.h"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <thread>
#include <vector>

#include "camera/frame_latch.h"
#include "camera/mjpeg_wire.h"
#include "engine/core/error.h"

namespace pushbench::camera {

using namespace mjpeg;

bool is_http_url(const std::string& source) { return source.rfind("http://", 0) == 0; }

struct MjpegSource::Impl {
  std::string url;
  int fd = -1;
  std::atomic<bool> stop{false};
  std::thread reader;
  FrameLatch frames;
  mutable std::mutex mu;  // guards `error`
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
    frames.put(g);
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

bool MjpegSource::grab(double now, GrayImage& out) { return impl_->frames.take(now, out); }

bool MjpegSource::frame_waiting() const { return impl_->frames.waiting(); }

long MjpegSource::frames() const { return impl_->frames.frames(); }

std::string MjpegSource::error() const {
  std::lock_guard lk(impl_->mu);
  return impl_->error;
}

}  // namespace pushbench::camera
