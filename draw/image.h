// An 8-bit RGBA image, top row first: what renderers produce and sinks consume.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace pushbench::draw {

/// A failure of the rendering stack (context, codec, file): carries a one-line message.
struct RenderError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Image {
  int width = 0;              // px
  int height = 0;             // px
  std::vector<uint8_t> rgba;  // width * height * 4 bytes, top row first

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgba(static_cast<size_t>(w) * h * 4, 0) {}
  uint8_t* pixel(int x, int y) { return &rgba[(static_cast<size_t>(y) * width + x) * 4]; }
  const uint8_t* pixel(int x, int y) const {
    return &rgba[(static_cast<size_t>(y) * width + x) * 4];
  }
};

}  // namespace pushbench::draw
