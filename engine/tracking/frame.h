// Camera frames as the engine sees them: 8-bit grey images with their capture time, from any
// FrameSource (the simulated ceiling camera in render/, a real camera or a video file in app/).
#pragma once

#include <cstdint>
#include <vector>

namespace pushbench {

struct GrayImage {
  int width = 0, height = 0;    // px
  std::vector<uint8_t> pixels;  // width * height, row-major, top row first
  double time = 0.0;            // when the frame was exposed (s; simulated or wall)
  uint8_t at(int x, int y) const { return pixels[static_cast<size_t>(y) * width + x]; }
};

/// A rectangle of pixels: [x0, x1) x [y0, y1).
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x1 <= x0 || y1 <= y0; }
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  /// The newest frame exposed at or before `now` (s) minus the source's latency, into `out`.
  /// Returns false when no frame is available (end of a video, a camera that stopped).
  virtual bool grab(double now, GrayImage& out) = 0;
  /// Hint: only these regions will be read from the next frame (a simulated camera may render
  /// just them); an empty list means the whole frame.
  virtual void set_regions(const std::vector<PixelRect>&) {}
  /// Makes the last grabbed frame whole when only regions of it were filled (a simulated
  /// camera renders just the regions asked for); sources of whole frames leave it as it is.
  virtual void complete(GrayImage&) {}
};

}  // namespace pushbench
