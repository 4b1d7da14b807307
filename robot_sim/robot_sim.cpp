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
      socket_(link::UdpSocket::bind(port)),
      options_(options),
      log_(std::move(log)),
      losses_(options.seed ^ 0x6c6f7373ull),
      half_base_(0.8 * scene.robot.radius) {}  // the wheels 0.8 radius from the centre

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
    link::Ack a;
    try {
      const link::Command c = link::parse_command(p.datagram);
      // One controller at a time: the one that last opened a session (HB 1). Another's
      // datagrams (an old controller's last STOPs) are not obeyed, nor answered.
      const bool opens = c.kind == link::Command::Kind::kHeartbeat && c.seq == 1;
      if (session_ && !(*session_ == p.peer) && !opens) {
        log_("t=" + std::to_string(p.at_ms) + " ms: ignored seq " + std::to_string(c.seq) +
             " from " + p.peer.text() + " (not the session's controller " + session_->text() + ")");
        continue;
      }
      if (opens || !session_) {
        if (!session_ || !(*session_ == p.peer))
          log_("t=" + std::to_string(p.at_ms) + " ms: session opened by " + p.peer.text());
        session_ = p.peer;
      }
      const bool acted = state_.accept(c, p.at_ms);
      if (!acted)
        log_("t=" + std::to_string(p.at_ms) + " ms: ignored seq " + std::to_string(c.seq) +
             " (not above " + std::to_string(state_.last_seq()) + ")");
      note_drive(p.at_ms);
      a.seq = c.seq;
    } catch (const link::ProtocolError& e) {
      log_("t=" + std::to_string(p.at_ms) + " ms: refused a datagram: " + e.what());
      continue;
    }
    a.t_ms = static_cast<uint64_t>(p.at_ms);
    a.left = left_, a.right = right_;
    a.bumps = world_->robot_touches_object() ? 3 : 0;  // the bumper is what pushes
    a.stopped = state_.drive(p.at_ms).stopped;
    if (lose()) continue;
    if (options_.delay_ms > 0)
      queue({p.at_ms + options_.delay_ms, link::format(a), true, p.peer});
    else
      socket_.send_to(link::format(a), p.peer);
  }
  step_to(now_ms);
  now_ms_ = now_ms;
}

}  // namespace pushbench::robot_sim
