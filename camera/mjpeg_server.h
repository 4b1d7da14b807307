// A camera as an IP camera serves it: JPEG frames over HTTP as multipart/x-mixed-replace
// ("MJPEG"). robot-sim's camera. POSIX sockets and OpenCV's codec stay in mjpeg_server.cpp.
#pragma once

#include <cstdint>
#include <memory>

#include "engine/tracking/frame.h"

namespace pushbench::camera {

/// Serves `GET /stream.mjpg` (every frame published from then on) and `GET /frame.jpg` (the
/// newest) on 127.0.0.1:`port` (0: any free port), on threads of its own; at most 4 streams.
class MjpegServer {
 public:
  explicit MjpegServer(uint16_t port);  // throws InputError naming the port
  ~MjpegServer();
  MjpegServer(const MjpegServer&) = delete;
  MjpegServer& operator=(const MjpegServer&) = delete;
  uint16_t port() const;
  /// Encodes `frame` (grey) at `quality` and hands it to every stream; never waits for one.
  void publish(const GrayImage& frame, int quality = 85);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pushbench::camera
