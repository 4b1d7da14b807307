// The simulated robot behind a real link: the simulated table's robot served over
// the UDP line protocol (docs/ROBOT_LINK.md), as its firmware would serve it. It keeps the
// robot's command rule (link/robot_state.h), steps the physics on the clock it is given, and
// logs every change of what the wheels do with the robot's time, so that a stop can be measured.
// `pushbench robot-sim` runs it in real time; tests run it on a clock of their own.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/rng.h"
#include "engine/sim/world.h"
#include "link/protocol/robot_state.h"
#include "link/protocol/secure_link.h"
#include "link/transport/udp_socket.h"

namespace pushbench::robot_sim {

struct RobotSimOptions {
  double drop = 0.0;                 // fraction of datagrams lost, each way (0-1)
  int delay_ms = 0;                  // added to every datagram, each way (ms)
  uint64_t seed = 1;                 // the physics' noise and the losses
  std::optional<link::LinkKey> key;  // PB2 with this key; none: PB1, unauthenticated
  std::string bind = "127.0.0.1";    // the interface to serve on (0.0.0.0: all)
};

/// Refusals are logged at most this often (ms), each line with the counts since the last.
constexpr int kRefusalLogPeriod_ms = 1000;

/// One physics step at (v, omega), adding each wheel's travel (m) from the body's own motion:
/// forward along its heading, and its turn times `half_base` (m, each wheel from the centre).
void step_with_odometry(World& world, double v, double omega, double half_base, double& left,
                        double& right);

class RobotSim {
 public:
  /// Binds `port` (0: any free one). `log` gets one line per event, without a newline.
  RobotSim(const SceneDef& scene, const ObjectDef& object, const StartPose& start, uint16_t port,
           const RobotSimOptions& options, std::function<void(const std::string&)> log);
  uint16_t port() const { return socket_.port(); }
  /// Takes the datagrams that have come, and steps the physics up to `now_ms` (the robot's
  /// clock, ms since it started), applying each command and the deadman at their own times.
  void advance_to(int64_t now_ms);
  /// Waits up to `timeout_ms` for a datagram (the real-time loop's idle).
  void wait(int timeout_ms);

  const World& world() const { return *world_; }
  link::RobotCommandState::Drive drive() const { return state_.drive(now_ms_); }
  double left() const { return left_; }        // wheel travel (m)
  double right() const { return right_; }      // m
  long received() const { return received_; }  // datagrams that came (the dropped included)
  /// PB2: datagrams not obeyed, in all and for one reason (kOld: answered, not obeyed).
  long refused() const { return refused_total_; }
  long refused(link::RobotSessions::Refusal r) const { return refused_[static_cast<int>(r)]; }

 private:
  struct Pending {
    int64_t at_ms;  // when it takes effect (arrival plus the delay)
    std::string datagram;
    bool outgoing;       // an ack waiting for its delay
    link::UdpPeer peer;  // who sent it, or whom it goes to
  };
  bool lose();  // true for a datagram the --drop fraction loses (draws only when dropping)
  void take(const std::string& datagram, const link::UdpPeer& from, int64_t now_ms);
  /// PB1's command rule for one datagram: the ack to send, or nullopt.
  std::optional<std::string> obey_pb1(const std::string& datagram, const link::UdpPeer& from,
                                      int64_t ms);
  /// PB2's: the session's rule, then the command; the line to send back, or nullopt.
  std::optional<std::string> obey_pb2(const std::string& datagram, const link::UdpPeer& from,
                                      int64_t ms);
  link::Ack ack_of(uint32_t seq, int64_t ms) const;  // the answer to `seq` at `ms`
  void note_refusal(link::RobotSessions::Refusal r, const std::string& why,
                    const link::UdpPeer& from, int64_t ms);
  void queue(Pending p);
  void step_to(int64_t ms);
  void note_drive(int64_t ms);

  std::unique_ptr<World> world_;
  link::UdpSocket socket_;
  RobotSimOptions options_;
  std::function<void(const std::string&)> log_;
  Rng losses_;
  link::RobotCommandState state_;
  std::deque<Pending> pending_;                               // by at_ms
  std::vector<std::pair<std::string, link::UdpPeer>> inbox_;  // received by wait(), unstamped
  std::optional<link::UdpPeer> session_;  // PB1: the controller obeyed, the last to open with HB 1
  std::optional<link::RobotSessions> sessions_;                 // PB2
  std::array<long, link::RobotSessions::kRefusals> refused_{};  // by RobotSessions::Refusal
  long refused_total_ = 0, refused_since_log_ = 0;
  int64_t refusal_logged_ms_ = -1;
  int64_t now_ms_ = 0;
  double left_ = 0.0, right_ = 0.0;  // m
  double half_base_;                 // m: each wheel's distance from the centre
  bool was_stopped_ = true;
  long received_ = 0;
};

}  // namespace pushbench::robot_sim
