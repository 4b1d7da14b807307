// The robot's side of the UDP line protocol (docs/ROBOT_LINK.md), as the robot's firmware must
// keep it: which command is in force, the sequence rule, and the 200 ms deadman. Pure state on
// a clock the caller gives, so that the rule is tested exactly and the robot process (and a
// firmware written from the document) can be checked against it.
#pragma once

#include <cstdint>

#include "link/protocol/udp_protocol.h"

namespace pushbench::link {

class RobotCommandState {
 public:
  /// `heartbeat_one_opens`: PB1's rule that `HB 1` opens a session. PB2 opens sessions by its
  /// handshake instead, so that a replayed `HB 1` cannot reset the count.
  explicit RobotCommandState(bool heartbeat_one_opens = true)
      : heartbeat_one_opens_(heartbeat_one_opens) {}

  /// A command arrived at `now_ms` (the robot's clock). Returns false when it was ignored: its
  /// seq is not above the highest acted on. An ignored command is still answered (see Ack).
  /// `HB 1` opens a session (a controller started, or started again): the count restarts at
  /// 1 and the robot stands.
  bool accept(const Command& c, int64_t now_ms);

  /// What the wheels should do at `now_ms`: the velocity in force, or standing still when told
  /// to stop, before any command, or kDeadman_ms after the last velocity arrived.
  struct Drive {
    double v = 0.0, omega = 0.0;  // m/s, rad/s
    bool stopped = true;
  };
  Drive drive(int64_t now_ms) const;

  uint32_t last_seq() const { return last_seq_; }  // the highest seq acted on (0: none yet)
  /// When the last velocity's deadman runs out (ms), or -1 without one in force.
  int64_t deadline_ms() const { return moving_ ? vel_at_ms_ + kDeadman_ms : -1; }
  long sessions() const { return sessions_; }  // sessions opened by HB 1

 private:
  bool heartbeat_one_opens_ = true;
  uint32_t last_seq_ = 0;
  bool moving_ = false;
  double v_ = 0.0, omega_ = 0.0;  // m/s, rad/s
  int64_t vel_at_ms_ = 0;         // when the velocity in force arrived (ms)
  long sessions_ = 0;
};

}  // namespace pushbench::link
