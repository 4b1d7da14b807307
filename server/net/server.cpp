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

const std::set<std::string>& Server::hosts() const { return impl_->opt.router.access.hosts; }

}  // namespace pushbench::server
