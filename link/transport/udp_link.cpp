#include "link/transport/udp_link.h"

#include <cmath>

namespace pushbench::link {

UdpRobotLink::UdpRobotLink(const std::string& url, const MonotonicClock& clock,
                           const std::optional<LinkKey>& key)
    : socket_(UdpSocket::connect(parse_udp_url(url))), clock_(clock), key_(key) {}

UdpRobotLink::Handshake UdpRobotLink::open_session(int answer_ms, int tries) {
  bool refused = false;
  for (int i = 0; i < tries && !refused; ++i) {
    ControllerSession s(*key_, fresh_nonce());
    socket_.send(s.hello());
    const double until = clock_.now() + answer_ms / 1000.0;
    while (clock_.now() < until) {
      const auto d = socket_.receive(1);
      if (!d) continue;
      switch (s.take_reply(*d)) {
        case ControllerSession::Reply::kOpened:
          session_ = std::move(s);
          return Handshake::kOpened;
        case ControllerSession::Reply::kRefused:
          refused = true;  // said without a MAC: a hint, so the rest of this wait still counts
          break;
        case ControllerSession::Reply::kOther:
          ++stats_.malformed;
          stats_.last_error = "during the handshake: " + quoted(*d);
          break;
      }
    }
  }
  return refused ? Handshake::kRefused : Handshake::kSilent;
}

bool UdpRobotLink::was_velocity(uint32_t seq) const {
  return seq_ - seq < velocity_.size() && velocity_[seq % velocity_.size()];
}

int64_t UdpRobotLink::now_us() const {
  return static_cast<int64_t>(std::llround(clock_.now() * 1e6));
}

uint32_t UdpRobotLink::send(Command c, int64_t now_ms) {
  c.seq = ++seq_;
  sent_at_[c.seq % sent_at_.size()] = now_ms;
  sent_us_[c.seq % sent_us_.size()] = now_us();
  velocity_[c.seq % velocity_.size()] = c.kind == Command::Kind::kVelocity;
  if (first_sent_ms_ < 0) first_sent_ms_ = now_ms;
  if (key_ && !session_) throw LinkError("udp: a PB2 command before the session is open");
  socket_.send(session_ ? session_->seal(c) : format(c));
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
      a = session_ ? session_->open_ack(*d) : parse_ack(*d);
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
