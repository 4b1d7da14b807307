// A camera read on a thread of its own, the newest frame kept: for a device whose reads block
// until its next frame and queue old ones (V4L2 through OpenCV), so that the control loop
// never waits on it and always reads the newest frame. Like MjpegSource, it says when a frame
// has come (frame_waiting), for the robot link's frame clock.
#pragma once

#include <memory>
#include <string>

#include "engine/tracking/frame.h"

namespace pushbench::camera {

class LiveSource final : public FrameSource {
 public:
  /// Reads `source` (whose grab may block) until it ends or this is destroyed.
  explicit LiveSource(std::unique_ptr<FrameSource> source);
  ~LiveSource() override;
  /// The newest frame come since the last grab, stamped `now`; false when none came.
  bool grab(double now, GrayImage& out) override;
  bool frame_waiting() const;
  long frames() const;  // frames read from the source so far
  bool ended() const;   // the source gave no more frames (a camera that stopped)

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pushbench::camera
