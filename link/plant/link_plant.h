// What every robot link's plant shares: its clock (the machine's steady clock, or a test's), the
// pacing of control periods (by the clock, or by the camera stream's frames), the held command sent
// at least once a period, the link lost after kLinkLost_ms of silence while it was spoken to, and
// the robot's sensors checked against what was tracked. A transport (UdpPlant, Create2Plant) says
// how a command goes out and what comes back.
#pragma once

#include <functional>
#include <string>

#include "engine/control/plant.h"
#include "engine/core/clock.h"
#include "engine/tracking/tracker.h"

namespace pushbench::link {

class LinkPlant : public Plant {
 public:
  const SceneDef& scene() const override { return scene_; }
  const ObjectDef& object() const override { return object_; }
  void command(double v, double omega) override;
  void advance(int substeps) override;
  double time() const override;  // clock s since the plant was made
  /// A wheel dropped, or the bumper pressed with the robot's rim farther than 3 cm from the
  /// object's marker circle: the robot is stopped and PlantFault thrown.
  void tracked(const TrackedState& s) override;

  /// Ties the periods to a camera: a period also ends when `frame_ready()` turns true (after at
  /// least half a period), so that each tick reads a frame just come and the deadman counts
  /// from when it came. Without frames, periods go on at their length.
  void set_frame_clock(std::function<bool()> frame_ready) { frame_ready_ = std::move(frame_ready); }
  /// Reads what comes for `ms` without sending (answers still in flight); throws PlantFault
  /// when the link is lost meanwhile.
  void drain(int ms) { read_until(now_ms() + ms); }
  const std::string& url() const { return url_; }
  /// When the robot was last heard (clock ms since the plant was made); -1 before.
  int64_t heard_ms() const { return heard_ms_; }

 protected:
  LinkPlant(std::string url, SceneDef scene, ObjectDef object, const MonotonicClock& clock);
  int64_t now_ms() const;
  /// Sends the held command (v, omega; both 0: stop) now.
  virtual void send(double v, double omega, int64_t now_ms) = 0;
  /// Takes what has come within `timeout_ms`; true when the robot was heard (it answered).
  virtual bool receive(int timeout_ms, int64_t now_ms) = 0;
  /// The bumper and wheel-drop bits the robot last reported (ROBOT_LINK.md's `bumps`).
  virtual uint8_t bumps() const = 0;
  /// Reads until `until_ms` (or the first answer, or a frame after `frame_from_ms`); throws
  /// PlantFault when the link is lost.
  void read_until(int64_t until_ms, bool first_only = false, int64_t frame_from_ms = -1);
  void stop_now();  // tells the robot to stop, three times (best effort)
  [[noreturn]] void fail(const std::string& what);  // stop, then PlantFault

  std::string url_;
  SceneDef scene_;
  ObjectDef object_;
  bool heard_ = false;  // anything answered since the plant was made

 private:
  void send_held(int64_t now);
  const MonotonicClock& clock_;
  double t0_;                     // the clock when the plant was made (s)
  double deadline_s_ = -1.0;      // end of the current period (s; < 0: none yet)
  double v_ = 0.0, omega_ = 0.0;  // held command (m/s, rad/s)
  bool sent_in_period_ = false;
  int64_t heard_ms_ = -1;
  // Commands sent since the robot was last heard, and how many make a silence the robot's: a
  // period's worth for each period in kLinkLost_ms. A controller that sent nothing (stalled on
  // a slow frame, or draining) has not been refused an answer.
  int unanswered_ = 0;
  int lost_after_sends_ = 1;
  std::function<bool()> frame_ready_;
  double last_tick_s_ = 0.0;  // when the last period ended (s)
  bool last_had_frame_ = false;
};

}  // namespace pushbench::link
