// The robot link's cost: a command's round trip over loopback UDP (the controller's UdpRobotLink
// against a robot thread that answers as robot-sim does), PB1 against PB2 in one run, and the
// messages alone (format and parse, or seal and check) without sockets. PB2's target: at most
// 50 us added per datagram.
#include <benchmark/benchmark.h>

#include <atomic>
#include <thread>

#include "link/protocol/secure_link.h"
#include "link/transport/udp_link.h"

namespace pushbench::link {
namespace {

LinkKey bench_key() {
  LinkKey k{};
  for (size_t i = 0; i < k.size(); ++i) k[i] = static_cast<uint8_t>(7 * i + 3);
  return k;
}

/// A robot on its own thread: PB2 with the key (its sessions, the command rule, sealed acks), or
/// PB1 without.
class EchoRobot {
 public:
  explicit EchoRobot(bool secure) : secure_(secure) {
    thread_ = std::thread([this] { run(); });
  }
  ~EchoRobot() {
    done_ = true;
    thread_.join();
  }
  uint16_t port() const { return socket_.port(); }

 private:
  void run() {
    RobotSessions sessions(bench_key());
    RobotCommandState state(!secure_);
    UdpPeer from;
    int64_t ms = 0;
    while (!done_) {
      const auto d = socket_.receive(1, &from);
      if (!d) continue;
      ++ms;
      Ack a;
      a.t_ms = static_cast<uint64_t>(ms);
      if (secure_) {
        const auto v =
            sessions.take(*d, uint64_t{from.address} << 16 | from.port, ms, fresh_nonce(), state);
        if (!v.reply.empty()) socket_.send_to(v.reply, from);
        if (!v.answer) continue;
        a.seq = v.what.seq;
        socket_.send_to(sessions.seal(a), from);
      } else {
        const Command c = parse_command(*d);
        state.accept(c, ms);
        a.seq = c.seq;
        socket_.send_to(format(a), from);
      }
    }
  }
  bool secure_;
  UdpSocket socket_ = UdpSocket::bind(0);
  std::atomic<bool> done_{false};
  std::thread thread_;
};

void BM_LinkRoundTrip(benchmark::State& st) {
  const bool secure = st.range(0) == 2;
  EchoRobot robot(secure);
  const std::string url = "udp://127.0.0.1:" + std::to_string(robot.port());
  UdpRobotLink link(url, steady_clock(),
                    secure ? std::optional<LinkKey>(bench_key()) : std::nullopt);
  if (secure && link.open_session(1000, 4) != UdpRobotLink::Handshake::kOpened) {
    st.SkipWithError("no session");
    return;
  }
  int64_t ms = 0;
  for (auto _ : st) {
    const uint32_t seq = link.velocity(0.05, 0.1, ++ms);
    for (;;) {
      const auto a = link.poll(1000, ms);
      if (!a) {
        st.SkipWithError("no answer");
        return;
      }
      if (a->seq == seq) break;
    }
  }
  st.SetLabel(secure ? "PB2" : "PB1");
}
BENCHMARK(BM_LinkRoundTrip)->Arg(1)->Arg(2)->UseRealTime();

// One command and its ack through both ends' messages, no sockets: PB1 formats and parses them,
// PB2 also seals and checks each (two MACs made and two checked per round trip).
void BM_LinkMessages(benchmark::State& st) {
  const bool secure = st.range(0) == 2;
  const LinkKey key = bench_key();
  ControllerSession controller(key, fresh_nonce());
  RobotSessions robot(key);
  RobotCommandState state(!secure);
  if (secure) {
    const auto w = robot.take(controller.hello(), 1, 0, fresh_nonce(), state);
    if (controller.take_reply(w.reply) != ControllerSession::Reply::kOpened) {
      st.SkipWithError("no session");
      return;
    }
  }
  uint32_t seq = 0;
  for (auto _ : st) {
    const Command c{Command::Kind::kVelocity, ++seq, 0.05, 0.1};
    Ack a;
    if (secure) {
      const auto v = robot.take(controller.seal(c), 1, seq, Nonce{}, state);
      a.seq = v.what.seq;
      benchmark::DoNotOptimize(controller.open_ack(robot.seal(a)));
    } else {
      a.seq = parse_command(format(c)).seq;
      benchmark::DoNotOptimize(parse_ack(format(a)));
    }
  }
  st.SetLabel(secure ? "PB2" : "PB1");
}
BENCHMARK(BM_LinkMessages)->Arg(1)->Arg(2);

}  // namespace
}  // namespace pushbench::link
