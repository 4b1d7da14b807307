#include "link/plant/udp_plant.h"

#include <algorithm>

#include "engine/core/error.h"

namespace pushbench::link {

UdpPlant::UdpPlant(const std::string& url, SceneDef scene, ObjectDef object, int answer_ms,
                   const MonotonicClock& clock, const std::optional<LinkKey>& key)
    : LinkPlant(url, std::move(scene), std::move(object), clock), link_([&] {
        try {
          return UdpRobotLink(url, clock, key);
        } catch (const LinkError& e) {
          throw InputError(std::string("--robot: ") + e.what());
        }
      }()) {
  if (key) {
    // Nothing is sent in a session before it is open, so nothing needs stopping here.
    switch (link_.open_session(answer_ms, 4)) {
      case UdpRobotLink::Handshake::kOpened:
        break;
      case UdpRobotLink::Handshake::kRefused:
        throw InputError("--robot " + url +
                         ": the robot refuses the handshake: --key is not the key it was given "
                         "(the same file must go to both; docs/ROBOT_LINK.md)");
      case UdpRobotLink::Handshake::kSilent:
        throw InputError(
            "--robot " + url + ": no PB2 robot answers (no WELCOME within " +
            std::to_string(answer_ms * 4) + " ms" +
            (link_.stats().malformed > 0 ? "; it sent " + link_.stats().last_error : "") +
            "; is robot-sim or the robot running with --key? one that speaks only PB1 needs "
            "--insecure-link)");
    }
  }
  // The first command is HB 1: it opens the session, moves nothing, and its answer says who
  // is there.
  // (A PB1 robot that answers garbage is told at once; PB2's garbage is anyone's.)
  const long garbage_before = link_.stats().malformed;
  for (int i = 0; !last_ack_ && i < 4 && (key || link_.stats().malformed == 0); ++i) {
    link_.heartbeat(now_ms());  // one datagram may be lost: ask again
    read_until(now_ms() + answer_ms, true);
  }
  if (!last_ack_) {
    stop_now();  // whatever is at the other end (the destructor will not run)
    if (link_.stats().malformed > garbage_before && !key)
      throw InputError("--robot " + url + ": the robot answers, but not in the PB1 protocol (" +
                       link_.stats().last_error + "; docs/ROBOT_LINK.md)");
    throw InputError("--robot " + url + ": no robot answers (no ACK within " +
                     std::to_string(answer_ms * 4) + " ms; is robot-sim or the robot running?)");
  }
}

UdpPlant::~UdpPlant() {
  // Best effort: a lost STOP is caught by the robot's deadman anyway.
  try {
    stop_now();
  } catch (const std::exception&) {  // a socket that cannot send: the deadman stops the robot
  }
}

void UdpPlant::send(double v, double omega, int64_t now) {
  if (v == 0.0 && omega == 0.0)
    link_.stop(now);
  else
    link_.velocity(std::clamp(v, -kMaxSpeed, kMaxSpeed),
                   std::clamp(omega, -kMaxTurnRate, kMaxTurnRate), now);
}

bool UdpPlant::receive(int timeout_ms, int64_t now) {
  const std::optional<Ack> a = link_.poll(timeout_ms, now);
  if (!a) return false;  // nothing, or only datagrams that are no ACK (counted by the link)
  last_ack_ = a;
  if (on_ack_) on_ack_(*a, now);
  if (link_.was_velocity(a->seq)) {
    standing_in_row_ = a->stopped ? standing_in_row_ + 1 : 0;
    if (standing_in_row_ >= kStandingAcksRefuse)
      fail("robot refused: it answers that it stands (stopped 1) to " +
           std::to_string(standing_in_row_) + " velocity commands in a row (the last seq " +
           std::to_string(a->seq) + "): a safety stop of its own, or firmware that does not drive");
  }
  return true;
}

}  // namespace pushbench::link
