// A robot over `udp://HOST:PORT` as the rig's plant (docs/ROBOT_LINK.md): the handshake (PB2)
// and HB 1 open the session, each control period sends the held command as VEL or STOP (the
// robot's 200 ms deadman needs one at least that often), and the acknowledgements say the robot
// is there, what its bumper feels, and whether it drives when told to.
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "link/plant/link_plant.h"
#include "link/transport/udp_link.h"

namespace pushbench::link {

/// Velocities in a row the robot may answer with `stopped 1` before the job fails with "robot
/// refused": more than one, since a velocity overtaken by a STOP on the way is answered so.
constexpr int kStandingAcksRefuse = 3;

class UdpPlant final : public LinkPlant {
 public:
  /// Connects to `url`, opens a PB2 session with `key` (without one the link is PB1), and
  /// waits up to `answer_ms` (four times) for the robot to acknowledge HB 1. Throws InputError
  /// naming the url when nobody answers, the robot refuses the key, or the answer is not the
  /// protocol; the robot is told to stop either way.
  UdpPlant(const std::string& url, SceneDef scene, ObjectDef object, int answer_ms = 1000,
           const MonotonicClock& clock = steady_clock(),
           const std::optional<LinkKey>& key = std::nullopt);
  ~UdpPlant() override;  // tells the robot to stop

  const UdpRobotLink& link() const { return link_; }
  const std::optional<Ack>& last_ack() const { return last_ack_; }
  /// Called with each acknowledgement and when it was read (clock ms); robot-check's counts.
  void set_ack_observer(std::function<void(const Ack&, int64_t)> f) { on_ack_ = std::move(f); }

 private:
  void send(double v, double omega, int64_t now_ms) override;
  bool receive(int timeout_ms, int64_t now_ms) override;
  uint8_t bumps() const override { return last_ack_ ? last_ack_->bumps : 0; }

  UdpRobotLink link_;
  std::optional<Ack> last_ack_;
  int standing_in_row_ = 0;  // the newest acks of velocities that said the robot stands
  std::function<void(const Ack&, int64_t)> on_ack_;
};

}  // namespace pushbench::link
