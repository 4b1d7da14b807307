#include "link/protocol/robot_state.h"

namespace pushbench::link {

bool RobotCommandState::accept(const Command& c, int64_t now_ms) {
  if (heartbeat_one_opens_ && c.kind == Command::Kind::kHeartbeat && c.seq == 1) {
    // A controller starting (anew): its count starts again at 1, and the robot stands.
    last_seq_ = 1;
    moving_ = false;
    ++sessions_;
    return true;
  }
  if (c.seq <= last_seq_) return false;  // late or duplicated: must not undo a newer command
  last_seq_ = c.seq;
  switch (c.kind) {
    case Command::Kind::kVelocity:
      moving_ = true;
      v_ = c.v, omega_ = c.omega;
      vel_at_ms_ = now_ms;
      break;
    case Command::Kind::kStop:
      moving_ = false;
      break;
    case Command::Kind::kHeartbeat:
      break;  // changes nothing, and does not extend a velocity
  }
  return true;
}

RobotCommandState::Drive RobotCommandState::drive(int64_t now_ms) const {
  if (!moving_ || now_ms - vel_at_ms_ >= kDeadman_ms) return {};
  return {v_, omega_, false};
}

}  // namespace pushbench::link
