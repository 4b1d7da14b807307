// One HTTP connection of the command socket, plain or over TLS: (after the TLS handshake) reads
// each request within the limits and the read timeout, hands it to the router on a worker (never
// on an I/O thread), writes the answer, and hands the stream to a viewer when the answer is an
// upgrade.
#pragma once

#include <optional>

#include "server/net/server_impl.h"
#include "server/net/tls.h"

namespace pushbench::server {

/// Stream: PlainStream or TlsStream (tls.h).
template <class Stream>
class HttpConn : public std::enable_shared_from_this<HttpConn<Stream>> {
 public:
  /// The stream's own arguments: the socket, and for TLS the server's context.
  template <class... Args>
  explicit HttpConn(Server::Impl& s, Args&&... stream_args)
      : s_(s),
        slot_(std::make_unique<ConnectionSlot>(s)),
        stream_(std::forward<Args>(stream_args)...) {}
  void start();
  void close();

 private:
  void read();
  void on_header(beast::error_code ec);
  void fail(beast::error_code ec);
  void reply_and_close(int status, const std::string& message);
  void on_request();
  void respond(HttpResponse& res, http::request<http::string_body> req);
  void write(const HttpResponse& r, bool keep_alive);
  beast::tcp_stream& tcp() { return beast::get_lowest_layer(stream_); }

  Server::Impl& s_;
  std::unique_ptr<ConnectionSlot> slot_;  // counted until closed, or handed to a viewer
  Stream stream_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  size_t limit_ = 0;                   // body limit of the request being read (bytes)
  std::atomic<bool> upgraded_{false};  // the socket went to a viewer
  bool first_ = true;
  bool answering_ = false;  // a request at the router or its answer being written (on the strand)
};

}  // namespace pushbench::server
