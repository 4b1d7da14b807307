#include "link/plant/link_plant.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "link/protocol/udp_protocol.h"  // the bumps bits
#include "link/transport/udp_link.h"     // kLinkLost_ms

namespace pushbench::link {

LinkPlant::LinkPlant(std::string url, SceneDef scene, ObjectDef object, const MonotonicClock& clock)
    : url_(std::move(url)),
      scene_(std::move(scene)),
      object_(std::move(object)),
      clock_(clock),
      t0_(clock.now()) {}

int64_t LinkPlant::now_ms() const {
  return static_cast<int64_t>(std::floor((clock_.now() - t0_) * 1000.0));
}

double LinkPlant::time() const { return clock_.now() - t0_; }

void LinkPlant::command(double v, double omega) {
  const bool changed = v != v_ || omega != omega_;
  v_ = v, omega_ = omega;
  if (changed) send_held(now_ms());  // a new command goes at once, not at the next period
}

void LinkPlant::send_held(int64_t now) {
  sent_in_period_ = true;
  ++unanswered_;
  send(v_, omega_, now);
}

void LinkPlant::stop_now() {
  for (int i = 0; i < 3; ++i) send(0.0, 0.0, now_ms());
}

void LinkPlant::fail(const std::string& what) {
  v_ = omega_ = 0.0;
  stop_now();
  throw PlantFault(what);
}

void LinkPlant::read_until(int64_t until_ms, bool first_only, int64_t frame_from_ms) {
  for (;;) {
    const int64_t now = now_ms();
    // 1 ms at a time, so that an answer is timed to the millisecond.
    if (receive(now < until_ms ? 1 : 0, now)) {
      heard_ms_ = now;
      heard_ = true;
      unanswered_ = 0;
      if (first_only) return;
    }
    if (first_only && heard_) return;
    const int64_t t = now_ms();
    // Silence is the robot's when it lasted kLinkLost_ms and a period's commands went
    // unanswered in it; the controller's own (a stall, a drain) is not.
    if (!first_only && t - (heard_ms_ >= 0 ? heard_ms_ : 0) >= kLinkLost_ms &&
        unanswered_ >= lost_after_sends_)
      fail("robot link lost: nothing heard from " + url_ + " for " +
           std::to_string(t - std::max<int64_t>(0, heard_ms_)) + " ms (at t=" + std::to_string(t) +
           " ms; " + std::to_string(unanswered_) + " commands unanswered)");
    if (now >= until_ms) return;
    if (frame_from_ms >= 0 && now >= frame_from_ms && frame_ready_()) return;
  }
}

void LinkPlant::tracked(const TrackedState& s) {
  if (!heard_) return;
  const uint8_t b = bumps();
  auto fault = [&](const std::string& what) {
    char at[96];
    std::snprintf(at, sizeof at, " (robot tracked at %.3f, %.3f m; bumps %u)", s.X_WR.p.x,
                  s.X_WR.p.y, b);
    fail(what + at);
  };
  if (b & (kBumpWheelDropRight | kBumpWheelDropLeft))
    fault("robot wheel dropped: the robot was lifted or is over an edge");
  if (b & (kBumpRight | kBumpLeft)) {
    const double gap =
        norm(s.X_WR.p - s.X_WO.p) - scene_.robot.radius - object_.marker_bounding_radius();
    if (gap > 0.03)  // tracking error and the bumper's travel
      fault("robot bumped into something that is not the object (" +
            std::to_string(static_cast<int>(gap * 1000)) + " mm from it)");
  }
}

void LinkPlant::advance(int substeps) {
  const double period = substeps * scene_.time_step;
  // At one command a period, the silence of kLinkLost_ms spans this many (7 at 30 Hz).
  lost_after_sends_ = std::max(1, static_cast<int>(kLinkLost_ms / (1000.0 * period)));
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
    read_until(until_ms, false, static_cast<int64_t>(std::ceil(from * 1000.0)));
    last_had_frame_ = now_ms() < until_ms;  // it ended before its time: a frame came
    last_tick_s_ = time();
    return;
  }
  // A period that started late (a slow frame) is not made up for by a short one after it.
  deadline_s_ = deadline_s_ < 0.0 ? now + period : std::max(deadline_s_ + period, now);
  if (deadline_s_ > now + period) deadline_s_ = now + period;
  read_until(static_cast<int64_t>(std::llround(deadline_s_ * 1000.0)));
}

}  // namespace pushbench::link
