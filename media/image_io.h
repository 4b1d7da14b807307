// PNG files and image comparison (snapshot tests). PNG coding is OpenCV's; writes are atomic.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "draw/image.h"
#include "engine/tracking/frame.h"

namespace pushbench::media {

/// PNG bytes; `dpi` > 0 adds a pHYs chunk so that documents size the figure right.
std::string encode_png(const draw::Image& image, double dpi = 0.0);
/// JPEG bytes at `quality` (1-100): the streamed frames.
std::string encode_jpeg(const draw::Image& image, int quality = 80);
/// Writes a PNG atomically (temp file, fsync, rename); throws InputError naming the path.
void write_png(const std::string& path, const draw::Image& image, double dpi = 0.0);
/// Reads a PNG (or any format OpenCV reads) as RGBA; throws InputError naming the path.
draw::Image read_image(const std::string& path);

/// Width and height from an image file's header, without decoding it (PNG, JPEG, PNM, BMP);
/// nullopt for other formats or a header too short to tell.
std::optional<std::pair<long long, long long>> peek_image_size(const std::string& path);
/// Refuses, before any pixel is decoded, a path that is not a regular file or an image whose
/// header declares a size outside the frame limits (engine/tracking/frame.h). Throws InputError.
void check_image_file(const std::string& path);
/// Decodes an image after check_image_file, as grey (`grey`) or BGR, through OpenCV; OpenCV's
/// own failures become InputError naming the path. Returns rows of `channels` bytes per pixel.
struct DecodedImage {
  int width = 0, height = 0, channels = 0;
  std::vector<uint8_t> data;  // row-major, top row first
};
DecodedImage decode_image(const std::string& path, bool grey);

/// A grey camera frame as an RGBA image (to write it as PNG or video).
draw::Image to_image(const GrayImage& grey);

/// FNV-1a of size and pixels: the exact-match check of snapshot tests.
uint64_t image_hash(const draw::Image& image);

struct ImageDiff {
  bool same_size = false;
  long differing = 0;  // pixels with a channel that differs by more than the threshold
  long total = 0;      // pixels compared
  int max_delta = 0;   // largest channel difference (grey levels)
  draw::Image diff;    // differing pixels red over a faded copy of `expected`
  double fraction() const { return total ? static_cast<double>(differing) / total : 1.0; }
};
/// Compares two images channel by channel against `threshold` (grey levels).
ImageDiff compare_images(const draw::Image& actual, const draw::Image& expected, int threshold);

}  // namespace pushbench::media
