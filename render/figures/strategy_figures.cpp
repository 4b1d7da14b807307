// The strategy figures: Fig. 7's samples in the object's frame, and the coverage rings.
#include <algorithm>
#include <cmath>

#include "render/figures/figure_parts.h"
#include "render/figures/figures.h"
#include "render/view/workbench_view.h"

namespace pushbench::render {

using namespace palette;
using namespace figure_detail;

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

}  // namespace pushbench::render
