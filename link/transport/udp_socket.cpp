#include "link/transport/udp_socket.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>

namespace pushbench::link {

struct UdpSocket::Impl {
  int fd = -1;
  bool connected = false;
  sockaddr_in peer{};  // bound: whoever sent last
  bool have_peer = false;
  ~Impl() {
    if (fd >= 0) ::close(fd);
  }
};

namespace {
[[noreturn]] void fail(const std::string& what) {
  throw LinkError(what + ": " + std::strerror(errno));
}
int make_socket() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) fail("udp: cannot make a socket");
  return fd;
}
}  // namespace

bool loses_only_this_datagram(int err) {
  switch (err) {
    case ECONNREFUSED:
    case EHOSTUNREACH:
    case ENETUNREACH:
    case EHOSTDOWN:
    case ENETDOWN:
    case ENOBUFS:
    case EAGAIN:  // EWOULDBLOCK
    case EINTR:
      return true;
    default:
      return false;
  }
}

UdpAddress parse_udp_url(const std::string& url) {
  const std::string scheme = "udp://";
  if (url.rfind(scheme, 0) != 0) throw LinkError(url + ": not a udp:// address (udp://HOST:PORT)");
  const std::string rest = url.substr(scheme.size());
  const size_t colon = rest.rfind(':');
  if (colon == std::string::npos || colon == 0) throw LinkError(url + ": expected udp://HOST:PORT");
  UdpAddress a;
  a.host = rest.substr(0, colon);
  if (a.host == "localhost") a.host = "127.0.0.1";
  in_addr ip{};
  if (::inet_pton(AF_INET, a.host.c_str(), &ip) != 1)
    throw LinkError(url + ": '" + a.host + "' is not an IPv4 address (a.b.c.d or localhost)");
  const std::string port = rest.substr(colon + 1);
  unsigned p = 0;
  const auto [end, ec] = std::from_chars(port.data(), port.data() + port.size(), p);
  if (port.empty() || ec != std::errc() || end != port.data() + port.size() || p == 0 || p > 65535)
    throw LinkError(url + ": port '" + port + "' is not in 1-65535");
  a.port = static_cast<uint16_t>(p);
  return a;
}

UdpSocket::UdpSocket(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
UdpSocket::UdpSocket(UdpSocket&&) noexcept = default;
UdpSocket& UdpSocket::operator=(UdpSocket&&) noexcept = default;
UdpSocket::~UdpSocket() = default;

bool is_loopback(const std::string& host) {
  in_addr ip{};
  if (::inet_pton(AF_INET, host == "localhost" ? "127.0.0.1" : host.c_str(), &ip) != 1)
    return false;
  return (ntohl(ip.s_addr) >> 24) == 127;
}

UdpSocket UdpSocket::bind(uint16_t port, const std::string& host) {
  auto impl = std::make_unique<Impl>();
  impl->fd = make_socket();
  sockaddr_in at{};
  at.sin_family = AF_INET;
  const std::string ip = host == "localhost" ? "127.0.0.1" : host;
  if (::inet_pton(AF_INET, ip.c_str(), &at.sin_addr) != 1)
    throw LinkError("udp: '" + host + "' is not an IPv4 address to bind (a.b.c.d or localhost)");
  at.sin_port = htons(port);
  if (::bind(impl->fd, reinterpret_cast<sockaddr*>(&at), sizeof at) < 0)
    fail("udp: cannot bind " + ip + ":" + std::to_string(port));
  return UdpSocket(std::move(impl));
}

UdpSocket UdpSocket::connect(const UdpAddress& to) {
  auto impl = std::make_unique<Impl>();
  impl->fd = make_socket();
  sockaddr_in at{};
  at.sin_family = AF_INET;
  at.sin_port = htons(to.port);
  if (::inet_pton(AF_INET, to.host.c_str(), &at.sin_addr) != 1)
    throw LinkError("udp: '" + to.host + "' is not an IPv4 address");
  if (::connect(impl->fd, reinterpret_cast<sockaddr*>(&at), sizeof at) < 0)
    fail("udp: cannot reach " + to.host + ":" + std::to_string(to.port));
  impl->connected = true;
  return UdpSocket(std::move(impl));
}

uint16_t UdpSocket::port() const {
  sockaddr_in at{};
  socklen_t n = sizeof at;
  if (::getsockname(impl_->fd, reinterpret_cast<sockaddr*>(&at), &n) < 0) fail("udp: getsockname");
  return ntohs(at.sin_port);
}

void UdpSocket::send(const std::string& d) {
  ssize_t n = 0;
  if (impl_->connected) {
    n = ::send(impl_->fd, d.data(), d.size(), MSG_NOSIGNAL);
  } else {
    if (!impl_->have_peer) return;  // nobody has spoken to us yet
    n = ::sendto(impl_->fd, d.data(), d.size(), MSG_NOSIGNAL,
                 reinterpret_cast<const sockaddr*>(&impl_->peer), sizeof impl_->peer);
  }
  if (n < 0 && !loses_only_this_datagram(errno)) fail("udp: cannot send");
}

std::string UdpPeer::text() const {
  return std::to_string(address >> 24) + "." + std::to_string((address >> 16) & 255) + "." +
         std::to_string((address >> 8) & 255) + "." + std::to_string(address & 255) + ":" +
         std::to_string(port);
}

void UdpSocket::send_to(const std::string& d, const UdpPeer& to) {
  sockaddr_in at{};
  at.sin_family = AF_INET;
  at.sin_addr.s_addr = htonl(to.address);
  at.sin_port = htons(to.port);
  const ssize_t n = ::sendto(impl_->fd, d.data(), d.size(), MSG_NOSIGNAL,
                             reinterpret_cast<const sockaddr*>(&at), sizeof at);
  if (n < 0 && !loses_only_this_datagram(errno)) fail("udp: cannot send");
}

std::optional<std::string> UdpSocket::receive(int timeout_ms, UdpPeer* sender) {
  while (true) {
    pollfd p{impl_->fd, POLLIN, 0};
    const int ready = ::poll(&p, 1, timeout_ms);
    if (ready < 0) {
      if (errno == EINTR) continue;
      fail("udp: poll");
    }
    if (ready == 0) return std::nullopt;
    char buf[2048];
    sockaddr_in from{};
    socklen_t n = sizeof from;
    const ssize_t got =
        ::recvfrom(impl_->fd, buf, sizeof buf, 0, reinterpret_cast<sockaddr*>(&from), &n);
    if (got < 0) {
      // A connected socket reports an earlier send's ICMP error here (nobody there yet, no
      // route now): that datagram is lost; go on.
      if (loses_only_this_datagram(errno)) {
        timeout_ms = 0;
        continue;
      }
      fail("udp: cannot receive");
    }
    if (!impl_->connected) impl_->peer = from, impl_->have_peer = true;
    if (sender) *sender = {ntohl(from.sin_addr.s_addr), ntohs(from.sin_port)};
    return std::string(buf, static_cast<size_t>(got));
  }
}

}  // namespace pushbench::link
