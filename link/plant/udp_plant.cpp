#include "link/plant/udp_plant.h"

#include <algorithm>

#include "engine/core/error.h"

namespace pushbench::link {

UdpPlant::UdpPlant(const std::string& url, SceneDef scene, ObjectDef object, int answer_ms,
                   const MonotonicClock& clock)
    : LinkPlant(url, std::move(scene), std::move(object), clock), link_([&] {
        try {
          return UdpRobotLink(url, clock);
        } catch (const LinkError& e) {
          throw InputError(std::string("--robot: ") + e.what());
        }
      }()) {
  // The first command is HB 1: it opens the session, moves nothing, and its answer says who
  // is there.
  for (int i = 0; !last_ack_ && i < 4 && link_.stats().malformed == 0; ++i) {
    link_.heartbeat(now_ms());  // one datagram may be lost: ask again
    read_until(now_ms() + answer_ms, true);
  }
  if (!last_ack_) {
    stop_now();  // whatever is at the other end (the destructor will not run)
    if (link_.stats().malformed > 0)
      throw InputError("--robot " + url + ": the robot answers, but not in the PB1 protocol (" +
                       link_.stats().last_error + "; docs/ROBOT_LINK.md)");
    throw InputError("--robot " + url + ": no robot answers (no ACK within " +
                     std::to_string(answer_ms * 4) + " ms; is robot-sim or the robot running?)");
  }
}

UdpPlant::~UdpPlant() {
  // Best effort: a lost STOP is caught by the robot's deadman anyway.
  stop_now();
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
  return true;
}

}  // namespace pushbench::link
