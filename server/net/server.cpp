#include "server/net/server.h"

#include <ifaddrs.h>
#include <netdb.h>
#include <unistd.h>

#include <chrono>
#include <deque>
#include <thread>

#include "engine/core/error.h"
#include "server/net/beast.h"

namespace pushbench::server {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;

namespace {

std::chrono::milliseconds ms(double s) {
  return std::chrono::milliseconds(static_cast<long>(s * 1000.0));
}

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

/// Local names of this machine: loopback always, the bound address, and with a wildcard bind every
/// interface address and the host name.
std::set<std::string> local_hosts(const std::string& bind, const std::vector<std::string>& extra) {
  std::set<std::string> h{"127.0.0.1", "localhost", "[::1]"};
  const bool wildcard = bind == "0.0.0.0" || bind == "::";
  if (!wildcard) h.insert(bind.find(':') != std::string::npos ? "[" + bind + "]" : bind);
  if (wildcard) {
    ifaddrs* ifs = nullptr;
    if (getifaddrs(&ifs) == 0) {
      for (ifaddrs* i = ifs; i; i = i->ifa_next) {
        if (!i->ifa_addr || i->ifa_addr->sa_family != AF_INET) continue;
        char buf[NI_MAXHOST];
        if (getnameinfo(i->ifa_addr, sizeof(sockaddr_in), buf, sizeof buf, nullptr, 0,
                        NI_NUMERICHOST) == 0)
          h.insert(buf);
      }
      freeifaddrs(ifs);
    }
    char name[256] = {};
    if (gethostname(name, sizeof name - 1) == 0 && name[0]) {
      std::string n(name);
      for (char& c : n) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      h.insert(n);
    }
  }
  for (std::string e : extra) {
    for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    h.insert(e);
  }
  return h;
}

}  // namespace

struct Server::Impl {
  ServerOptions opt;
  Backend& backend;
  FrameHub& frames;
  net::io_context ioc;
  net::thread_pool workers;
  tcp::acceptor acceptor{ioc};
  std::unique_ptr<Router> router;
  std::atomic<int> viewers{0};
  std::atomic<bool> stopping{false};
  // Open connections and viewers, to close on stop; entries of the ones gone are pruned.
  struct Open {
    std::weak_ptr<void> alive;
    std::function<void()> close;
  };
  std::mutex conns_mu;
  std::vector<Open> open;

  template <class T>
  void track(const std::shared_ptr<T>& c) {
    std::lock_guard lk(conns_mu);
    std::erase_if(open, [](const Open& o) { return o.alive.expired(); });
    std::weak_ptr<T> w = c;
    open.push_back({c, [w] {
                      if (auto p = w.lock()) p->close();
                    }});
  }

  Impl(ServerOptions o, Backend& b, FrameHub& f)
      : opt(std::move(o)), backend(b), frames(f), workers(std::max(1, opt.workers)) {}

  void accept();
};

namespace {

/// A streaming viewer: WebSocket (frames, state, events) or MJPEG (frames). Newest frame only.
class Viewer : public std::enable_shared_from_this<Viewer> {
 public:
  explicit Viewer(Server::Impl& s) : s_(s) { ++s_.viewers; }
  virtual ~Viewer() {
    if (sub_) s_.frames.unsubscribe(sub_);
    --s_.viewers;
  }
  void subscribe() {
    std::weak_ptr<Viewer> self = shared_from_this();
    sub_ = s_.frames.subscribe([self, this] {
      if (auto p = self.lock()) net::post(executor(), [p] { p->kick(); });
    });
  }
  virtual net::any_io_executor executor() = 0;
  virtual void kick() = 0;  // on the connection's executor: send what is newest, if idle
  virtual void close() = 0;

 protected:
  Server::Impl& s_;
  long sub_ = 0;
  long sent_seq_ = 0;
  bool writing_ = false;
  bool closed_ = false;
};

class WsViewer final : public Viewer {
 public:
  WsViewer(Server::Impl& s, beast::tcp_stream&& stream) : Viewer(s), ws_(std::move(stream)) {}
  net::any_io_executor executor() override { return ws_.get_executor(); }

  void start(http::request<http::string_body> req) {
    beast::get_lowest_layer(ws_).expires_never();
    websocket::stream_base::timeout t =
        websocket::stream_base::timeout::suggested(beast::role_type::server);
    t.idle_timeout = ms(s_.opt.write_timeout);  // a viewer that stops reading (no pong) is dropped
    t.keep_alive_pings = true;
    ws_.set_option(t);
    ws_.read_message_max(64 * 1024);
    auto self = std::static_pointer_cast<WsViewer>(shared_from_this());
    ws_.async_accept(req, [self](beast::error_code ec) {
      if (ec) return;
      self->subscribe();
      self->read();
      self->kick();
    });
  }

  void kick() override {
    if (writing_ || closed_) return;
    auto self = std::static_pointer_cast<WsViewer>(shared_from_this());
    const auto now = std::chrono::steady_clock::now();
    // Events first (they are small and must not be lost), then the state at 10 Hz, then the frame.
    const std::vector<SessionEvent> ev = s_.backend.events_since(last_event_);
    if (!ev.empty()) {
      last_event_ = ev.back().seq;
      send_text("{\"type\":\"events\",\"events\":" + events_json(ev) + "}");
      return;
    }
    if (now - last_state_ > std::chrono::milliseconds(100)) {
      last_state_ = now;
      send_text("{\"type\":\"state\",\"state\":" +
                state_json(s_.backend.state(), s_.backend.geometry(), s_.backend.objects(),
                           s_.backend.scenes(), s_.viewers.load()) +
                "}");
      return;
    }
    const FrameHub::Frame f = s_.frames.latest();
    if (f.seq <= sent_seq_ || !f.jpeg) return;
    sent_seq_ = f.seq;
    writing_ = true;
    frame_ = f.jpeg;  // kept alive until written
    ws_.binary(true);
    ws_.async_write(net::buffer(*frame_),
                    [self](beast::error_code ec, size_t) { self->written(ec); });
  }

  void close() override {
    auto self = std::static_pointer_cast<WsViewer>(shared_from_this());
    net::post(ws_.get_executor(), [self] {
      if (self->closed_) return;
      self->closed_ = true;
      beast::error_code ec;
      beast::get_lowest_layer(self->ws_).socket().shutdown(tcp::socket::shutdown_both, ec);
      beast::get_lowest_layer(self->ws_).close();
    });
  }

 private:
  void send_text(std::string text) {
    auto self = std::static_pointer_cast<WsViewer>(shared_from_this());
    writing_ = true;
    text_ = std::make_shared<std::string>(std::move(text));
    ws_.binary(false);
    ws_.async_write(net::buffer(*text_),
                    [self](beast::error_code ec, size_t) { self->written(ec); });
  }
  void written(beast::error_code ec) {
    writing_ = false;
    if (ec) {
      closed_ = true;
      return;
    }
    kick();
  }
  void read() {
    auto self = std::static_pointer_cast<WsViewer>(shared_from_this());
    in_.clear();
    // The page sends nothing that matters; reading keeps control frames (ping, close) flowing.
    ws_.async_read(in_, [self](beast::error_code ec, size_t) {
      if (ec) {
        self->closed_ = true;
        return;
      }
      self->read();
    });
  }
  websocket::stream<beast::tcp_stream> ws_;
  beast::flat_buffer in_;
  std::shared_ptr<const std::string> frame_;
  std::shared_ptr<std::string> text_;
  long last_event_ = 0;
  std::chrono::steady_clock::time_point last_state_{};
};

class MjpegViewer final : public Viewer {
 public:
  MjpegViewer(Server::Impl& s, beast::tcp_stream&& stream)
      : Viewer(s), stream_(std::move(stream)) {}
  net::any_io_executor executor() override { return stream_.get_executor(); }

  void start() {
    auto self = std::static_pointer_cast<MjpegViewer>(shared_from_this());
    head_ = std::make_shared<std::string>(
        "HTTP/1.1 200 OK\r\nServer: pushbench\r\nContent-Type: multipart/x-mixed-replace; "
        "boundary=frame\r\n"
        "Cache-Control: no-store\r\nConnection: close\r\n\r\n--frame\r\n");
    writing_ = true;
    stream_.expires_after(ms(s_.opt.write_timeout));
    net::async_write(stream_, net::buffer(*head_), [self](beast::error_code ec, size_t) {
      self->writing_ = false;
      if (ec) return void(self->closed_ = true);
      self->subscribe();
      self->kick();
    });
  }

  void kick() override {
    if (writing_ || closed_) return;
    const FrameHub::Frame f = s_.frames.latest();
    if (f.seq <= sent_seq_ || !f.jpeg) return;
    sent_seq_ = f.seq;
    frame_ = f.jpeg;
    // The boundary goes right after the frame: a browser shows a part when the next boundary
    // arrives, so a boundary sent only with the next frame would show every frame one late.
    part_head_ = "Content-Type: image/jpeg\r\nContent-Length: " + std::to_string(frame_->size()) +
                 "\r\n\r\n";
    static const std::string tail = "\r\n--frame\r\n";
    const std::array<net::const_buffer, 3> bufs{net::buffer(part_head_), net::buffer(*frame_),
                                                net::buffer(tail)};
    writing_ = true;
    stream_.expires_after(ms(s_.opt.write_timeout));  // a viewer that stops reading is dropped
    auto self = std::static_pointer_cast<MjpegViewer>(shared_from_this());
    net::async_write(stream_, bufs, [self](beast::error_code ec, size_t) {
      self->writing_ = false;
      if (ec) return void(self->closed_ = true);
      self->kick();
    });
    // Notice a client that closes: a read completes (EOF) or fails then.
    if (!reading_) {
      reading_ = true;
      stream_.socket().async_wait(tcp::socket::wait_read, [self](beast::error_code) {
        char b[256];
        beast::error_code e;
        if (self->stream_.socket().available(e) == 0) {
          self->closed_ = true;
          self->stream_.socket().close(e);
        } else {
          self->stream_.socket().read_some(net::buffer(b), e);  // ignore what a viewer sends
          self->reading_ = false;
        }
      });
    }
  }

  void close() override {
    auto self = std::static_pointer_cast<MjpegViewer>(shared_from_this());
    net::post(stream_.get_executor(), [self] {
      self->closed_ = true;
      beast::error_code ec;
      self->stream_.socket().shutdown(tcp::socket::shutdown_both, ec);
      self->stream_.close();
    });
  }

 private:
  beast::tcp_stream stream_;
  std::shared_ptr<std::string> head_;
  std::string part_head_;
  std::shared_ptr<const std::string> frame_;
  bool reading_ = false;
};

/// One HTTP connection: reads requests with limits, hands each to the router on a worker.
class HttpConn : public std::enable_shared_from_this<HttpConn> {
 public:
  HttpConn(Server::Impl& s, tcp::socket socket) : s_(s), stream_(std::move(socket)) {}
  void start() { read(); }
  void close() {
    if (upgraded_) return;  // the stream now belongs to a viewer, which closes itself
    auto self = shared_from_this();
    net::post(stream_.get_executor(), [self] {
      beast::error_code ec;
      self->stream_.socket().shutdown(tcp::socket::shutdown_both, ec);
      self->stream_.close();
    });
  }

 private:
  void read() {
    parser_.emplace();
    parser_->header_limit(static_cast<std::uint32_t>(s_.opt.header_limit));
    // Beast checks a Content-Length against the limit while it reads the header, before the
    // route is known: let the largest route's through here and check the route's below.
    parser_->body_limit(std::max(s_.opt.router.max_body, s_.opt.router.max_strategy));
    // The whole request (headers and body) within the read timeout: slow clients are dropped.
    stream_.expires_after(first_ ? ms(s_.opt.read_timeout) : ms(s_.opt.idle_timeout));
    first_ = false;
    auto self = shared_from_this();
    http::async_read_header(stream_, buffer_, *parser_,
                            [self](beast::error_code ec, size_t) { self->on_header(ec); });
  }

  void on_header(beast::error_code ec) {
    if (ec) return fail(ec);
    stream_.expires_after(ms(s_.opt.read_timeout));
    const auto& h = parser_->get();
    limit_ = body_limit_for(std::string(h.method_string()), std::string(h.target()), s_.opt.router);
    if (const auto len = parser_->content_length(); len && *len > limit_)
      return fail(http::error::body_limit);
    parser_->body_limit(limit_);  // counts chunked bodies as they come
    if (parser_->is_done()) return on_request();
    auto self = shared_from_this();
    http::async_read(stream_, buffer_, *parser_, [self](beast::error_code e, size_t) {
      if (e) return self->fail(e);
      self->on_request();
    });
  }

  void fail(beast::error_code ec) {
    // Answer what can be answered, then close; timeouts and closed sockets just close.
    if (ec == http::error::body_limit)
      return reply_and_close(
          413, "request body too large (at most " + std::to_string(limit_) + " bytes here)");
    if (ec == http::error::header_limit) return reply_and_close(431, "request headers too large");
    if (ec == http::error::end_of_stream || ec == beast::error::timeout ||
        ec == net::error::operation_aborted || ec == net::error::connection_reset ||
        ec == net::error::eof) {
      beast::error_code e;
      stream_.socket().shutdown(tcp::socket::shutdown_both, e);
      return;
    }
    reply_and_close(400, "malformed request: " + ec.message());
  }

  void reply_and_close(int status, const std::string& message) {
    HttpResponse r;
    r.status = status;
    r.body = error_json(message);
    write(r, false);
  }

  void on_request() {
    http::request<http::string_body> req = parser_->release();
    const HttpRequest plain = from_beast(req);
    auto self = shared_from_this();
    // The router may wait for the engine (one tick at most): never on an I/O thread.
    net::post(s_.workers, [self, plain, req = std::move(req)]() mutable {
      HttpResponse res = self->s_.router->handle(plain);
      net::post(self->stream_.get_executor(),
                [self, res = std::move(res), req = std::move(req)]() mutable {
                  self->respond(res, std::move(req));
                });
    });
  }

  void respond(HttpResponse& res, http::request<http::string_body> req) {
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
        auto v = std::make_shared<WsViewer>(s_, std::move(stream_));
        s_.track(v);
        v->start(std::move(req));
      } else {
        upgraded_ = true;
        auto v = std::make_shared<MjpegViewer>(s_, std::move(stream_));
        s_.track(v);
        v->start();
      }
      return;
    }
    write(res, req.keep_alive() && res.status < 500);
  }

  void write(const HttpResponse& r, bool keep_alive) {
    auto res = std::make_shared<http::response<http::string_body>>(
        to_beast(r, 11, keep_alive && !s_.stopping));
    auto self = shared_from_this();
    stream_.expires_after(ms(s_.opt.write_timeout));
    http::async_write(stream_, *res, [self, res](beast::error_code ec, size_t) {
      if (ec || !res->keep_alive()) {
        beast::error_code e;
        self->stream_.socket().shutdown(tcp::socket::shutdown_send, e);
        return;
      }
      self->read();
    });
  }

  Server::Impl& s_;
  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  size_t limit_ = 0;                   // body limit of the request being read (bytes)
  std::atomic<bool> upgraded_{false};  // the socket went to a viewer
  bool first_ = true;
};

}  // namespace

void Server::Impl::accept() {
  acceptor.async_accept(net::make_strand(ioc), [this](beast::error_code ec, tcp::socket socket) {
    if (stopping) return;
    if (!ec) {
      auto c = std::make_shared<HttpConn>(*this, std::move(socket));
      track(c);
      c->start();
    }
    accept();
  });
}

Server::Server(ServerOptions options, Backend& backend, FrameHub& frames)
    : impl_(std::make_unique<Impl>(std::move(options), backend, frames)) {}

Server::~Server() {
  stop();
  impl_->workers.join();
}

int Server::start() {
  Impl& s = *impl_;
  beast::error_code ec;
  const auto addr = net::ip::make_address(s.opt.bind, ec);
  if (ec) throw InputError("--bind: '" + s.opt.bind + "' is not an IP address");
  if (s.opt.port < 0 || s.opt.port > 65535) throw InputError("--port: must be in [0, 65535]");
  const tcp::endpoint ep(addr, static_cast<unsigned short>(s.opt.port));
  s.acceptor.open(ep.protocol(), ec);
  if (!ec) s.acceptor.set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) s.acceptor.bind(ep, ec);
  if (!ec) s.acceptor.listen(net::socket_base::max_listen_connections, ec);
  if (ec)
    throw InputError("cannot listen on " + s.opt.bind + ":" + std::to_string(s.opt.port) + ": " +
                     ec.message());
  const int port = s.acceptor.local_endpoint().port();
  s.opt.router.port = port;
  s.opt.router.hosts = local_hosts(s.opt.bind, s.opt.allow_hosts);
  s.router = std::make_unique<Router>(s.opt.router, s.backend);
  s.accept();
  return port;
}

void Server::run() {
  Impl& s = *impl_;
  std::vector<std::thread> extra;
  for (int i = 1; i < s.opt.io_threads; ++i) extra.emplace_back([&s] { s.ioc.run(); });
  s.ioc.run();
  for (auto& t : extra) t.join();
}

void Server::stop() {
  Impl& s = *impl_;
  if (s.stopping.exchange(true)) return;
  net::post(s.ioc, [&s] {
    beast::error_code ec;
    s.acceptor.close(ec);
    std::vector<Impl::Open> open;
    {
      std::lock_guard lk(s.conns_mu);
      open.swap(s.open);
    }
    for (auto& o : open) o.close();
    // Let the closes run, then end the loop.
    net::post(s.ioc, [&s] { s.ioc.stop(); });
  });
}

int Server::viewers() const { return impl_->viewers.load(); }

const std::set<std::string>& Server::hosts() const { return impl_->opt.router.hosts; }

}  // namespace pushbench::server
