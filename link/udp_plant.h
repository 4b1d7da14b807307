// A robot over `udp://HOST:PORT` as the rig's plant: each control period sends the held command
// (the robot's 200 ms deadman needs one at least that often), reads the acknowledgements, and
// waits for the period's end on the wall clock. The link lost (nothing heard for 250 ms) ends
// the job: the robot is told to stop and advance() throws PlantFault. The robot's pose is the
// tracker's business; this plant knows no truth.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "engine/control/plant.h"
#include "engine/tracking/tracker.h"
#include "link/udp_link.h"

namespace pushbench::link {

class UdpPlant final : public Plant {
 public:
  /// Connects to `url` and waits up to `answer_ms` for the robot to acknowledge a heartbeat.
  /// Throws InputError naming the url when nobody answers or the answer is not the protocol.
  UdpPlant(const std::string& url, SceneDef scene, ObjectDef object, int answer_ms = 1000);
  ~UdpPlant() override;  // tells the robot to stop

  const SceneDef& scene() const override { return scene_; }
  const ObjectDef& object() const override { return object_; }
  void command(double v, double omega) override;
  void advance(int substeps) override;
  double time() const override;  // wall s since the plant was made
  /// A wheel dropped, or the bumper pressed with the robot's rim farther than `bump_reach` from
  /// the object's marker circle: the robot is stopped and PlantFault thrown.
  void tracked(const TrackedState& s) override;

  const UdpRobotLink& link() const { return link_; }
  const std::optional<Ack>& last_ack() const { return last_ack_; }
  const std::string& url() const { return url_; }
  /// Wall time (ms since the plant was made) of the last acknowledgement; -1 before any.
  int64_t heard_ms() const { return heard_ms_; }
  /// Ties the periods to a camera: a period also ends when `frame_ready()` turns true (after at
  /// least half a period), so that each tick reads a frame just come and the deadman counts
  /// from when it came. Without frames, periods go on at their length.
  void set_frame_clock(std::function<bool()> frame_ready) { frame_ready_ = std::move(frame_ready); }
  /// Called with each acknowledgement and the wall time it was read (ms); robot-check's counts.
  void set_ack_observer(std::function<void(const Ack&, int64_t)> f) { on_ack_ = std::move(f); }

 private:
  int64_t now_ms() const;
  void send_held(int64_t now);
  void read_acks(int64_t until_ms, bool first_only = false,
                 int64_t frame_from_ms = -1);  // until then (wall ms), or a frame after from

  std::string url_;
  SceneDef scene_;
  ObjectDef object_;
  UdpRobotLink link_;
  std::chrono::steady_clock::time_point t0_;
  double deadline_s_ = -1.0;      // end of the current period (wall s; < 0: none yet)
  double v_ = 0.0, omega_ = 0.0;  // held command (m/s, rad/s)
  bool sent_in_period_ = false;
  std::optional<Ack> last_ack_;
  int64_t heard_ms_ = -1;
  std::function<void(const Ack&, int64_t)> on_ack_;
  std::function<bool()> frame_ready_;
  double last_tick_s_ = 0.0;  // when the last period ended (wall s)
  bool last_had_frame_ = false;
  double bump_reach_ = 0.03;  // m: tracking error and the bumper's travel
};

}  // namespace pushbench::link
