#include "draw/hard_raster.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "draw/image.h"

namespace pushbench::draw {

namespace {

struct Crossing {
  int row;   // px
  double x;  // px
  int dir;   // +1 edge going down the image, -1 up
};

/// Fills the pixels whose centres lie inside `pts` (nonzero winding). Each edge adds its
/// crossings with the rows it spans, so a polygon of many edges costs its edges plus its
/// crossings, not its edges times its rows.
void fill_polygon(const std::vector<Px>& pts, uint8_t value, int width, int height, uint8_t* out,
                  std::vector<Crossing>& xs) {
  const size_t n = pts.size();
  if (n < 3) return;
  for (const Px& p : pts)
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return;  // a point the camera cannot see
  xs.clear();
  for (size_t i = 0; i < n; ++i) {
    const Px& a = pts[i];
    const Px& b = pts[(i + 1) % n];
    if (a.y == b.y) continue;
    // Rows whose centre y + 0.5 lies in [min, max) of the edge (clamped first: the cast must
    // not overflow).
    const double lo = std::min(a.y, b.y), hi = std::max(a.y, b.y);
    const int r0 = static_cast<int>(std::ceil(std::clamp(lo - 0.5, 0.0, double(height))));
    const int r1 = static_cast<int>(std::ceil(std::clamp(hi - 0.5, 0.0, double(height))));
    const int dir = b.y > a.y ? 1 : -1;
    for (int r = r0; r < r1; ++r)
      xs.push_back({r, a.x + (r + 0.5 - a.y) * (b.x - a.x) / (b.y - a.y), dir});
  }
  std::sort(xs.begin(), xs.end(), [](const Crossing& p, const Crossing& q) {
    return p.row != q.row ? p.row < q.row : p.x < q.x;
  });
  int winding = 0;
  for (size_t k = 0; k + 1 < xs.size(); ++k) {
    winding += xs[k].dir;
    if (xs[k + 1].row != xs[k].row) {
      winding = 0;  // a row's crossings sum to zero; the next row starts afresh
      continue;
    }
    if (winding == 0) continue;
    // Pixels whose centre x + 0.5 lies in [xs[k], xs[k + 1]).
    uint8_t* row = out + static_cast<size_t>(xs[k].row) * width;
    const int c0 = static_cast<int>(std::ceil(std::clamp(xs[k].x - 0.5, 0.0, double(width))));
    const int c1 = static_cast<int>(std::ceil(std::clamp(xs[k + 1].x - 0.5, 0.0, double(width))));
    if (c1 > c0) std::memset(row + c0, value, static_cast<size_t>(c1 - c0));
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
