#include "render/figures/figure_parts.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <type_traits>
#include <variant>

#include "render/view/workbench_view.h"

namespace pushbench::render::figure_detail {

using namespace palette;

draw::Canvas blank(const FigureStyle& st) {
  draw::Canvas c;
  c.width = st.width_px();
  c.height = st.height_px();
  return c;
}

draw::Rgba hue(int i, uint8_t alpha) {
  const double h = std::fmod(i * 137.508, 360.0) / 60.0;
  const double x = 1.0 - std::abs(std::fmod(h, 2.0) - 1.0);
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(h)) {
    case 0:
      r = 1, g = x;
      break;
    case 1:
      r = x, g = 1;
      break;
    case 2:
      g = 1, b = x;
      break;
    case 3:
      g = x, b = 1;
      break;
    case 4:
      r = x, b = 1;
      break;
    default:
      r = 1, b = x;
  }
  auto ch = [](double v) { return static_cast<uint8_t>(40 + 170 * v); };
  return {ch(r), ch(g), ch(b), alpha};
}

draw::Rgba line_colour(int i) {
  static constexpr draw::Rgba kLines[] = {
      {31, 119, 180, 255},  {255, 127, 14, 255}, {44, 160, 44, 255},   {214, 39, 40, 255},
      {148, 103, 189, 255}, {140, 86, 75, 255},  {227, 119, 194, 255}, {127, 127, 127, 255},
      {188, 189, 34, 255},  {23, 190, 207, 255}};
  return kLines[((i % 10) + 10) % 10];
}

double line_dash(int i) {
  const int round = std::max(0, i) / 10;
  return round == 0 ? 0.0 : 14.0 / round;
}

void dashed_polyline(draw::Canvas& c, const std::vector<draw::Px>& pts, draw::Rgba colour,
                     double width, double dash) {
  if (pts.size() < 2) return;
  if (dash <= 0.0) {
    c.polyline(pts, colour, width);
    return;
  }
  // Walk the line, drawing the first `dash` px of every 2 * dash.
  double at = 0.0;  // px along the line, from its start
  for (size_t k = 1; k < pts.size(); ++k) {
    const draw::Px a = pts[k - 1], b = pts[k];
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    double u = 0.0;  // px along this segment
    while (u < len) {
      const double phase = std::fmod(at + u, 2.0 * dash);
      const double step = std::min(len - u, phase < dash ? dash - phase : 2.0 * dash - phase);
      if (phase < dash) {
        const double t0 = u / len, t1 = (u + step) / len;
        c.line({a.x + (b.x - a.x) * t0, a.y + (b.y - a.y) * t0},
               {a.x + (b.x - a.x) * t1, a.y + (b.y - a.y) * t1}, colour, width);
      }
      u += step;
    }
    at += len;
  }
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

double nice_step(double range, int n) {
  const double raw = range / std::max(1, n);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10.0 * p;
}

void legend_row(draw::Canvas& c, const std::vector<std::pair<draw::Rgba, std::string>>& legend,
                double y, double pitch, double text_size, double ui) {
  double x = 0.5 * c.width - 0.5 * pitch * static_cast<double>(legend.size());
  for (const auto& [col, label] : legend) {
    c.line({x, y}, {x + 24 * ui, y}, col, 3.0 * ui);
    c.text({x + 30 * ui, y + 4.5 * ui}, label, text_size, kInk);
    x += pitch;
  }
}

PanelGrid panel_grid(const draw::Canvas& c, size_t n, double legend_h) {
  PanelGrid g;
  const int count = std::max<int>(1, static_cast<int>(n));
  g.cols = std::max(1, static_cast<int>(std::ceil(std::sqrt(1.6 * count))));
  g.rows = (count + g.cols - 1) / g.cols;
  g.pw = static_cast<double>(c.width) / g.cols;
  g.ph = (c.height - legend_h) / g.rows;
  return g;
}

void place(draw::Canvas& dst, const draw::Canvas& src, draw::Px at) {
  auto shift = [&](draw::Px p) { return draw::Px{p.x + at.x, p.y + at.y}; };
  for (draw::Primitive item : src.items) {
    std::visit(
        [&](auto& x) {
          using T = std::decay_t<decltype(x)>;
          if constexpr (std::is_same_v<T, draw::Stroke> || std::is_same_v<T, draw::Fill>) {
            for (draw::Px& p : x.points) p = shift(p);
          } else if constexpr (std::is_same_v<T, draw::Disc>) {
            x.centre = shift(x.centre);
          } else {
            x.at = shift(x.at);
          }
        },
        item);
    dst.items.push_back(std::move(item));
  }
}

}  // namespace pushbench::render::figure_detail
