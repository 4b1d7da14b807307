#include "robot_sim/robot_sim.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "link/protocol/udp_protocol.h"

namespace pushbench::robot_sim {

RobotSim::RobotSim(const SceneDef& scene, const ObjectDef& object, const StartPose& start,
                   uint16_t port, const RobotSimOptions& options,
                   std::function<void(const std::string&)> log)
    : world_(std::make_unique<World>(scene, object, start, WorldOptions{.seed = options.seed})),
      socket_(link::UdpSocket::bind(port, options.bind)),
      options_(options),
      log_(std::move(log)),
      losses_(options.seed ^ 0x6c6f7373ull),
      half_base_(0.8 * scene.robot.radius) {  // the wheels 0.8 radius from the centre
  if (options.key) {
    sessions_.emplace(*options.key);
    state_ = link::RobotCommandState(false);
  }
}

void RobotSim::wait(int timeout_ms) {
  // Kept for the next advance_to, which stamps it with its own time: the datagram came at some
  // moment up to then.
  link::UdpPeer from;
  if (auto d = socket_.receive(timeout_ms, &from))
    inbox_.emplace_back(std::move(*d), from), ++received_;
}

void RobotSim::queue(Pending p) {
  // In the order they take effect; equal times keep their order.
  auto at = std::upper_bound(pending_.begin(), pending_.end(), p.at_ms,
                             [](int64_t t, const Pending& q) { return t < q.at_ms; });
  pending_.insert(at, std::move(p));
}

bool RobotSim::lose() { return options_.drop > 0.0 && losses_.uniform(0.0, 1.0) < options_.drop; }

void RobotSim::take(const std::string& d, const link::UdpPeer& from, int64_t now_ms) {
  if (lose()) return;
  queue({now_ms + options_.delay_ms, d, false, from});
}

void RobotSim::note_drive(int64_t ms) {
  const auto d = state_.drive(ms);
  if (d.stopped == was_stopped_) return;
  was_stopped_ = d.stopped;
  const std::string at = "t=" + std::to_string(ms) + " ms: ";
  if (d.stopped) {
    const bool deadman = state_.deadline_ms() >= 0 && ms >= state_.deadline_ms();
    log_(at + "stopped (" +
         (deadman ? "deadman: no VEL since t=" +
                        std::to_string(state_.deadline_ms() - link::kDeadman_ms) + " ms"
                  : std::string("STOP")) +
         ")");
    return;
  }
  char b[96];
  std::snprintf(b, sizeof b, "driving v=%.3f m/s omega=%.3f rad/s", d.v, d.omega);
  log_(at + b);
}

void step_with_odometry(World& world, double v, double omega, double half_base, double& left,
                        double& right) {
  world.set_robot_command(v, omega);
  const Pose2 before = world.robot_pose();
  world.step();
  const Pose2 after = world.robot_pose();
  const double forward = dot(after.p - before.p, {std::cos(before.theta), std::sin(before.theta)});
  const double turn = wrap_angle(after.theta - before.theta);
  left += forward - half_base * turn;
  right += forward + half_base * turn;
}

void RobotSim::step_to(int64_t ms) {
  const double dt = world_->time_step();
  while (world_->time() + 0.5 * dt <= 1e-3 * static_cast<double>(ms)) {
    const auto at = static_cast<int64_t>(std::floor(world_->time() * 1000.0));
    note_drive(at);
    const auto d = state_.drive(at);
    step_with_odometry(*world_, d.v, d.omega, half_base_, left_, right_);
  }
}

link::Ack RobotSim::ack_of(uint32_t seq, int64_t ms) const {
  link::Ack a;
  a.seq = seq;
  a.t_ms = static_cast<uint64_t>(ms);
  a.left = left_, a.right = right_;
  a.bumps = world_->robot_touches_object() ? 3 : 0;  // the bumper is what pushes
  a.stopped = state_.drive(ms).stopped;
  return a;
}

std::optional<std::string> RobotSim::obey_pb1(const std::string& d, const link::UdpPeer& from,
                                              int64_t ms) {
  try {
    const link::Command c = link::parse_command(d);
    // One controller at a time: the one that last opened a session (HB 1). Another's
    // datagrams (an old controller's last STOPs) are not obeyed, nor answered.
    const bool opens = c.kind == link::Command::Kind::kHeartbeat && c.seq == 1;
    if (session_ && !(*session_ == from) && !opens) {
      log_("t=" + std::to_string(ms) + " ms: ignored seq " + std::to_string(c.seq) + " from " +
           from.text() + " (not the session's controller " + session_->text() + ")");
      return std::nullopt;
    }
    if (opens || !session_) {
      if (!session_ || !(*session_ == from))
        log_("t=" + std::to_string(ms) + " ms: session opened by " + from.text());
      session_ = from;
    }
    if (!state_.accept(c, ms))
      log_("t=" + std::to_string(ms) + " ms: ignored seq " + std::to_string(c.seq) +
           " (not above " + std::to_string(state_.last_seq()) + ")");
    note_drive(ms);
    return link::format(ack_of(c.seq, ms));
  } catch (const link::ProtocolError& e) {
    log_("t=" + std::to_string(ms) + " ms: refused a datagram: " + e.what());
    return std::nullopt;
  }
}

std::optional<std::string> RobotSim::obey_pb2(const std::string& d, const link::UdpPeer& from,
                                              int64_t ms) {
  using Refusal = link::RobotSessions::Refusal;
  const uint64_t peer = uint64_t{from.address} << 16 | from.port;
  // A fresh nonce only for what may be a HELLO: the others need none.
  const link::Nonce nonce = d.rfind("PB2 HELLO ", 0) == 0 ? link::fresh_nonce() : link::Nonce{};
  const auto v = sessions_->take(d, peer, ms, nonce, state_);
  if (v.refusal != Refusal::kNone) note_refusal(v.refusal, v.why, from, ms);
  if (!v.answer) return v.reply.empty() ? std::nullopt : std::optional(v.reply);
  if (v.opened)
    log_("t=" + std::to_string(ms) + " ms: session " + sessions_->session_id() + " opened by " +
         from.text());
  note_drive(ms);
  return sessions_->seal(ack_of(v.what.seq, ms));
}

void RobotSim::note_refusal(link::RobotSessions::Refusal r, const std::string& why,
                            const link::UdpPeer& from, int64_t ms) {
  ++refused_[static_cast<int>(r)];
  ++refused_total_;
  ++refused_since_log_;
  // A flood of them must not flood the log: one line a period, with the count it stands for.
  if (refusal_logged_ms_ >= 0 && ms - refusal_logged_ms_ < kRefusalLogPeriod_ms) return;
  log_("t=" + std::to_string(ms) + " ms: refused a datagram from " + from.text() + ": " + why +
       (refused_since_log_ > 1
            ? " (and " + std::to_string(refused_since_log_ - 1) + " more since the last such line)"
            : std::string()) +
       "; " + std::to_string(refused_total_) + " refused in all");
  refusal_logged_ms_ = ms;
  refused_since_log_ = 0;
}

void RobotSim::advance_to(int64_t now_ms) {
  for (const auto& [d, from] : inbox_) take(d, from, now_ms);
  inbox_.clear();
  link::UdpPeer from;
  while (auto d = socket_.receive(0, &from)) take(*d, from, now_ms), ++received_;
  // Commands in the order they take effect; the physics runs up to each.
  while (!pending_.empty() && pending_.front().at_ms <= now_ms) {
    const Pending p = pending_.front();
    pending_.pop_front();
    step_to(p.at_ms);
    if (p.outgoing) {
      socket_.send_to(p.datagram, p.peer);
      continue;
    }
    const std::optional<std::string> reply =
        sessions_ ? obey_pb2(p.datagram, p.peer, p.at_ms) : obey_pb1(p.datagram, p.peer, p.at_ms);
    if (!reply || lose()) continue;
    if (options_.delay_ms > 0)
      queue({p.at_ms + options_.delay_ms, *reply, true, p.peer});
    else
      socket_.send_to(*reply, p.peer);
  }
  step_to(now_ms);
  now_ms_ = now_ms;
}

}  // namespace pushbench::robot_sim
