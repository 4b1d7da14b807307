#include "link/transport/udp_link.h"

#include <cmath>

namespace pushbench::link {

UdpRobotLink::UdpRobotLink(const std::string& url, const MonotonicClock& clock)
    : socket_(UdpSocket::connect(parse_udp_url(url))), clock_(clock) {}

int64_t UdpRobotLink::now_us() const {
  return static_cast<int64_t>(std::llround(clock_.now() * 1e6));
}

uint32_t UdpRobotLink::send(Command c, int64_t now_ms) {
  c.seq = ++seq_;
  sent_at_[c.seq % sent_at_.size()] = now_ms;
  sent_us_[c.seq % sent_us_.size()] = now_us();
  if (first_sent_ms_ < 0) first_sent_ms_ = now_ms;
  socket_.send(format(c));
  ++stats_.sent;
  return c.seq;
}

uint32_t UdpRobotLink::velocity(double v, double omega, int64_t now_ms) {
  return send({Command::Kind::kVelocity, 0, v, omega}, now_ms);
}
uint32_t UdpRobotLink::stop(int64_t now_ms) {
  return send({Command::Kind::kStop, 0, 0, 0}, now_ms);
}
uint32_t UdpRobotLink::heartbeat(int64_t now_ms) {
  return send({Command::Kind::kHeartbeat, 0, 0, 0}, now_ms);
}

std::optional<Ack> UdpRobotLink::poll(int timeout_ms, int64_t now_ms) {
  std::optional<Ack> newest;
  for (auto d = socket_.receive(timeout_ms); d; d = socket_.receive(0)) {
    Ack a;
    try {
      a = parse_ack(*d);
    } catch (const ProtocolError& e) {
      ++stats_.malformed;
      stats_.last_error = e.what();
      continue;
    }
    // An ack of a seq never sent, or one already counted (a duplicated datagram).
    const size_t slot = a.seq % sent_at_.size();
    const bool recent = seq_ - a.seq < sent_at_.size();
    if (a.seq > seq_ || (recent && acked_[slot] == a.seq)) {
      ++stats_.malformed;
      stats_.last_error = "ACK of seq " + std::to_string(a.seq) + ", not one awaited";
      continue;
    }
    heard_ms_ = now_ms;
    ++stats_.acked;
    if (recent) {
      acked_[slot] = a.seq;
      stats_.last_rtt_ms = static_cast<double>(now_ms - sent_at_[slot]);
      stats_.last_rtt_us = static_cast<double>(now_us() - sent_us_[slot]);
      stats_.mean_rtt_ms += (stats_.last_rtt_ms - stats_.mean_rtt_ms) / stats_.acked;
    }
    if (a.seq > newest_acked_) newest_acked_ = a.seq;
    if (!newest || a.seq > newest->seq) newest = a;
  }
  return newest;
}

bool UdpRobotLink::lost(int64_t now_ms) const {
  if (first_sent_ms_ < 0) return false;
  return now_ms - (heard_ms_ >= 0 ? heard_ms_ : first_sent_ms_) >= kLinkLost_ms;
}

}  // namespace pushbench::link
