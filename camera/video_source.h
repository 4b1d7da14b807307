// Frames from OpenCV's VideoCapture: a camera device (/dev/videoN) or a video file, as a
// FrameSource for the camera tracker.
#pragma once

#include <memory>
#include <string>

#include "engine/tracking/frame.h"

namespace pushbench::camera {

class VideoSource final : public FrameSource {
 public:
  /// Opens `source`: a path under /dev/ or a number for a camera, else a video file. A camera
  /// is asked for `width` x `height` px when they are given (the calibration's size; a camera
  /// may answer with another, which the caller checks). Throws InputError naming the source
  /// when it cannot be opened.
  explicit VideoSource(const std::string& source, int width = 0, int height = 0);
  ~VideoSource() override;
  /// The next frame (files: in order, timed by the file's frame rate; cameras: wall time).
  bool grab(double now, GrayImage& out) override;
  double fps() const;
  bool is_file() const { return is_file_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  bool is_file_ = true;
  long index_ = 0;
};

/// Reads an image file as grey; throws InputError naming it.
GrayImage read_gray(const std::string& path);

}  // namespace pushbench::camera
