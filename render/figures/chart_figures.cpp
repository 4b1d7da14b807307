// The charts: Fig. 9's success against samples (alone, or random beside active), other line
// charts, and a results table as Fig. 11 prints it.
#include <algorithm>
#include <cmath>

#include "render/figures/figure_parts.h"
#include "render/figures/figures.h"
#include "render/gl/raster.h"
#include "render/view/workbench_view.h"

namespace pushbench::render {

using namespace palette;
using namespace figure_detail;

draw::Canvas figure_learning(const std::vector<Series>& series, const FigureStyle& st) {
  return figure_lines(series,
                      {"number of samples", "success rate (%)", 100.0, 20.0, true, -1.0, ""}, st);
}

draw::Canvas figure_learning_pair(const std::vector<Series>& random,
                                  const std::vector<Series>& active, const FigureStyle& st) {
  draw::Canvas c = blank(st);
  const double ui = st.ui(), title_h = 24.0 * ui;
  FigureStyle half = st;
  half.width_in = 0.5 * st.width_in;
  half.height_in = st.height_in - title_h / st.dpi;
  const LineChart chart{"number of samples", "success rate (%)", 100.0, 20.0, true, -1.0, ""};
  place(c, figure_lines(random, chart, half), {0.0, title_h});
  place(c, figure_lines(active, chart, half), {0.5 * c.width, title_h});
  c.text({0.25 * c.width, 17.0 * ui}, "random collection (the paper's)", 14.0 * ui, kInk,
         draw::Anchor::kMiddle);
  c.text({0.75 * c.width, 17.0 * ui}, "active collection (collect --active)", 14.0 * ui, kInk,
         draw::Anchor::kMiddle);
  return c;
}

draw::Canvas figure_lines(const std::vector<Series>& series, const LineChart& chart,
                          const FigureStyle& st) {
  draw::Canvas c = blank(st);
  const double ui = st.ui();
  const double left = 70.0 * ui, right = 170.0 * ui, top = 20.0 * ui, bottom = 60.0 * ui;
  const double W = c.width - left - right, H = c.height - top - bottom;
  double xmax = 1.0;
  for (const Series& s : series)
    for (auto [x, y] : s.points) xmax = std::max(xmax, x);
  const double xstep = nice_step(xmax, 6);
  xmax = std::ceil(xmax / xstep) * xstep;
  auto X = [&](double x) { return left + W * x / xmax; };
  auto Y = [&](double y) { return top + H * (1.0 - std::min(y, chart.y_max) / chart.y_max); };
  const draw::Rgba grid{225, 225, 225, 255};
  for (double y = 0; y <= chart.y_max + 1e-9; y += chart.y_step) {
    c.line({left, Y(y)}, {left + W, Y(y)}, grid, ui);
    c.text({left - 8 * ui, Y(y) + 4.5 * ui}, fmt("%.0f", y), 12.0 * ui, kInk, draw::Anchor::kEnd);
  }
  for (double x = 0; x <= xmax + 1e-9; x += xstep) {
    c.line({X(x), top + H}, {X(x), top + H + 5 * ui}, kInk, ui);
    c.text({X(x), top + H + 20 * ui}, fmt("%.0f", x), 12.0 * ui, kInk, draw::Anchor::kMiddle);
  }
  c.polyline({{left, top}, {left, top + H}, {left + W, top + H}}, kInk, 1.2 * ui);
  c.text({left + 0.5 * W, c.height - 14 * ui}, chart.x_label, 14.0 * ui, kInk,
         draw::Anchor::kMiddle);
  c.text({20 * ui, top + 0.5 * H}, chart.y_label, 14.0 * ui, kInk, draw::Anchor::kMiddle, true);
  if (chart.threshold >= 0.0) {
    // Dashes of 8 px: the line is a bound, not data.
    const double y = Y(chart.threshold), dash = 8.0 * ui;
    for (double x = left; x < left + W; x += 2 * dash)
      c.line({x, y}, {std::min(x + dash, left + W), y}, kInk, 1.2 * ui);
    c.text({left + W - 4 * ui, y - 6 * ui}, chart.threshold_label, 12.0 * ui, kInk,
           draw::Anchor::kEnd);
  }
  std::vector<std::pair<draw::Rgba, std::string>> legend;
  std::vector<double> dashes;
  for (size_t i = 0; i < series.size(); ++i) {
    const Series& se = series[i];
    const int index = se.colour >= 0 ? se.colour : static_cast<int>(i);
    const draw::Rgba col = line_colour(index);
    std::vector<draw::Px> pts;
    for (auto [x, y] : se.points) pts.push_back({X(x), Y(y)});
    dashed_polyline(c, pts, col, 2.0 * ui, line_dash(index) * ui);
    if (chart.markers)
      for (draw::Px p : pts) c.disc(p, 3.5 * ui, col);
    legend.push_back({col, se.name});
    dashes.push_back(line_dash(index) * ui);
  }
  if (!legend.empty())
    draw_legend(c, {static_cast<double>(c.width) - 8 * ui, top}, legend, ui, dashes);
  return c;
}

draw::Canvas figure_table(const std::vector<std::string>& header,
                          const std::vector<std::vector<std::string>>& rows,
                          const std::string& caption, const FigureStyle& st) {
  draw::Canvas c = blank(st);
  const double ui = st.ui(), size = 12.0 * ui, m = 10.0 * ui,
               caption_h = caption.empty() ? 0.0 : 28.0 * ui;
  const size_t ncol = header.size();
  if (ncol == 0) return c;
  std::vector<double> colw(ncol, 0.0);
  auto lines_of = [](const std::string& cell) {
    std::vector<std::string> out;
    size_t a = 0;
    for (size_t b; (b = cell.find('\n', a)) != std::string::npos; a = b + 1)
      out.push_back(cell.substr(a, b - a));
    out.push_back(cell.substr(a));
    return out;
  };
  size_t header_lines = 1;
  for (const auto& h : header) header_lines = std::max(header_lines, lines_of(h).size());
  auto measure = [&](const std::vector<std::string>& r) {
    for (size_t i = 0; i < ncol && i < r.size(); ++i)
      for (const std::string& l : lines_of(r[i]))
        colw[i] = std::max(colw[i], text_width(l, size) + 2 * m);
  };
  measure(header);
  for (const auto& r : rows) measure(r);
  double total = 0.0;
  for (double w : colw) total += w;
  const double scale = std::min(1.0, (c.width - 2 * m) / total);  // squeeze a wide table
  for (double& w : colw) w *= scale;
  total *= scale;
  const double row_h =
      std::min(28.0 * ui, (c.height - caption_h - 2 * m) / (rows.size() + header_lines));
  const double head_h = row_h * header_lines;
  const double x0 = 0.5 * (c.width - total), y0 = m;
  auto draw_row = [&](const std::vector<std::string>& r, double y, bool head) {
    const double h = head ? head_h : row_h;
    double x = x0;
    for (size_t i = 0; i < ncol; ++i) {
      const std::string cell = i < r.size() ? r[i] : "";
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      if (!head && i > 0 && end && end != cell.c_str() && *end == '\0') {
        const double t = std::clamp(v / 100.0, 0.0, 1.0);  // red (0 %) to green (100 %)
        c.rect({x, y}, {x + colw[i], y + row_h},
               {static_cast<uint8_t>(250 - 90 * t), static_cast<uint8_t>(170 + 70 * t),
                static_cast<uint8_t>(160 + 10 * t), 255});
      }
      if (head) c.rect({x, y}, {x + colw[i], y + h}, {230, 232, 238, 255});
      const std::vector<std::string> lines = lines_of(cell);
      for (size_t k = 0; k < lines.size(); ++k)
        c.text({x + 0.5 * colw[i],
                y + 0.5 * h + (k - 0.5 * (lines.size() - 1.0)) * row_h * 0.8 + 0.35 * size},
               lines[k], size, kInk, draw::Anchor::kMiddle);
      x += colw[i];
    }
  };
  draw_row(header, y0, true);
  for (size_t r = 0; r < rows.size(); ++r) draw_row(rows[r], y0 + head_h + row_h * r, false);
  // Grid lines over the cells.
  const double y1 = y0 + head_h + row_h * rows.size();
  c.line({x0, y0}, {x0 + total, y0}, {120, 120, 120, 255}, ui);
  for (size_t r = 0; r <= rows.size(); ++r)
    c.line({x0, y0 + head_h + row_h * r}, {x0 + total, y0 + head_h + row_h * r},
           {120, 120, 120, 255}, ui);
  double x = x0;
  for (size_t i = 0; i <= ncol; ++i) {
    c.line({x, y0}, {x, y1}, {120, 120, 120, 255}, ui);
    if (i < ncol) x += colw[i];
  }
  if (!caption.empty())
    c.text({0.5 * c.width, y1 + 0.75 * caption_h}, caption, 12.0 * ui, kInk, draw::Anchor::kMiddle);
  return c;
}

}  // namespace pushbench::render
