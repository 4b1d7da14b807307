#include "server/net/server.h"

#include <ifaddrs.h>
#include <netdb.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <thread>

#include "engine/core/error.h"
#include "server/net/http_connection.h"
#include "server/net/server_impl.h"

namespace pushbench::server {

namespace {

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

void Server::Impl::accept() {
  acceptor.async_accept(net::make_strand(ioc), [this](beast::error_code ec, tcp::socket socket) {
    if (stopping) return;
    if (ec == net::error::no_descriptors ||
        ec == beast::errc::make_error_code(beast::errc::too_many_files_open_in_system)) {
      // No file descriptor for the next one: the listener stays readable, so accepting again at
      // once would spin. Wait, then try again; the first of a run is logged.
      if (accept_backoffs++ % 100 == 0)
        spdlog::warn("accept: {}; waiting 100 ms before the next ({} times so far)", ec.message(),
                     accept_backoffs.load());
      accept_timer.expires_after(std::chrono::milliseconds(100));
      accept_timer.async_wait([this](beast::error_code e) {
        if (!e && !stopping) accept();
      });
      return;
    }
    if (!ec) {
      if (connections.load() >= opt.max_connections) {
        refuse(std::move(socket));
      } else {
        if (tls) {
          auto c = std::make_shared<HttpConn<TlsStream>>(*this, std::move(socket), *tls);
          track(c);
          c->start();
        } else {
          auto c = std::make_shared<HttpConn<PlainStream>>(*this, std::move(socket));
          track(c);
          c->start();
        }
      }
    }
    accept();
  });
}

void Server::Impl::refuse(tcp::socket socket) {
  auto sock = std::make_shared<tcp::socket>(std::move(socket));
  const std::string body = "{\"error\": \"too many connections (" +
                           std::to_string(opt.max_connections) + "); close one and retry\"}";
  auto text = std::make_shared<std::string>(
      "HTTP/1.1 503 Service Unavailable\r\nServer: pushbench\r\nContent-Type: "
      "application/json\r\nRetry-After: 5\r\nConnection: close\r\nContent-Length: " +
      std::to_string(body.size()) + "\r\n\r\n" + body);
  // Written without waiting for the request; a client that reads nothing loses only this.
  net::async_write(*sock, net::buffer(*text), [sock, text](beast::error_code, size_t) {
    beast::error_code e;
    sock->shutdown(tcp::socket::shutdown_both, e);
    sock->close(e);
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
  if (s.opt.tls_cert.empty() != s.opt.tls_key.empty())
    throw InputError("--tls-cert and --tls-key: give both (or neither, for plain HTTP)");
  if (!s.opt.tls_cert.empty()) {
    // TLS 1.2 and later only.
    s.tls = std::make_unique<net::ssl::context>(net::ssl::context::tls_server);
    s.tls->set_options(net::ssl::context::default_workarounds | net::ssl::context::no_sslv2 |
                       net::ssl::context::no_sslv3 | net::ssl::context::no_tlsv1 |
                       net::ssl::context::no_tlsv1_1);
    s.tls->use_certificate_chain_file(s.opt.tls_cert, ec);
    if (ec) throw InputError("--tls-cert " + s.opt.tls_cert + ": " + ec.message());
    s.tls->use_private_key_file(s.opt.tls_key, net::ssl::context::pem, ec);
    if (ec) throw InputError("--tls-key " + s.opt.tls_key + ": " + ec.message());
    SSL_CTX* native = s.tls->native_handle();
    if (SSL_CTX_check_private_key(native) != 1)
      throw InputError("--tls-key " + s.opt.tls_key + ": not the key of " + s.opt.tls_cert);
    s.opt.router.access.tls = true;
  }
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
  s.opt.router.access.port = port;
  s.opt.router.access.hosts = local_hosts(s.opt.bind, s.opt.allow_hosts);
  if (!s.opt.router.log_error)
    s.opt.router.log_error = [](const std::string& m) { spdlog::error("request failed: {}", m); };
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
    s.accept_timer.cancel();
    std::vector<Impl::Open> open;
    {
      std::lock_guard lk(s.conns_mu);
      open.swap(s.open);
    }
    // Idle connections close now; one whose request is at the router closes once its answer is
    // written. run() ends when the last is gone, or when the drain's bound has passed.
    for (auto& o : open) o.close();
    s.draining = true;
    if (s.connections.load() == 0) return s.end_drain();
    s.drain_timer.expires_after(ms(s.opt.write_timeout));
    s.drain_timer.async_wait([&s](beast::error_code) { s.end_drain(); });
  });
}

int Server::viewers() const { return impl_->viewers.load(); }
int Server::connections() const { return impl_->connections.load(); }
long Server::accept_backoffs() const { return impl_->accept_backoffs.load(); }

const std::set<std::string>& Server::hosts() const { return impl_->opt.router.access.hosts; }

}  // namespace pushbench::server
