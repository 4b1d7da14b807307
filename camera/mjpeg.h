// A camera as an IP camera serves it: JPEG frames over HTTP as multipart/x-mixed-replace
// ("MJPEG"). MjpegServer is robot-sim's camera; MjpegSource is the controller's FrameSource for
// `--camera http://HOST:PORT/PATH`, for robot-sim and for IP cameras that send Content-Length or
// plain JPEG parts. POSIX sockets and OpenCV's codecs stay in mjpeg.cpp.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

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

/// Frames of an MJPEG stream, read on a thread of its own; grab() gives the newest frame that
/// came since the last grab, and false when none came (a frozen or lost camera: the rig's
/// deadman then stops the robot).
class MjpegSource final : public FrameSource {
 public:
  /// Connects and reads the response's head; throws InputError naming the URL when it cannot
  /// (no server, not HTTP 200, not multipart).
  explicit MjpegSource(const std::string& url);
  ~MjpegSource() override;
  bool grab(double now, GrayImage& out) override;
  long frames() const;         // frames decoded so far
  bool frame_waiting() const;  // a frame came that grab() has not taken yet
  std::string error() const;   // why the stream ended ("" while it runs)

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// True for "http://..." sources.
bool is_http_url(const std::string& source);

}  // namespace pushbench::camera
