// The newest frame of a reader thread, for a control loop that must never wait on it: the reader
// puts each frame as it comes, the loop takes the newest one once, and the frames in between are
// dropped. A device read on its own thread and the MJPEG client both keep their frames here.
#pragma once

#include <mutex>

#include "engine/tracking/frame.h"

namespace pushbench::camera {

class FrameLatch {
 public:
  /// Makes `frame` the newest; `frame` is left with the buffer of the one it replaced.
  void put(GrayImage& frame) {
    std::lock_guard lk(mu_);
    std::swap(newest_, frame);
    ++seq_;
  }
  /// The newest frame come since the last take, stamped `now` (s); false when none came.
  bool take(double now, GrayImage& out) {
    std::lock_guard lk(mu_);
    if (seq_ == taken_) return false;
    taken_ = seq_;
    out = newest_;  // a copy: the reader goes on into `newest_`
    out.time = now;
    return true;
  }
  /// A frame came that take() has not taken yet.
  bool waiting() const {
    std::lock_guard lk(mu_);
    return seq_ != taken_;
  }
  /// Frames put so far.
  long frames() const {
    std::lock_guard lk(mu_);
    return seq_;
  }

 private:
  mutable std::mutex mu_;
  GrayImage newest_;
  long seq_ = 0, taken_ = 0;
};

}  // namespace pushbench::camera
