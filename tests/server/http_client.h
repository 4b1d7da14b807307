// A minimal blocking HTTP/1.1 client on POSIX sockets, for the server's tests and benchmark:
// raw requests (malformed ones included), one connection each, bounded waits.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cctype>
#include <map>
#include <string>
#include <vector>

namespace pushbench::test {

struct Resp {
  int status = 0;
  std::map<std::string, std::string> headers;  // lower-case names
  std::string body;
};

/// A connection to the server on loopback `port`, or -1; with `receive_buffer` (bytes) a small
/// receive buffer for a client that is meant not to read.
inline int connect_to(int port, int receive_buffer = 0) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return -1;
  if (receive_buffer > 0)
    ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &receive_buffer, sizeof receive_buffer);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

inline void send_all(int fd, const std::string& s) {
  size_t off = 0;
  while (off < s.size()) {
    const ssize_t n = ::send(fd, s.data() + off, s.size() - off, MSG_NOSIGNAL);
    if (n <= 0) return;
    off += static_cast<size_t>(n);
  }
}

/// Reads until the server closes (or 30 s pass: a hang fails the test instead of blocking it).
inline std::string read_all(int fd) {
  std::string out;
  char buf[65536];
  while (true) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 30000) <= 0) break;
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n <= 0) break;
    out.append(buf, static_cast<size_t>(n));
  }
  return out;
}

inline Resp parse(const std::string& raw) {
  Resp r;
  const size_t end = raw.find("\r\n\r\n");
  if (raw.rfind("HTTP/1.1 ", 0) != 0 || end == std::string::npos) return r;
  r.status = std::stoi(raw.substr(9, 3));
  size_t pos = raw.find("\r\n") + 2;
  while (pos < end) {
    const size_t nl = raw.find("\r\n", pos);
    const std::string line = raw.substr(pos, nl - pos);
    const size_t colon = line.find(':');
    std::string name = line.substr(0, colon);
    for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    r.headers[name] = line.substr(colon + 2);
    pos = nl + 2;
  }
  r.body = raw.substr(end + 4);
  return r;
}

/// One raw request on its own connection (Connection: close), the whole answer.
inline Resp raw_request(int port, const std::string& raw) {
  const int fd = connect_to(port);
  if (fd < 0) return {};
  send_all(fd, raw);
  Resp r = parse(read_all(fd));
  ::close(fd);
  return r;
}

inline std::string request_text(int port, const std::string& method, const std::string& target,
                                const std::string& body, const std::vector<std::string>& headers,
                                const std::string& token) {
  std::string s = method + " " + target + " HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
                  "\r\nConnection: close\r\n";
  if (!token.empty()) s += "Authorization: Bearer " + token + "\r\n";
  for (const auto& h : headers) s += h + "\r\n";
  if (!body.empty() || method == "POST" || method == "PUT")
    s += "Content-Length: " + std::to_string(body.size()) + "\r\n";
  return s + "\r\n" + body;
}

/// One request with a Bearer token (none when empty) on its own connection.
inline Resp http_request(int port, const std::string& method, const std::string& target,
                         const std::string& body = "", const std::vector<std::string>& headers = {},
                         const std::string& token = "") {
  return raw_request(port, request_text(port, method, target, body, headers, token));
}

}  // namespace pushbench::test
