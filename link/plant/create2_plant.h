// A robot over `serial:/dev/ttyXXX` speaking the iRobot Create 2 Open Interface
// (docs/ROBOT_LINK.md) as the rig's plant: Start, Safe mode and the sensor stream at the
// start; Drive Direct for each command (and every period); the stream's frames say the robot
// is there (one every 15 ms) and what its bumpers and wheel drops feel. The Create 2 has no
// deadman of its own: see ROBOT_LINK.md.
#pragma once

#include <functional>
#include <string>

#include "link/plant/link_plant.h"
#include "link/protocol/create2_oi.h"
#include "link/transport/serial_port.h"

namespace pushbench::link {

class Create2Plant final : public LinkPlant {
 public:
  /// Opens `path` (115200 8N1), starts the OI in Safe mode, asks for the stream and waits up to
  /// `answer_ms` for a valid frame. Throws InputError naming the port when it cannot be opened,
  /// nothing comes, or what comes is not the stream; the robot is told to stop either way.
  Create2Plant(const std::string& path, SceneDef scene, ObjectDef object, int answer_ms = 1000,
               const MonotonicClock& clock = steady_clock());
  ~Create2Plant() override;  // Drive Direct 0 0

  long frames() const { return frames_; }  // valid stream frames read
  long bad_frames() const { return parser_.bad_frames(); }
  double left() const { return left_; }    // wheel travel from the encoders (m)
  double right() const { return right_; }  // m
  /// Called with each stream frame's wheel travel (m) and the wall time it was read (ms).
  void set_frame_observer(std::function<void(double left, double right, int64_t now_ms)> f) {
    on_frame_ = std::move(f);
  }

 private:
  void send(double v, double omega, int64_t now_ms) override;
  bool receive(int timeout_ms, int64_t now_ms) override;
  uint8_t bumps() const override { return bumps_; }

  SerialPort port_;
  oi::StreamParser parser_;
  long frames_ = 0;
  long bytes_ = 0;
  bool have_counts_ = false;
  uint16_t left_count_ = 0, right_count_ = 0;
  double left_ = 0.0, right_ = 0.0;
  uint8_t bumps_ = 0;
  bool write_failed_ = false;  // a write failed: the job is failing, the stop is best effort
  std::function<void(double, double, int64_t)> on_frame_;
};

}  // namespace pushbench::link
