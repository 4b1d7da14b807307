#include "draw/canvas.h"

#include <cmath>

namespace pushbench::draw {

// Out of line: GCC 12 warns falsely (maybe-uninitialized) when variants are built inline.
void Canvas::line(Px a, Px b, Rgba c, double w) { items.push_back(Stroke{{a, b}, c, w, false}); }
void Canvas::polyline(std::vector<Px> pts, Rgba c, double w, bool closed) {
  items.push_back(Stroke{std::move(pts), c, w, closed});
}
void Canvas::fill(std::vector<Px> pts, Rgba c, bool antialias) {
  items.push_back(Fill{std::move(pts), c, antialias});
}
void Canvas::rect(Px min, Px max, Rgba c) { fill({min, {max.x, min.y}, max, {min.x, max.y}}, c); }
void Canvas::disc(Px c, double r, Rgba fill_colour, Rgba stroke, double w) {
  items.push_back(Disc{c, r, fill_colour, stroke, w});
}
void Canvas::text(Px at, std::string s, double size, Rgba c, Anchor a, bool vertical) {
  items.push_back(Text{at, std::move(s), size, c, a, vertical});
}

void Canvas::arrow(Px a, Px b, Rgba c, double w, double head) {
  const double dx = b.x - a.x, dy = b.y - a.y, len = std::hypot(dx, dy);
  if (len < 1e-9) return;
  const double ux = dx / len, uy = dy / len;
  const double h = std::min(head, 0.6 * len), half = 0.45 * h;
  const Px base{b.x - ux * h, b.y - uy * h};
  line(a, base, c, w);
  fill({b, {base.x - uy * half, base.y + ux * half}, {base.x + uy * half, base.y - ux * half}}, c);
}

}  // namespace pushbench::draw
