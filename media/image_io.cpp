#include "media/image_io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/core/hash.h"

namespace pushbench::media {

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
std::string encode(const draw::Image& img, const char* ext, const std::vector<int>& params) {
  if (img.width <= 0 || img.height <= 0) throw draw::RenderError("cannot encode an empty image");
  cv::Mat rgba(img.height, img.width, CV_8UC4, const_cast<uint8_t*>(img.rgba.data()));
  cv::Mat bgr;
  cv::cvtColor(rgba, bgr, cv::COLOR_RGBA2BGR);
  std::vector<uchar> buf;
  if (!cv::imencode(ext, bgr, buf, params))
    throw draw::RenderError(std::string(ext + 1) + " encoding failed");
  return std::string(buf.begin(), buf.end());
}
}  // namespace

std::string encode_png(const draw::Image& img, double dpi) {
  std::string png = encode(img, ".png", {cv::IMWRITE_PNG_COMPRESSION, 6});
  return dpi > 0.0 ? with_dpi(std::move(png), dpi) : png;
}

std::string encode_jpeg(const draw::Image& img, int quality) {
  return encode(img, ".jpg", {cv::IMWRITE_JPEG_QUALITY, std::clamp(quality, 1, 100)});
}

void write_png(const std::string& path, const draw::Image& img, double dpi) {
  write_file_atomically(path, encode_png(img, dpi));
}

std::optional<std::pair<long long, long long>> peek_image_size(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char h[32] = {};
  in.read(reinterpret_cast<char*>(h), sizeof h);
  const std::streamsize got = in.gcount();
  auto be16 = [](const unsigned char* p) { return (long long)p[0] << 8 | p[1]; };
  auto be32 = [](const unsigned char* p) {
    return (long long)p[0] << 24 | (long long)p[1] << 16 | (long long)p[2] << 8 | p[3];
  };
  auto le32 = [](const unsigned char* p) {
    return (long long)(int32_t)(uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 |
                                uint32_t(p[3]) << 24);
  };
  if (got >= 24 && std::memcmp(h, "\x89PNG\r\n\x1a\n", 8) == 0)  // IHDR comes first
    return std::pair{be32(h + 16), be32(h + 20)};
  if (got >= 26 && h[0] == 'B' && h[1] == 'M')
    return std::pair{std::llabs(le32(h + 18)), std::llabs(le32(h + 22))};
  if (got >= 4 && h[0] == 0xff && h[1] == 0xd8) {
    // JPEG: walk the segments to the first start-of-frame; its header holds the size.
    in.clear();
    in.seekg(2);
    for (int segments = 0; segments < 1000 && in; ++segments) {
      unsigned char m[4];
      if (!in.read(reinterpret_cast<char*>(m), 4) || m[0] != 0xff) return std::nullopt;
      const int marker = m[1];
      const long long len = be16(m + 2);
      const bool sof =
          marker >= 0xc0 && marker <= 0xcf && marker != 0xc4 && marker != 0xc8 && marker != 0xcc;
      if (sof) {
        unsigned char f[5];
        if (!in.read(reinterpret_cast<char*>(f), 5)) return std::nullopt;
        return std::pair{be16(f + 3), be16(f + 1)};
      }
      if (len < 2) return std::nullopt;
      in.seekg(len - 2, std::ios::cur);
    }
    return std::nullopt;
  }
  if (got >= 3 && h[0] == 'P' && h[1] >= '1' && h[1] <= '6') {
    // PNM: "P5 <ws> width <ws> height", with '#' comments anywhere between.
    in.clear();
    in.seekg(2);
    long long v[2];
    for (long long& x : v) {
      int c = in.get();
      while (in && (std::isspace(c) || c == '#')) {
        if (c == '#')
          while (in && c != '\n') c = in.get();
        c = in.get();
      }
      if (!in || !std::isdigit(c)) return std::nullopt;
      x = 0;
      while (in && std::isdigit(c) && x < (1LL << 40)) x = x * 10 + (c - '0'), c = in.get();
    }
    return std::pair{v[0], v[1]};
  }
  return std::nullopt;
}

void check_image_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": no such image file");
  if (const auto size = peek_image_size(path)) {
    const std::string why = frame_size_problem(size->first, size->second);
    if (!why.empty()) throw InputError(path + ": image " + why);
  }
}

DecodedImage decode_image(const std::string& path, bool grey) {
  check_image_file(path);
  // Formats whose header is not read here (TIFF, WebP...) stop at OpenCV's own pixel limit,
  // set to ours before its first use; its assertion becomes a clear error below.
  static const bool limit_set = [] {
    return ::setenv("OPENCV_IO_MAX_IMAGE_PIXELS", std::to_string(kMaxFramePixels).c_str(), 0) == 0;
  }();
  (void)limit_set;
  cv::Mat m;
  try {
    m = cv::imread(path, grey ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
  } catch (const cv::Exception& e) {
    throw InputError(path + ": cannot decode the image (" + e.err + ")");
  }
  if (m.empty()) throw InputError(path + ": not an image OpenCV can read");
  const std::string why = frame_size_problem(m.cols, m.rows);
  if (!why.empty()) throw InputError(path + ": image " + why);
  DecodedImage d;
  d.width = m.cols;
  d.height = m.rows;
  d.channels = m.channels();
  d.data.resize(static_cast<size_t>(d.width) * d.height * d.channels);
  for (int y = 0; y < d.height; ++y)
    std::copy_n(m.ptr<uint8_t>(y), static_cast<size_t>(d.width) * d.channels,
                &d.data[static_cast<size_t>(y) * d.width * d.channels]);
  return d;
}

draw::Image read_image(const std::string& path) {
  DecodedImage d = decode_image(path, false);
  cv::Mat m(d.height, d.width, CV_8UC3, d.data.data());
  cv::Mat rgba;
  cv::cvtColor(m, rgba, cv::COLOR_BGR2RGBA);
  draw::Image img(rgba.cols, rgba.rows);
  for (int y = 0; y < rgba.rows; ++y)
    std::copy_n(rgba.ptr<uint8_t>(y), rgba.cols * 4, img.pixel(0, y));
  return img;
}

draw::Image to_image(const GrayImage& g) {
  draw::Image img(g.width, g.height);
  for (size_t i = 0; i < g.pixels.size(); ++i) {
    uint8_t* p = &img.rgba[4 * i];
    p[0] = p[1] = p[2] = g.pixels[i];
    p[3] = 255;
  }
  return img;
}

uint64_t image_hash(const draw::Image& img) {
  Fnv1a h;
  h.add(&img.width, sizeof img.width);
  h.add(&img.height, sizeof img.height);
  h.add(img.rgba.data(), img.rgba.size());
  return h.value();
}

ImageDiff compare_images(const draw::Image& a, const draw::Image& e, int threshold) {
  ImageDiff d;
  d.same_size = a.width == e.width && a.height == e.height;
  if (!d.same_size) return d;
  d.total = static_cast<long>(a.width) * a.height;
  d.diff = draw::Image(a.width, a.height);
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

}  // namespace pushbench::media
