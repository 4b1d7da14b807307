// A UDP socket for the robot link, IPv4, POSIX underneath (kept in udp_socket.cpp). One per
// side: the robot binds to its port and answers whoever sent; the controller connects to the
// robot's address.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

namespace pushbench::link {

/// The socket could not be made, bound or used: says which and why (errno's text).
struct LinkError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// "udp://HOST:PORT" split and checked: HOST a dotted IPv4 address or "localhost", PORT 1-65535.
struct UdpAddress {
  std::string host;
  uint16_t port = 0;
};
UdpAddress parse_udp_url(const std::string& url);  // throws LinkError naming the url
/// True for an address of this machine's loopback (127.0.0.0/8, "localhost").
bool is_loopback(const std::string& host);

/// Who sent a datagram (IPv4 address and port, host order), for the robot's sessions.
struct UdpPeer {
  uint32_t address = 0;
  uint16_t port = 0;
  bool operator==(const UdpPeer& o) const { return address == o.address && port == o.port; }
  std::string text() const;  // "a.b.c.d:port"
};

/// Whether a send or receive that failed with `err` lost only its datagram, the socket still
/// good: nobody listening (an earlier datagram's ICMP), no route or host for now (a Wi-Fi roam,
/// an interface going down), a full buffer, an interrupted call. The link's silence rule then
/// judges the robot; any other error is the socket's own and ends the link.
bool loses_only_this_datagram(int err);

class UdpSocket {
 public:
  /// Bound to `port` on the interface of `host` (0.0.0.0: all of them; 0: any free port, see
  /// port()). Loopback unless asked: a robot is reached from elsewhere only when meant to be.
  static UdpSocket bind(uint16_t port, const std::string& host = "127.0.0.1");
  /// Sending to and receiving from `to` only.
  static UdpSocket connect(const UdpAddress& to);
  UdpSocket(UdpSocket&&) noexcept;
  UdpSocket& operator=(UdpSocket&&) noexcept;
  ~UdpSocket();

  uint16_t port() const;  // the local port
  /// Sends to the connected address, or (bound) to whoever sent the last datagram received.
  /// A datagram the network refuses (nobody listening yet) is not an error: UDP may lose any.
  void send(const std::string& datagram);
  /// Sends to `to` (a bound socket answering one peer among several).
  void send_to(const std::string& datagram, const UdpPeer& to);
  /// The next datagram, waiting up to `timeout_ms` (0: only what is there); nullopt if none.
  /// `from`, when given, gets its sender.
  std::optional<std::string> receive(int timeout_ms, UdpPeer* from = nullptr);

 private:
  struct Impl;
  explicit UdpSocket(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace pushbench::link
