#include "server/net/http_connection.h"

#include <type_traits>

#include "server/net/mjpeg_viewer.h"
#include "server/net/ws_viewer.h"

namespace pushbench::server {

namespace {

http::response<http::string_body> to_beast(const HttpResponse& r, unsigned version,
                                           bool keep_alive) {
  http::response<http::string_body> res{static_cast<http::status>(r.status), version};
  res.set(http::field::server, "pushbench");
  res.set(http::field::content_type, r.content_type);
  res.set("X-Content-Type-Options", "nosniff");
  res.set("X-Frame-Options", "DENY");
  for (const auto& [k, v] : r.headers) res.set(k, v);
  res.body() = r.body;
  res.keep_alive(keep_alive);
  res.prepare_payload();
  return res;
}

HttpRequest from_beast(const http::request<http::string_body>& req) {
  HttpRequest r;
  r.method = std::string(req.method_string());
  r.target = std::string(req.target());
  for (const auto& f : req) {
    std::string name(f.name_string());
    for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    // Repeated headers: the first wins (a second Host or Origin cannot override the first).
    r.headers.emplace(std::move(name), std::string(f.value()));
  }
  r.body = req.body();
  return r;
}

}  // namespace

template <class Stream>
void HttpConn<Stream>::start() {
  if constexpr (std::is_same_v<Stream, TlsStream>) {
    // The handshake within the read timeout too: a client that never finishes it is dropped.
    tcp().expires_after(ms(s_.opt.read_timeout));
    auto self = this->shared_from_this();
    stream_.async_handshake(net::ssl::stream_base::server, [self](beast::error_code ec) {
      if (ec) {
        beast::error_code e;
        self->tcp().socket().shutdown(tcp::socket::shutdown_both, e);
        return;
      }
      self->read();
    });
  } else {
    read();
  }
}

template <class Stream>
void HttpConn<Stream>::close() {
  if (upgraded_) return;  // the stream now belongs to a viewer, which closes itself
  auto self = this->shared_from_this();
  net::post(stream_.get_executor(), [self] {
    // A request at the router, or an answer being written, is answered first (without
    // keep-alive, as the server stops); the connection closes after the write.
    if (self->answering_) return;
    beast::error_code ec;
    self->tcp().socket().shutdown(tcp::socket::shutdown_both, ec);
    self->tcp().close();
  });
}

template <class Stream>
void HttpConn<Stream>::read() {
  parser_.emplace();
  parser_->header_limit(static_cast<std::uint32_t>(s_.opt.header_limit));
  // Beast checks a Content-Length against the limit while it reads the header, before the
  // route is known: let the largest route's through here and check the route's below.
  parser_->body_limit(std::max(s_.opt.router.max_body, s_.opt.router.max_strategy));
  // The whole request (headers and body) within the read timeout: slow clients are dropped.
  tcp().expires_after(first_ ? ms(s_.opt.read_timeout) : ms(s_.opt.idle_timeout));
  first_ = false;
  auto self = this->shared_from_this();
  http::async_read_header(stream_, buffer_, *parser_,
                          [self](beast::error_code ec, size_t) { self->on_header(ec); });
}

template <class Stream>
void HttpConn<Stream>::on_header(beast::error_code ec) {
  if (ec) return fail(ec);
  tcp().expires_after(ms(s_.opt.read_timeout));
  const auto& h = parser_->get();
  limit_ = body_limit_for(std::string(h.method_string()), std::string(h.target()), s_.opt.router);
  if (const auto len = parser_->content_length(); len && *len > limit_)
    return fail(http::error::body_limit);
  parser_->body_limit(limit_);  // counts chunked bodies as they come
  if (parser_->is_done()) return on_request();
  // Who asks is known from the head: a stranger's body is not read, and the connection closes.
  if (auto denied = s_.router->admit(from_beast(h))) return write(*denied, false);
  auto self = this->shared_from_this();
  http::async_read(stream_, buffer_, *parser_, [self](beast::error_code e, size_t) {
    if (e) return self->fail(e);
    self->on_request();
  });
}

template <class Stream>
void HttpConn<Stream>::fail(beast::error_code ec) {
  // Answer what can be answered, then close; timeouts and closed sockets just close.
  if (ec == http::error::body_limit)
    return reply_and_close(
        413, "request body too large (at most " + std::to_string(limit_) + " bytes here)");
  if (ec == http::error::header_limit) return reply_and_close(431, "request headers too large");
  if (ec == http::error::end_of_stream || ec == beast::error::timeout ||
      ec == net::error::operation_aborted || ec == net::error::connection_reset ||
      ec == net::error::eof) {
    beast::error_code e;
    tcp().socket().shutdown(tcp::socket::shutdown_both, e);
    return;
  }
  reply_and_close(400, "malformed request: " + ec.message());
}

template <class Stream>
void HttpConn<Stream>::reply_and_close(int status, const std::string& message) {
  HttpResponse r;
  r.status = status;
  r.body = error_json(message);
  write(r, false);
}

template <class Stream>
void HttpConn<Stream>::on_request() {
  http::request<http::string_body> req = parser_->release();
  const HttpRequest plain = from_beast(req);
  auto self = this->shared_from_this();
  answering_ = true;
  // The router may wait for the engine (one tick at most): never on an I/O thread.
  net::post(s_.workers, [self, plain, req = std::move(req)]() mutable {
    HttpResponse res = self->s_.router->handle(plain);
    net::post(self->stream_.get_executor(),
              [self, res = std::move(res), req = std::move(req)]() mutable {
                self->respond(res, std::move(req));
              });
  });
}

template <class Stream>
void HttpConn<Stream>::respond(HttpResponse& res, http::request<http::string_body> req) {
  if (res.upgrade != Upgrade::kNone && s_.stopping) {
    HttpResponse gone;
    gone.status = 503;
    gone.body = error_json("the server is stopping");
    return write(gone, false);
  }
  if (res.upgrade != Upgrade::kNone) {
    if (s_.viewers.load() >= s_.opt.max_viewers) {
      HttpResponse busy;
      busy.status = 503;
      busy.body = error_json("too many viewers (" + std::to_string(s_.opt.max_viewers) +
                             "); close one and retry");
      busy.headers.push_back({"Retry-After", "5"});
      return write(busy, req.keep_alive());
    }
    if (res.upgrade == Upgrade::kWebSocket) {
      if (!websocket::is_upgrade(req)) {
        HttpResponse bad;
        bad.status = 400;
        bad.body = error_json("/ws needs a WebSocket upgrade request", "upgrade");
        return write(bad, req.keep_alive());
      }
      upgraded_ = true;
      auto v = std::make_shared<WsViewer<Stream>>(s_, std::move(slot_), std::move(stream_));
      s_.track(v);
      v->start(std::move(req));
    } else {
      upgraded_ = true;
      auto v = std::make_shared<MjpegViewer<Stream>>(s_, std::move(slot_), std::move(stream_));
      s_.track(v);
      v->start();
    }
    return;
  }
  // After a refusal the connection is not kept for the next try.
  const bool refused = res.status == 401 || res.status == 403;
  write(res, req.keep_alive() && res.status < 500 && !refused);
}

template <class Stream>
void HttpConn<Stream>::write(const HttpResponse& r, bool keep_alive) {
  auto res = std::make_shared<http::response<http::string_body>>(
      to_beast(r, 11, keep_alive && !s_.stopping));
  auto self = this->shared_from_this();
  tcp().expires_after(ms(s_.opt.write_timeout));
  answering_ = true;
  http::async_write(stream_, *res, [self, res](beast::error_code ec, size_t) {
    self->answering_ = false;
    if (ec || !res->keep_alive() || self->s_.stopping) {
      beast::error_code e;
      self->tcp().socket().shutdown(tcp::socket::shutdown_send, e);
      return;
    }
    self->read();
  });
}

template class HttpConn<PlainStream>;
template class HttpConn<TlsStream>;

}  // namespace pushbench::server
