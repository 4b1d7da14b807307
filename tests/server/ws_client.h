// A WebSocket viewer of the workbench for tests and benchmarks: counts the JPEG frames and the
// state messages it receives, in a thread of its own.
#pragma once

#include <atomic>
#include <string>
#include <thread>

#include "server/net/beast.h"

namespace pushbench::test {

/// A WebSocket viewer that counts the frames it receives.
struct WsViewer {
  WsViewer(int port, const std::string& token, bool read_frames = true) {
    namespace beast = boost::beast;
    namespace websocket = beast::websocket;
    thread = std::thread([this, port, token, read_frames] {
      try {
        boost::asio::io_context ioc;
        boost::asio::ip::tcp::socket sock(ioc);
        sock.connect(
            {boost::asio::ip::make_address("127.0.0.1"), static_cast<unsigned short>(port)});
        websocket::stream<boost::asio::ip::tcp::socket> ws(std::move(sock));
        ws.set_option(websocket::stream_base::decorator([token](websocket::request_type& req) {
          req.set(boost::beast::http::field::authorization, "Bearer " + token);
        }));
        ws.handshake("127.0.0.1:" + std::to_string(port), "/ws");
        connected = true;
        beast::flat_buffer buf;
        while (!stop) {
          if (!read_frames) {
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
            continue;
          }
          ws.read(buf);
          if (ws.got_binary()) {
            const auto* d = static_cast<const unsigned char*>(buf.data().data());
            if (buf.size() > 2 && d[0] == 0xFF && d[1] == 0xD8) ++frames;
          } else {
            const std::string text = beast::buffers_to_string(buf.data());
            if (text.find("\"type\":\"state\"") != std::string::npos) ++states;
          }
          buf.consume(buf.size());
        }
        beast::error_code ec;
        ws.next_layer().shutdown(boost::asio::ip::tcp::socket::shutdown_both, ec);
      } catch (const std::exception& e) {
        error = e.what();
      }
      done = true;
    });
  }
  ~WsViewer() {
    stop = true;
    thread.join();
  }
  std::atomic<long> frames{0}, states{0};
  std::atomic<bool> connected{false}, stop{false}, done{false};
  std::string error;
  std::thread thread;
};

}  // namespace pushbench::test
