// Inside the figures module: what every figure shares (a blank canvas of the style's size,
// colours per index, number formats, tick steps, a legend row, pasting one canvas into another).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "render/figures/figures.h"

namespace pushbench::render::figure_detail {

/// A white canvas of the style's size.
draw::Canvas blank(const FigureStyle& st);
/// A colour per index, spread round the hue circle (golden angle), darkened for white paper.
draw::Rgba hue(int i, uint8_t alpha = 255);
/// Line colours that stay apart for up to ten series (the golden-angle hues put three of six
/// objects in greens); series 10-19 take them again dashed, 20-29 dotted, and so on.
draw::Rgba line_colour(int i);
/// The dash length (px at ui 1) of series `i`: 0 (solid) for the first ten.
double line_dash(int i);
/// A polyline drawn in dashes of `dash` px with gaps as long (`dash` 0: solid).
void dashed_polyline(draw::Canvas& c, const std::vector<draw::Px>& pts, draw::Rgba colour,
                     double width, double dash);
/// `v` through the printf format `f`.
std::string fmt(const char* f, double v);
/// A "nice" tick step for a range: 1, 2 or 5 x 10^k giving about `n` ticks.
double nice_step(double range, int n);
/// A legend centred on the canvas at height `y`: a short line of each colour and its label, one
/// entry every `pitch` px.
void legend_row(draw::Canvas& c, const std::vector<std::pair<draw::Rgba, std::string>>& legend,
                double y, double pitch, double text_size, double ui);
/// `n` panels in a grid over the canvas above a legend strip `legend_h` px high, about 1.6 as
/// many columns as rows: panel i's top left corner and the panels' size (px).
struct PanelGrid {
  int cols = 1, rows = 1;
  double pw = 0.0, ph = 0.0;  // px
  draw::Px corner(size_t i) const {
    return {static_cast<double>(i % cols) * pw, static_cast<double>(i / cols) * ph};
  }
};
PanelGrid panel_grid(const draw::Canvas& c, size_t n, double legend_h);
/// Paints `src`'s primitives onto `dst`, shifted by `at` (px).
void place(draw::Canvas& dst, const draw::Canvas& src, draw::Px at);

}  // namespace pushbench::render::figure_detail
