#include "render/image_io.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/core/hash.h"

namespace pushbench::render {

namespace {

uint32_t crc32(const unsigned char* p, size_t n) {
  uint32_t c = 0xffffffffu;
  for (size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
  }
  return c ^ 0xffffffffu;
}

void put_u32(std::string& s, uint32_t v) {
  for (int i = 3; i >= 0; --i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

/// The pHYs chunk (pixels per metre), inserted right after IHDR (8-byte signature + 25 bytes).
std::string with_dpi(std::string png, double dpi) {
  const uint32_t ppm = static_cast<uint32_t>(std::lround(dpi / 0.0254));
  std::string body = "pHYs";
  put_u32(body, ppm);
  put_u32(body, ppm);
  body.push_back(1);  // unit: metre
  std::string chunk;
  put_u32(chunk, 9);
  chunk += body;
  put_u32(chunk, crc32(reinterpret_cast<const unsigned char*>(body.data()), body.size()));
  png.insert(8 + 25, chunk);
  return png;
}

}  // namespace

namespace {
/// An RGBA image encoded by OpenCV in the format of `ext` (".png", ".jpg") with `params`.
std::string encode(const Image& img, const char* ext, const std::vector<int>& params) {
  if (img.width <= 0 || img.height <= 0) throw RenderError("cannot encode an empty image");
  cv::Mat rgba(img.height, img.width, CV_8UC4, const_cast<uint8_t*>(img.rgba.data()));
  cv::Mat bgr;
  cv::cvtColor(rgba, bgr, cv::COLOR_RGBA2BGR);
  std::vector<uchar> buf;
  if (!cv::imencode(ext, bgr, buf, params))
    throw RenderError(std::string(ext + 1) + " encoding failed");
  return std::string(buf.begin(), buf.end());
}
}  // namespace

std::string encode_png(const Image& img, double dpi) {
  std::string png = encode(img, ".png", {cv::IMWRITE_PNG_COMPRESSION, 6});
  return dpi > 0.0 ? with_dpi(std::move(png), dpi) : png;
}

std::string encode_jpeg(const Image& img, int quality) {
  return encode(img, ".jpg", {cv::IMWRITE_JPEG_QUALITY, std::clamp(quality, 1, 100)});
}

void write_png(const std::string& path, const Image& img, double dpi) {
  write_file_atomically(path, encode_png(img, dpi));
}

Image read_image(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw InputError(path + ": no such image file");
  const cv::Mat m = cv::imread(path, cv::IMREAD_COLOR);
  if (m.empty()) throw InputError(path + ": not an image OpenCV can read");
  cv::Mat rgba;
  cv::cvtColor(m, rgba, cv::COLOR_BGR2RGBA);
  Image img(rgba.cols, rgba.rows);
  for (int y = 0; y < rgba.rows; ++y)
    std::copy_n(rgba.ptr<uint8_t>(y), rgba.cols * 4, img.pixel(0, y));
  return img;
}

Image to_image(const GrayImage& g) {
  Image img(g.width, g.height);
  for (size_t i = 0; i < g.pixels.size(); ++i) {
    uint8_t* p = &img.rgba[4 * i];
    p[0] = p[1] = p[2] = g.pixels[i];
    p[3] = 255;
  }
  return img;
}

uint64_t image_hash(const Image& img) {
  Fnv1a h;
  h.add(&img.width, sizeof img.width);
  h.add(&img.height, sizeof img.height);
  h.add(img.rgba.data(), img.rgba.size());
  return h.value();
}

ImageDiff compare_images(const Image& a, const Image& e, int threshold) {
  ImageDiff d;
  d.same_size = a.width == e.width && a.height == e.height;
  if (!d.same_size) return d;
  d.total = static_cast<long>(a.width) * a.height;
  d.diff = Image(a.width, a.height);
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const uint8_t* p = a.pixel(x, y);
      const uint8_t* q = e.pixel(x, y);
      int m = 0;
      for (int c = 0; c < 3; ++c) m = std::max(m, std::abs(int(p[c]) - int(q[c])));
      d.max_delta = std::max(d.max_delta, m);
      uint8_t* o = d.diff.pixel(x, y);
      if (m > threshold) {
        ++d.differing;
        o[0] = 255, o[1] = 0, o[2] = 0;
      } else {
        const uint8_t grey = static_cast<uint8_t>(192 + (q[0] + q[1] + q[2]) / 12);
        o[0] = o[1] = o[2] = grey;
      }
      o[3] = 255;
    }
  return d;
}

}  // namespace pushbench::render
