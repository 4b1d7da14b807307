// Camera frames as the engine sees them: 8-bit grey images with their capture time, from any
// FrameSource (the simulated ceiling camera in render/, a real camera or a video file in app/).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace pushbench {

/// Frames the detector takes: libapriltag crashes on images under 3 px high (and no tag fits
/// in fewer than 8), and a larger frame would take gigabytes to decode.
constexpr int kMinFrameSide = 8;                  // px
constexpr int kMaxFrameSide = 16384;              // px
constexpr long long kMaxFramePixels = 1LL << 27;  // px (134 M: 128 MiB of grey)
/// "" when a frame of this size is fine, else why not ("is 100x2 px; ...").
inline std::string frame_size_problem(long long width, long long height) {
  const bool small = width < kMinFrameSide || height < kMinFrameSide;
  const bool large =
      width > kMaxFrameSide || height > kMaxFrameSide || width * height > kMaxFramePixels;
  if (!small && !large) return "";  // the common case (every video frame) builds no text
  const std::string size = std::to_string(width) + "x" + std::to_string(height) + " px";
  if (small)
    return "is " + size + "; at least " + std::to_string(kMinFrameSide) + " px each side needed";
  return "is " + size + "; at most " + std::to_string(kMaxFrameSide) + " px a side and " +
         std::to_string(kMaxFramePixels) + " px in all";
}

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
