#include "render/figures/figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "render/gl/raster.h"
#include "render/view/workbench_view.h"

namespace pushbench::render {

using namespace palette;

namespace {

draw::Canvas blank(const FigureStyle& st) {
  draw::Canvas c;
  c.width = st.width_px();
  c.height = st.height_px();
  return c;
}

/// A colour per index, spread round the hue circle (golden angle), darkened for white paper.
draw::Rgba hue(int i, uint8_t alpha = 255) {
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

/// Line colours that stay apart for up to ten series (the golden-angle hues put three of six
/// objects in greens).
draw::Rgba line_colour(int i) {
  static constexpr draw::Rgba kLines[] = {
      {31, 119, 180, 255},  {255, 127, 14, 255}, {44, 160, 44, 255},   {214, 39, 40, 255},
      {148, 103, 189, 255}, {140, 86, 75, 255},  {227, 119, 194, 255}, {127, 127, 127, 255},
      {188, 189, 34, 255},  {23, 190, 207, 255}};
  return kLines[((i % 10) + 10) % 10];
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

/// A "nice" tick step for a range: 1, 2 or 5 x 10^k giving about `n` ticks.
double nice_step(double range, int n) {
  const double raw = range / std::max(1, n);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10.0 * p;
}

}  // namespace

draw::Canvas figure_strategy(const std::vector<PushSample>& samples, const ObjectDef& object,
                             const FigureStyle& st) {
  draw::Canvas c = blank(st);
  const double ui = st.ui();
  const double caption_h = 30.0 * ui, m = 12.0 * ui;
  // The object frame O: outline relative to the marker, and everything the samples reach.
  const Pose2 X_OB = object.X_BO().inverse();
  const Polygon outline = transformed(object.outline, X_OB);
  Vec2 lo{1e9, 1e9}, hi{-1e9, -1e9};
  auto grow = [&](Vec2 p) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
  };
  for (Vec2 p : outline) grow(p);
  for (const PushSample& s : samples) {
    grow(s.p);
    grow(s.p + s.r);
    grow(s.p + s.s);
  }
  lo -= Vec2{0.02, 0.02};
  hi += Vec2{0.02, 0.02};
  const WorldToPx w = WorldToPx::fit(lo, hi, m, m, c.width - 2 * m, c.height - 2 * m - caption_h);
  c.fill(w(outline), kObject);
  c.polyline(w(outline), kInk, 1.5 * ui, true);
  draw_marker(c, w, {object.marker.id, {}, object.marker.size}, ui);
  for (size_t i = 0; i < samples.size(); ++i) {
    const PushSample& s = samples[i];
    const draw::Rgba col = hue(static_cast<int>(i), 200);
    c.arrow(w(s.p), w(s.p + s.r), col, 0.8 * ui, 4.0 * ui);  // robot displacement
    c.arrow(w(s.p), w(s.p + s.s), col, 1.6 * ui, 5.0 * ui);  // object displacement (bold)
    c.disc(w(s.p), 1.4 * ui, col);
  }
  draw_scale_bar(c, w, {m + 4 * ui, c.height - caption_h - 10 * ui}, ui);
  int supplemental = 0;
  for (const PushSample& s : samples) supplemental += s.source == SampleSource::kSupplemental;
  c.text({0.5 * c.width, c.height - 0.35 * caption_h},
         object.name + ": " + std::to_string(samples.size()) + " samples (" +
             std::to_string(supplemental) +
             " supplemental); thin: robot displacement, bold: object displacement",
         13.0 * ui, kInk, draw::Anchor::kMiddle);
  return c;
}

namespace {
/// White (0) to deep blue (`max` and more); an empty bin a pale red.
draw::Rgba count_colour(int n, int max) {
  if (n <= 0) return {250, 215, 210, 255};
  const double t = std::clamp(static_cast<double>(n) / std::max(1, max), 0.0, 1.0);
  return {static_cast<uint8_t>(235 - 205 * t), static_cast<uint8_t>(240 - 170 * t),
          static_cast<uint8_t>(250 - 60 * t), 255};
}
}  // namespace

draw::Canvas figure_coverage(const std::vector<CoveragePanel>& panels, const ObjectDef& object,
                             const FigureStyle& st) {
  draw::Canvas c = blank(st);
  const double ui = st.ui();
  const double m = 10.0 * ui, title_h = 22.0 * ui, caption_h = 26.0 * ui;
  const int n = std::max<int>(1, static_cast<int>(panels.size()));
  const double row_h = (c.height - caption_h) / n;
  const Pose2 X_OB = object.X_BO().inverse();
  const Polygon outline = transformed(object.outline, X_OB);
  for (int i = 0; i < static_cast<int>(panels.size()); ++i) {
    const CoveragePanel& P = panels[i];
    const Coverage& cov = P.coverage;
    const CoverageParams& cp = cov.params;
    const double y0 = i * row_h;
    c.text({m, y0 + title_h - 6.0 * ui}, P.title + " - " + cov.summary(), 11.0 * ui, kInk);
    // Left: the ring round the object. Its inner radius clears every stance.
    double reach = 0.0;
    for (Vec2 q : outline) reach = std::max(reach, norm(q));
    for (Vec2 q : P.stances) reach = std::max(reach, norm(q));
    const double r_in = reach * 1.08, r_out = reach * 1.6;
    const double side = std::min(0.5 * c.width, row_h - title_h) - 2 * m;
    const WorldToPx w =
        WorldToPx::fit({-r_out, -r_out}, {r_out, r_out}, m, y0 + title_h, side, side);
    int max_n = 1;
    for (int k : cov.control) max_n = std::max(max_n, k);
    const double sector = 2.0 * kPi / cp.contact_bins;
    for (int b = 0; b < cp.contact_bins; ++b)
      for (int d = 0; d < cp.direction_bins; ++d) {
        const double a0 = cov.contact_centre(b) - 0.5 * sector, a1 = a0 + sector;
        const double q0 = r_in + (r_out - r_in) * d / cp.direction_bins;
        const double q1 = r_in + (r_out - r_in) * (d + 1) / cp.direction_bins;
        std::vector<Vec2> cell;
        for (int k = 0; k <= 8; ++k) cell.push_back(unit(a0 + (a1 - a0) * k / 8) * q0);
        for (int k = 8; k >= 0; --k) cell.push_back(unit(a0 + (a1 - a0) * k / 8) * q1);
        const int count = cov.control[b * cp.direction_bins + d];
        c.fill(w(cell), count_colour(count, max_n));
        c.polyline(w(cell), {255, 255, 255, 255}, 0.8 * ui, true);
        if (count > 0) {
          const Vec2 mid = unit(0.5 * (a0 + a1)) * (0.5 * (q0 + q1));
          c.text({w(mid).x, w(mid).y + 3.5 * ui}, std::to_string(count), 8.0 * ui,
                 count > 0.6 * max_n ? draw::Rgba{255, 255, 255, 255} : kInk,
                 draw::Anchor::kMiddle);
        }
      }
    c.fill(w(outline), kObject);
    c.polyline(w(outline), kInk, 1.2 * ui, true);
    draw_marker(c, w, {object.marker.id, {}, object.marker.size}, ui);
    for (Vec2 q : P.stances) c.disc(w(q), 1.3 * ui, kRobotTrack.with_alpha(160));
    // Right: stance bin (rows) against the object motion's direction (columns).
    const double gx0 = 0.5 * c.width + 4 * m, gy0 = y0 + title_h + 2 * m;
    const double gw = 0.5 * c.width - 5 * m, gh = row_h - title_h - 6 * m;
    const double cw = gw / cp.motion_bins, ch = gh / cp.contact_bins;
    int max_m = 1;
    for (int k : cov.contact_motion) max_m = std::max(max_m, k);
    for (int b = 0; b < cp.contact_bins; ++b) {
      for (int k = 0; k < cp.motion_bins; ++k) {
        const draw::Px lo{gx0 + k * cw, gy0 + b * ch};
        c.rect(lo, {lo.x + cw - 1.0 * ui, lo.y + ch - 1.0 * ui},
               count_colour(cov.contact_motion[b * cp.motion_bins + k], max_m));
      }
      if (b % 2 == 0)
        c.text({gx0 - 3 * ui, gy0 + (b + 0.5) * ch + 3.5 * ui},
               fmt("%.0f", rad2deg(cov.contact_centre(b))), 8.0 * ui, kInk, draw::Anchor::kEnd);
    }
    for (int k = 0; k < cp.motion_bins; k += 2)
      c.text({gx0 + (k + 0.5) * cw, gy0 + gh + 11.0 * ui},
             fmt("%.0f", rad2deg(wrap_angle(2.0 * kPi * k / cp.motion_bins))), 8.0 * ui, kInk,
             draw::Anchor::kMiddle);
    c.text({gx0 + 0.5 * gw, gy0 + gh + 24.0 * ui}, "object motion direction (deg, O)", 9.0 * ui,
           kInk, draw::Anchor::kMiddle);
    c.text({gx0 - 30.0 * ui, gy0 - 6.0 * ui}, "stance (deg, O)", 9.0 * ui, kInk);
  }
  c.text({0.5 * c.width, c.height - 0.4 * caption_h},
         "ring: stance round the marker x push direction (inner: pushing right of the marker, "
         "outer: left); red: no sample",
         10.0 * ui, kInk, draw::Anchor::kMiddle);
  return c;
}

namespace {
/// A legend centred on the canvas at height `y`: a short line of each colour and its label, one
/// entry every `pitch` px.
void legend_row(draw::Canvas& c, const std::vector<std::pair<draw::Rgba, std::string>>& legend,
                double y, double pitch, double text_size, double ui) {
  double x = 0.5 * c.width - 0.5 * pitch * static_cast<double>(legend.size());
  for (const auto& [col, label] : legend) {
    c.line({x, y}, {x + 24 * ui, y}, col, 3.0 * ui);
    c.text({x + 30 * ui, y + 4.5 * ui}, label, text_size, kInk);
    x += pitch;
  }
}
}  // namespace

draw::Canvas figure_trajectories(const std::vector<TrajectoryPanel>& panels, Vec2 table,
                                 const std::vector<Polygon>& obstacles, double success_radius,
                                 const FigureStyle& st) {
  draw::Canvas c = blank(st);
  const double ui = st.ui();
  const int n = std::max<int>(1, static_cast<int>(panels.size()));
  const int cols = n <= 1 ? 1 : n <= 4 ? 2 : 3;
  const int rows = (n + cols - 1) / cols;
  const double legend_h = 28.0 * ui, title_h = 22.0 * ui, m = 8.0 * ui;
  const double pw = static_cast<double>(c.width) / cols, ph = (c.height - legend_h) / rows;
  const Vec2 h = table * 0.5;
  for (size_t i = 0; i < panels.size(); ++i) {
    const TrajectoryPanel& p = panels[i];
    const double x0 = (i % cols) * pw, y0 = (i / cols) * ph;
    const WorldToPx w =
        WorldToPx::fit(-h, h, x0 + m, y0 + m + title_h, pw - 2 * m, ph - 2 * m - title_h);
    draw_table(c, w, table, obstacles, 0.6 * ui);
    draw_goal(c, w, p.goal, success_radius, -1, ui);
    if (!p.planned_path.empty()) draw_track(c, w, p.planned_path, kPath, 2.0 * ui);
    draw_track(c, w, p.object_track, kObjectTrack, 1.5 * ui);
    draw_track(c, w, p.robot_track, kRobotTrack, 1.0 * ui);
    if (!p.object_track.empty()) c.disc(w(p.object_track.front()), 3.0 * ui, kObjectTrack);
    if (!p.robot_track.empty()) c.disc(w(p.robot_track.front()), 3.0 * ui, kRobotTrack);
    c.text({x0 + 0.5 * pw, y0 + m + 0.8 * title_h}, p.title + (p.success ? "" : " (failed)"),
           12.0 * ui, kInk, draw::Anchor::kMiddle);
  }
  const double ly = c.height - 0.5 * legend_h;
  std::vector<std::pair<draw::Rgba, std::string>> legend = {
      {kRobotTrack, "robot"}, {kObjectTrack, "object"}, {kGoal, "goal"}};
  for (const TrajectoryPanel& p : panels)
    if (!p.planned_path.empty()) {
      legend.push_back({kPath, "planned"});
      break;
    }
  legend_row(c, legend, ly, 100.0 * ui, 13.0 * ui, ui);
  return c;
}

draw::Canvas figure_push_paths(const std::vector<PushPathPanel>& panels, const FigureStyle& st) {
  draw::Canvas c = blank(st);
  const double ui = st.ui();
  const int n = std::max<int>(1, static_cast<int>(panels.size()));
  const int cols = std::max(1, static_cast<int>(std::ceil(std::sqrt(1.6 * n))));
  const int rows = (n + cols - 1) / cols;
  const double legend_h = 28.0 * ui, title_h = 16.0 * ui, m = 6.0 * ui;
  const double pw = static_cast<double>(c.width) / cols, ph = (c.height - legend_h) / rows;
  std::vector<std::pair<draw::Rgba, std::string>> legend;
  for (size_t i = 0; i < panels.size(); ++i) {
    const PushPathPanel& P = panels[i];
    const double x0 = (i % cols) * pw, y0 = (i / cols) * ph;
    // The panel shows everything that moved: the start outline, each run's end outline and
    // its pusher's path with the disk round it.
    Vec2 lo{1e9, 1e9}, hi{-1e9, -1e9};
    const auto grow = [&](Vec2 q, double r) {
      lo = {std::min(lo.x, q.x - r), std::min(lo.y, q.y - r)};
      hi = {std::max(hi.x, q.x + r), std::max(hi.y, q.y + r)};
    };
    for (Vec2 q : P.outline) grow(q, 0.0);
    for (const PushPathTrack& t : P.tracks) {
      if (!t.object_path.empty())
        for (Vec2 q : transformed(P.outline, t.object_path.back())) grow(q, 0.0);
      for (Vec2 q : t.pusher_path) grow(q, P.pusher_radius);
    }
    const Vec2 pad{0.01, 0.01};
    const WorldToPx w = WorldToPx::fit(lo - pad, hi + pad, x0 + m, y0 + m + title_h, pw - 2 * m,
                                       ph - 2 * m - title_h);
    c.fill(w(P.outline), kObject);
    c.polyline(w(P.outline), kInk.with_alpha(120), 0.8 * ui, true);
    const Vec2 centre = centroid(P.outline);
    for (size_t k = 0; k < P.tracks.size(); ++k) {
      const PushPathTrack& t = P.tracks[k];
      const draw::Rgba col = line_colour(t.colour >= 0 ? t.colour : static_cast<int>(k));
      if (std::none_of(legend.begin(), legend.end(),
                       [&](const auto& e) { return e.second == t.label; }))
        legend.push_back({col, t.label});
      if (!t.pusher_path.empty()) {
        draw_track(c, w, t.pusher_path, col.with_alpha(110), 1.0 * ui);
        c.disc(w(t.pusher_path.back()), P.pusher_radius * w.scale, {0, 0, 0, 0},
               col.with_alpha(110), 1.0 * ui);
      }
      if (t.object_path.empty()) continue;
      std::vector<Vec2> track;
      for (const Pose2& X : t.object_path) track.push_back(X.transform(centre));
      c.polyline(w(transformed(P.outline, t.object_path.back())), col, 1.4 * ui, true);
      draw_track(c, w, track, col, 1.8 * ui);
      c.disc(w(track.back()), 2.0 * ui, col);
    }
    c.text({x0 + 0.5 * pw, y0 + m + 0.8 * title_h}, P.title, 10.0 * ui, kInk,
           draw::Anchor::kMiddle);
  }
  const double ly = c.height - 0.5 * legend_h;
  legend_row(c, legend, ly, 150.0 * ui, 12.0 * ui, ui);
  return c;
}

draw::Canvas figure_learning(const std::vector<Series>& series, const FigureStyle& st) {
  return figure_lines(series,
                      {"number of samples", "success rate (%)", 100.0, 20.0, true, -1.0, ""}, st);
}

namespace {
/// Paints `src`'s primitives onto `dst`, shifted by `at` (px).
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
}  // namespace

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
  for (size_t i = 0; i < series.size(); ++i) {
    const Series& se = series[i];
    const draw::Rgba col = line_colour(se.colour >= 0 ? se.colour : static_cast<int>(i));
    std::vector<draw::Px> pts;
    for (auto [x, y] : se.points) pts.push_back({X(x), Y(y)});
    if (pts.size() >= 2) c.polyline(pts, col, 2.0 * ui);
    if (chart.markers)
      for (draw::Px p : pts) c.disc(p, 3.5 * ui, col);
    legend.push_back({col, se.name});
  }
  if (!legend.empty()) draw_legend(c, {static_cast<double>(c.width) - 8 * ui, top}, legend, ui);
  return c;
}

draw::Canvas figure_layout(const SceneDef& scene, const ObjectDef& object, const FigureStyle& st) {
  draw::Canvas c = blank(st);
  const double ui = st.ui(), m = 12.0 * ui;
  const Vec2 h = scene.table_size * 0.5;
  const WorldToPx w = WorldToPx::fit(-h, h, m, m, c.width - 2 * m, c.height - 2 * m);
  draw_table(c, w, scene.table_size, scene.obstacles, ui);
  std::map<std::string, StartPose> starts = scene.starts;
  if (starts.empty()) starts["start"] = scene.start;
  for (const auto& [name, sp] : starts) {
    const Pose2 X_WO = sp.object * object.X_BO();
    draw_object(c, w, transformed(object.outline, sp.object),
                {object.marker.id, X_WO, object.marker.size}, ui);
    const Vec2 to_obj = X_WO.p - sp.robot;
    const double heading =
        std::isnan(sp.robot_heading) ? std::atan2(to_obj.y, to_obj.x) : sp.robot_heading;
    c.disc(w(sp.robot), scene.robot.radius * w.scale, kRobot, kInk, 1.2 * ui);
    c.line(w(Pose2{sp.robot, heading}.transform({0.6 * scene.robot.radius, 0})),
           w(Pose2{sp.robot, heading}.transform({1.1 * scene.robot.radius, 0})), kInk, 2.5 * ui);
    // The letter left of the robot: starts lie near every edge but the left one is far away.
    c.text(w(sp.robot + Vec2{-scene.robot.radius - 0.012, -0.012}), name, 20.0 * ui, kInk,
           draw::Anchor::kEnd);
  }
  draw_goal(c, w, scene.goal, 0.022, scene.goal_marker_id, ui);
  draw_scale_bar(c, w, {w({-h.x, -h.y}).x + 10 * ui, w({-h.x, -h.y}).y - 14 * ui}, ui);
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
