// Where rendered frames go: numbered PNGs in a directory, or a video file. A video is written
// under a temporary name and renamed only when finished, so a failed run leaves no partial file
// under the final name.
#pragma once

#include <memory>
#include <string>

#include "draw/image.h"

namespace pushbench::media {

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  /// Appends a frame; every frame must have the first frame's size. Throws RenderError.
  virtual void write(const draw::Image& frame) = 0;
  /// Completes the output (renames the video into place). Without it nothing is kept.
  virtual void finish() = 0;
  /// What was (or will be) written, for messages.
  virtual std::string path() const = 0;
  /// Anything the user should know (a codec fallback); empty when nothing.
  virtual std::string note() const { return ""; }
  long frames() const { return frames_; }

 protected:
  long frames_ = 0;
};

/// DIR/frame_000000.png, ... ; creates DIR. Throws InputError when DIR cannot be written.
std::unique_ptr<FrameSink> make_png_sink(const std::string& dir);

/// A video through OpenCV at `fps`: ".mp4" with H.264 (fourcc avc1) or ".avi" with MJPG;
/// `fourcc` overrides the codec. When H.264 cannot be opened for ".mp4" (and no fourcc was
/// given), falls back to MJPG in a ".avi" beside it and says so in `note()`.
/// Throws InputError for an unknown extension or an unwritable directory, RenderError for a
/// codec that cannot be opened.
std::unique_ptr<FrameSink> make_video_sink(const std::string& path, double fps,
                                           const std::string& fourcc = "");

/// Whether H.264 in MP4 can be written here (used by tests and the demo).
bool h264_available();

}  // namespace pushbench::media
