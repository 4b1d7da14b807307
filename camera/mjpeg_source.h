// The controller's camera over HTTP (`--camera http://HOST:PORT/PATH`): the frames of an MJPEG
// stream, robot-sim's or an IP camera's that sends Content-Length or plain JPEG parts, read on a
// thread of its own. POSIX sockets and OpenCV's codec stay in mjpeg_source.cpp.
#pragma once

#include <memory>
#include <string>

#include "engine/tracking/frame.h"

namespace pushbench::camera {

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
