// AprilTag detection (libapriltag 3.3) behind plain types; apriltag's own types stay in the .cpp.
// One detector per thread: a detector is not thread-safe.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "engine/core/geometry.h"
#include "engine/tracking/frame.h"

namespace pushbench {

struct TagDetection {
  int id = -1;
  std::string family;
  std::array<Vec2, 4> corners;  // px, in the library's order and pixel convention
  Vec2 centre;                  // px
  double margin = 0.0;          // decision margin (higher is a cleaner decode)
  int hamming = 0;              // bits corrected
};

struct DetectorOptions {
  std::string family = "tag36h11";
  float decimate = 1.0f;  // quad_decimate: >1 is faster and less precise
  float sigma = 0.0f;     // quad_sigma: Gaussian blur before quad detection (px)
  bool refine_edges = true;
  int max_hamming = 1;  // bits the decoder may correct
  // min_white_black_diff (grey levels): tiles whose range is below it are not segmented. The
  // library's 5 lets sensor noise on flat table segment into many small components.
  int min_contrast = 5;
  int threads = 1;
};

class TagDetector {
 public:
  /// Throws InputError for an unknown family, and for tag16h5 (its false-positive rate is high).
  explicit TagDetector(const DetectorOptions& options = {});
  ~TagDetector();
  TagDetector(const TagDetector&) = delete;
  TagDetector& operator=(const TagDetector&) = delete;

  /// Every tag in the frame.
  std::vector<TagDetection> detect(const GrayImage& image);
  /// Tags inside `region` only (clipped to the image); corners are in full-frame pixels.
  std::vector<TagDetection> detect(const GrayImage& image, PixelRect region);
  const DetectorOptions& options() const { return options_; }

 private:
  struct Impl;
  DetectorOptions options_;
  std::unique_ptr<Impl> impl_;
};

/// A family's code for `id` as cells: `width` x `width` values, 1 = white, row 0 at the top of
/// the tag as the camera sees it; the black border spans cells [border, width - border).
struct TagPattern {
  int width = 0;         // cells per side, including the white outer ring
  int border_width = 0;  // cells across the black border square (the marker's size)
  std::vector<uint8_t> cells;
};
/// Throws InputError for an unknown family or an id outside it.
TagPattern tag_pattern(const std::string& family, int id);

}  // namespace pushbench
