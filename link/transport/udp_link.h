// The controller's end of `udp://HOST:PORT` (docs/ROBOT_LINK.md): numbered commands out,
// acknowledgements in, and what the link's health is: loss, round trip, and whether the robot
// has gone quiet. With a key it speaks PB2 (a session opened by a handshake, every datagram
// with its MAC); without, PB1. The clock is the caller's (ms), so that "lost" is decided the
// same way in a test as on a robot.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "engine/core/clock.h"
#include "link/protocol/secure_link.h"
#include "link/protocol/udp_protocol.h"
#include "link/transport/udp_socket.h"

namespace pushbench::link {

// Nothing heard from the robot this long: the link is lost. 250 ms, so that the job has failed
// within 300 ms of the robot's last word however the acknowledgements (one a period) fall.
constexpr int kLinkLost_ms = 250;

class UdpRobotLink {
 public:
  /// "udp://HOST:PORT"; throws LinkError. Round trips are timed on `clock`. With `key`, PB2:
  /// open_session() before any command.
  explicit UdpRobotLink(const std::string& url, const MonotonicClock& clock = steady_clock(),
                        const std::optional<LinkKey>& key = std::nullopt);

  /// PB2's handshake: HELLO with a fresh nonce, up to `tries` times, each waiting `answer_ms` on
  /// the clock for the WELCOME of that nonce (other datagrams are skipped and counted).
  enum class Handshake { kOpened, kRefused, kSilent };
  Handshake open_session(int answer_ms, int tries);
  bool secure() const { return key_.has_value(); }
  /// True when the command numbered `seq` (one of the last 256 sent) was a velocity.
  bool was_velocity(uint32_t seq) const;

  // Each sends one command, numbered from 1, at `now_ms`; returns its seq.
  uint32_t velocity(double v, double omega, int64_t now_ms);
  uint32_t stop(int64_t now_ms);
  uint32_t heartbeat(int64_t now_ms);

  /// Reads the acknowledgements that have come (waiting up to `timeout_ms` for the first) and
  /// returns the newest; `now_ms` is when they are read. Malformed ones are counted and skipped.
  std::optional<Ack> poll(int timeout_ms, int64_t now_ms);

  struct Stats {
    long sent = 0;       // commands sent
    long acked = 0;      // acknowledgements of them received (each seq once)
    long malformed = 0;  // datagrams that were no ACK
    double last_rtt_ms = 0.0, mean_rtt_ms = 0.0;  // round trips of the acknowledged (ms)
    double last_rtt_us = 0.0;  // the last round trip on the clock (us), for benchmarks
    std::string last_error;    // the last malformed datagram's fault
  };
  const Stats& stats() const { return stats_; }
  /// True once something was sent and nothing has been heard for kLinkLost_ms: since the last
  /// acknowledgement, or since the first command if none came.
  bool lost(int64_t now_ms) const;

 private:
  int64_t now_us() const;
  uint32_t send(Command c, int64_t now_ms);
  UdpSocket socket_;
  const MonotonicClock& clock_;
  std::optional<LinkKey> key_;
  std::optional<ControllerSession> session_;  // PB2, once open
  uint32_t seq_ = 0;
  std::array<bool, 256> velocity_{};    // whether seq % 256 was a velocity
  std::array<int64_t, 256> sent_at_{};  // send time of seq % 256 (ms)
  std::array<int64_t, 256> sent_us_{};  // ... on the clock (us)
  std::array<uint32_t, 256> acked_{};   // the seq last acknowledged in each slot
  uint32_t newest_acked_ = 0;
  int64_t first_sent_ms_ = -1, heard_ms_ = -1;
  Stats stats_;
};

}  // namespace pushbench::link
