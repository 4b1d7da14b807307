#include "draw/hard_raster.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "draw/image.h"

namespace pushbench::draw {

namespace {

struct Crossing {
  double x;  // px
  int dir;   // +1 edge going down the image, -1 up
};

/// Fills the pixels whose centres lie inside `pts` (nonzero winding).
void fill_polygon(const std::vector<Px>& pts, uint8_t value, int width, int height, uint8_t* out,
                  std::vector<Crossing>& xs) {
  const size_t n = pts.size();
  if (n < 3) return;
  double y_min = pts[0].y, y_max = pts[0].y;
  for (const Px& p : pts) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return;  // a point the camera cannot see
    y_min = std::min(y_min, p.y), y_max = std::max(y_max, p.y);
  }
  // Rows whose centre y + 0.5 lies in [y_min, y_max) (clamped first: the cast must not overflow).
  const int r0 = static_cast<int>(std::ceil(std::clamp(y_min - 0.5, 0.0, double(height))));
  const int r1 = static_cast<int>(std::ceil(std::clamp(y_max - 0.5, 0.0, double(height)))) - 1;
  for (int r = r0; r <= r1; ++r) {
    const double yc = r + 0.5;
    xs.clear();
    for (size_t i = 0; i < n; ++i) {
      const Px& a = pts[i];
      const Px& b = pts[(i + 1) % n];
      if ((a.y <= yc) == (b.y <= yc)) continue;
      xs.push_back({a.x + (yc - a.y) * (b.x - a.x) / (b.y - a.y), b.y > a.y ? 1 : -1});
    }
    std::sort(xs.begin(), xs.end(), [](const Crossing& p, const Crossing& q) { return p.x < q.x; });
    int winding = 0;
    uint8_t* row = out + static_cast<size_t>(r) * width;
    for (size_t k = 0; k + 1 < xs.size(); ++k) {
      winding += xs[k].dir;
      if (winding == 0) continue;
      // Pixels whose centre x + 0.5 lies in [xs[k], xs[k + 1]).
      const int c0 = static_cast<int>(std::ceil(std::clamp(xs[k].x - 0.5, 0.0, double(width))));
      const int c1 = static_cast<int>(std::ceil(std::clamp(xs[k + 1].x - 0.5, 0.0, double(width))));
      if (c1 > c0) std::memset(row + c0, value, static_cast<size_t>(c1 - c0));
    }
  }
}

}  // namespace

void draw_hard(const Canvas& c, std::vector<uint8_t>& grey) {
  if (c.width <= 0 || c.height <= 0)
    throw RenderError("canvas " + std::to_string(c.width) + "x" + std::to_string(c.height) +
                      " px: nothing to draw");
  grey.assign(static_cast<size_t>(c.width) * c.height, c.background.r);
  std::vector<Crossing> xs;
  for (const Primitive& p : c.items) {
    const Fill* f = std::get_if<Fill>(&p);
    if (!f || f->antialias || f->colour.a != 255)
      throw RenderError("the CPU filler draws only hard-edged opaque fills");
    fill_polygon(f->points, f->colour.r, c.width, c.height, grey.data(), xs);
  }
}

}  // namespace pushbench::draw
