#include "link/udp_plant.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <thread>

#include "engine/core/error.h"

namespace pushbench::link {

UdpPlant::UdpPlant(const std::string& url, SceneDef scene, ObjectDef object, int answer_ms)
    : url_(url),
      scene_(std::move(scene)),
      object_(std::move(object)),
      link_([&] {
        try {
          return UdpRobotLink(url);
        } catch (const LinkError& e) {
          throw InputError(std::string("--robot: ") + e.what());
        }
      }()),
      t0_(std::chrono::steady_clock::now()) {
  // The first command is a heartbeat: it moves nothing, and its answer says who is there.
  for (int i = 0; !last_ack_ && i < 4 && link_.stats().malformed == 0; ++i) {
    link_.heartbeat(now_ms());  // one datagram may be lost: ask again
    read_acks(now_ms() + answer_ms, true);
  }
  if (!last_ack_) {
    // Whatever is at the other end, it is told to stop (the destructor will not run).
    for (int i = 0; i < 3; ++i) link_.stop(now_ms());
    if (link_.stats().malformed > 0)
      throw InputError("--robot " + url + ": the robot answers, but not in the PB1 protocol (" +
                       link_.stats().last_error + "; docs/ROBOT_LINK.md)");
    throw InputError("--robot " + url + ": no robot answers (no ACK within " +
                     std::to_string(answer_ms * 4) + " ms; is robot-sim or the robot running?)");
  }
}

UdpPlant::~UdpPlant() {
  // Best effort, three times: a lost STOP is caught by the robot's deadman anyway.
  for (int i = 0; i < 3; ++i) link_.stop(now_ms());
}

int64_t UdpPlant::now_ms() const {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() -
                                                               t0_)
      .count();
}

double UdpPlant::time() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

void UdpPlant::command(double v, double omega) {
  const bool changed = v != v_ || omega != omega_;
  v_ = v, omega_ = omega;
  if (changed) send_held(now_ms());  // a new command goes at once, not at the next period
}

void UdpPlant::send_held(int64_t now) {
  sent_in_period_ = true;
  if (v_ == 0.0 && omega_ == 0.0)
    link_.stop(now);
  else
    link_.velocity(std::clamp(v_, -kMaxSpeed, kMaxSpeed),
                   std::clamp(omega_, -kMaxTurnRate, kMaxTurnRate), now);
}

void UdpPlant::read_acks(int64_t until_ms, bool first_only, int64_t frame_from_ms) {
  for (;;) {
    const int64_t now = now_ms();
    // 1 ms at a time, so that a round trip is known to the millisecond.
    const std::optional<Ack> a = link_.poll(now < until_ms ? 1 : 0, now);
    if (a) {
      last_ack_ = a;
      heard_ms_ = now;  // as the link counts it
      if (on_ack_) on_ack_(*a, heard_ms_);
      if (first_only) return;
    }
    if (first_only && link_.stats().malformed > 0) return;  // an answer, if not the protocol
    if (!first_only && link_.lost(now_ms())) {
      for (int i = 0; i < 3; ++i) link_.stop(now_ms());
      const int64_t t = now_ms();
      throw PlantFault("robot link lost: nothing heard from " + url_ + " for " +
                       std::to_string(heard_ms_ >= 0 ? t - heard_ms_ : t) +
                       " ms (at t=" + std::to_string(t) + " ms)");
    }
    if (now >= until_ms) return;
    if (frame_from_ms >= 0 && now >= frame_from_ms && frame_ready_()) return;
  }
}

void UdpPlant::tracked(const TrackedState& s) {
  if (!last_ack_) return;
  const uint8_t b = last_ack_->bumps;
  auto fault = [&](const std::string& what) {
    v_ = omega_ = 0.0;
    for (int i = 0; i < 3; ++i) link_.stop(now_ms());
    char at[96];
    std::snprintf(at, sizeof at, " (robot tracked at %.3f, %.3f m; bumps %u)", s.X_WR.p.x,
                  s.X_WR.p.y, b);
    throw PlantFault(what + at);
  };
  if (b & (kBumpWheelDropRight | kBumpWheelDropLeft))
    fault("robot wheel dropped: the robot was lifted or is over an edge");
  if (b & (kBumpRight | kBumpLeft)) {
    const double gap =
        norm(s.X_WR.p - s.X_WO.p) - scene_.robot.radius - object_.marker_bounding_radius();
    if (gap > bump_reach_)
      fault("robot bumped into something that is not the object (" +
            std::to_string(static_cast<int>(gap * 1000)) + " mm from it)");
  }
}

void UdpPlant::advance(int substeps) {
  const double period = substeps * scene_.time_step;
  const double now = time();
  if (!sent_in_period_) send_held(now_ms());  // at least one command a period: the deadman
  sent_in_period_ = false;
  if (frame_ready_) {
    // On the camera's clock: the period ends with the next frame (not before half a period).
    // Without one it ends a tenth late after a period a frame ended (a frame on time is not
    // raced), then at full periods, so that a frozen camera's deadman fires about on time.
    const double from = last_tick_s_ + 0.5 * period;
    const double until = last_tick_s_ + (last_had_frame_ ? 1.1 : 1.0) * period;
    const int64_t until_ms = static_cast<int64_t>(std::ceil(until * 1000.0));
    read_acks(until_ms, false, static_cast<int64_t>(std::ceil(from * 1000.0)));
    last_had_frame_ = now_ms() < until_ms;  // it ended before its time: a frame came
    last_tick_s_ = time();
    return;
  }
  // A period that started late (a slow frame) is not made up for by a short one after it.
  deadline_s_ = deadline_s_ < 0.0 ? now + period : std::max(deadline_s_ + period, now);
  if (deadline_s_ > now + period) deadline_s_ = now + period;
  read_acks(static_cast<int64_t>(std::llround(deadline_s_ * 1000.0)));
}

}  // namespace pushbench::link
