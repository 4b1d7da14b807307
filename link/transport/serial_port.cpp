#include "link/transport/serial_port.h"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace pushbench::link {

namespace {
[[noreturn]] void fail(const std::string& what) {
  throw LinkError(what + ": " + std::strerror(errno));
}
void make_raw(int fd, const std::string& name) {
  termios t{};
  if (::tcgetattr(fd, &t) != 0) fail(name + ": not a serial port");
  ::cfmakeraw(&t);
  ::cfsetispeed(&t, B115200);
  ::cfsetospeed(&t, B115200);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB);
  if (::tcsetattr(fd, TCSANOW, &t) != 0) fail(name + ": cannot set 115200 8N1 raw");
}
}  // namespace

SerialPort SerialPort::open(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) fail("serial:" + path + ": cannot open");
  SerialPort p(fd);
  make_raw(fd, "serial:" + path);
  ::tcflush(fd, TCIOFLUSH);  // what was waiting from before the controller came is old
  return p;
}

SerialPort SerialPort::open_pty(std::string* slave) {
  const int fd = ::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) fail("pty: cannot open one");
  SerialPort p(fd);
  if (::grantpt(fd) != 0 || ::unlockpt(fd) != 0) fail("pty: cannot unlock");
  const char* name = ::ptsname(fd);
  if (!name) fail("pty: no name");
  *slave = name;
  // The slave's settings are what the controller's open will change; set the master raw too,
  // so that no byte is translated on the robot's side.
  termios t{};
  if (::tcgetattr(fd, &t) == 0) {
    ::cfmakeraw(&t);
    ::tcsetattr(fd, TCSANOW, &t);
  }
  return p;
}

SerialPort& SerialPort::operator=(SerialPort&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = o.fd_;
    o.fd_ = -1;
  }
  return *this;
}

SerialPort::~SerialPort() {
  if (fd_ >= 0) ::close(fd_);
}

bool SerialPort::write(const std::vector<uint8_t>& bytes, bool wait, size_t* written) {
  size_t at = 0;
  int waited_ms = 0;
  struct Count {
    size_t& at;
    size_t* out;
    ~Count() {
      if (out) *out = at;
    }
  } count{at, written};
  while (at < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + at, bytes.size() - at);
    if (n > 0) {
      at += static_cast<size_t>(n);
      continue;
    }
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) {
      if (!wait) return true;  // nobody reads: the line drops the bytes, as a cable would
      if (waited_ms >= 200) return false;  // a robot that reads nothing is as good as gone
      pollfd p{fd_, POLLOUT, 0};
      if (::poll(&p, 1, 20) < 0 && errno != EINTR) return false;
      waited_ms += 20;
      continue;
    }
    return false;
  }
  return true;
}

bool SerialPort::read(int timeout_ms, std::vector<uint8_t>& out) {
  pollfd p{fd_, POLLIN, 0};
  const int r = ::poll(&p, 1, timeout_ms);
  if (r < 0) return errno == EINTR;
  if (r == 0) return true;
  if (p.revents & (POLLERR | POLLNVAL)) return false;
  if ((p.revents & POLLHUP) && !(p.revents & POLLIN)) return false;
  uint8_t buf[512];
  for (;;) {
    const ssize_t n = ::read(fd_, buf, sizeof buf);
    if (n > 0) {
      out.insert(out.end(), buf, buf + n);
      continue;
    }
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) return true;
    return false;  // 0 (closed) or EIO (a pty's other side gone)
  }
}

}  // namespace pushbench::link
