// A simulated camera's frames drawn and encoded on a thread of their own. A real-time loop
// (robot-sim) answering the robot link only takes the exposures, in microseconds; the drawing
// and the JPEG (tens of ms, several times that on a loaded machine) never delay an answer.
#pragma once

#include <functional>
#include <memory>

#include "camera/sim_camera.h"

namespace pushbench::camera {

class CameraThread {
 public:
  /// Draws whole frames as `def` with noise `seed` (as SimCamera's) and hands each to
  /// `deliver`, on the camera's thread.
  CameraThread(const CameraDef& def, uint64_t seed,
               std::function<void(const GrayImage&, double time)> deliver);
  ~CameraThread();  // draws what is waiting, then joins
  CameraThread(const CameraThread&) = delete;
  CameraThread& operator=(const CameraThread&) = delete;
  /// Queues an exposure to draw. One waits at most: a newer one replaces one not yet drawn, as
  /// a camera drops the frames it cannot send.
  void draw(SimCamera::Exposure e);
  /// Waits until every exposure handed over is delivered (or dropped).
  void flush();
  long drawn() const;    // frames delivered
  long dropped() const;  // exposures replaced before they were drawn

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pushbench::camera
