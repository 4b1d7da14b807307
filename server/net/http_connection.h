// One HTTP connection of the command socket: reads each request within the limits and the read
// timeout, hands it to the router on a worker (never on an I/O thread), writes the answer, and
// hands the socket to a viewer when the answer is an upgrade.
#pragma once

#include <optional>

#include "server/net/server_impl.h"

namespace pushbench::server {

class HttpConn : public std::enable_shared_from_this<HttpConn> {
 public:
  HttpConn(Server::Impl& s, tcp::socket socket) : s_(s), stream_(std::move(socket)) {}
  void start() { read(); }
  void close();

 private:
  void read();
  void on_header(beast::error_code ec);
  void fail(beast::error_code ec);
  void reply_and_close(int status, const std::string& message);
  void on_request();
  void respond(HttpResponse& res, http::request<http::string_body> req);
  void write(const HttpResponse& r, bool keep_alive);

  Server::Impl& s_;
  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  size_t limit_ = 0;                   // body limit of the request being read (bytes)
  std::atomic<bool> upgraded_{false};  // the socket went to a viewer
  bool first_ = true;
};

}  // namespace pushbench::server
