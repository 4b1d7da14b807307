// One drawing description for every output: a list of 2-D primitives in pixels (y down). The GL
// rasterizer turns it into an Image and the SVG writer into a vector file, so no drawing code
// exists twice.
#pragma once

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

namespace pushbench::draw {

struct Rgba {
  uint8_t r = 0, g = 0, b = 0, a = 255;
  constexpr Rgba with_alpha(uint8_t alpha) const { return {r, g, b, alpha}; }
  constexpr bool operator==(const Rgba&) const = default;
};

struct Px {
  double x = 0.0, y = 0.0;  // px, origin top-left, y down
};

enum class Anchor { kStart, kMiddle, kEnd };  // horizontal text alignment

struct Stroke {  // an open or closed polyline
  std::vector<Px> points;
  Rgba colour;
  double width = 1.0;  // px
  bool closed = false;
};
struct Fill {  // a simple polygon, convex or not
  std::vector<Px> points;
  Rgba colour;
  bool antialias = true;  // false: hard edges, no fringe (seamless tilings, supersampling)
};
struct Disc {  // a circle, filled and/or outlined
  Px centre;
  double radius = 1.0;      // px
  Rgba fill{0, 0, 0, 0};    // alpha 0: not filled
  Rgba stroke{0, 0, 0, 0};  // alpha 0: no outline
  double width = 1.0;       // outline width (px)
};
struct Text {
  Px at;               // baseline point (px), before rotation
  std::string text;    // UTF-8
  double size = 13.0;  // line height, ascent + descent (px)
  Rgba colour;
  Anchor anchor = Anchor::kStart;
  bool vertical = false;  // rotated 90 degrees counter-clockwise about `at`
};

using Primitive = std::variant<Stroke, Fill, Disc, Text>;

/// A picture: background, size and primitives painted in order.
struct Canvas {
  int width = 640;   // px
  int height = 480;  // px
  Rgba background{255, 255, 255, 255};
  std::vector<Primitive> items;

  void line(Px a, Px b, Rgba c, double w = 1.0);
  void polyline(std::vector<Px> pts, Rgba c, double w = 1.0, bool closed = false);
  void fill(std::vector<Px> pts, Rgba c, bool antialias = true);
  void rect(Px min, Px max, Rgba c);
  void disc(Px c, double r, Rgba fill_colour, Rgba stroke = {0, 0, 0, 0}, double w = 1.0);
  void text(Px at, std::string s, double size, Rgba c, Anchor a = Anchor::kStart,
            bool vertical = false);
  /// A line with a filled arrow head of length `head` (px) at `b`.
  void arrow(Px a, Px b, Rgba c, double w = 1.0, double head = 6.0);
};

}  // namespace pushbench::draw
