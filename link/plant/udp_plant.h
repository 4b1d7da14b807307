// A robot over `udp://HOST:PORT` as the rig's plant (docs/ROBOT_LINK.md): HB 1 opens the
// session, each control period sends the held command as VEL or STOP (the robot's 200 ms
// deadman needs one at least that often), and the acknowledgements say the robot is there and
// what its bumper feels.
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "link/plant/link_plant.h"
#include "link/transport/udp_link.h"

namespace pushbench::link {

class UdpPlant final : public LinkPlant {
 public:
  /// Connects to `url` and waits up to `answer_ms` (four times) for the robot to acknowledge
  /// HB 1. Throws InputError naming the url when nobody answers or the answer is not the
  /// protocol; the robot is told to stop either way.
  UdpPlant(const std::string& url, SceneDef scene, ObjectDef object, int answer_ms = 1000,
           const MonotonicClock& clock = steady_clock());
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
  std::function<void(const Ack&, int64_t)> on_ack_;
};

}  // namespace pushbench::link
