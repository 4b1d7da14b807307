#include "render/view/workbench_view.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "render/gl/raster.h"

namespace pushbench::render {

using namespace palette;

std::vector<draw::Px> WorldToPx::operator()(const std::vector<Vec2>& ps) const {
  std::vector<draw::Px> out;
  out.reserve(ps.size());
  for (Vec2 p : ps) out.push_back((*this)(p));
  return out;
}

WorldToPx WorldToPx::fit(Vec2 lo, Vec2 hi, double x0, double y0, double w, double h) {
  WorldToPx m;
  const double sx = w / std::max(1e-9, hi.x - lo.x), sy = h / std::max(1e-9, hi.y - lo.y);
  m.scale = std::min(sx, sy);
  const Vec2 mid = (lo + hi) * 0.5;
  m.cx = x0 + 0.5 * w - mid.x * m.scale;
  m.cy = y0 + 0.5 * h + mid.y * m.scale;
  return m;
}

void draw_table(draw::Canvas& c, const WorldToPx& m, Vec2 size,
                const std::vector<Polygon>& obstacles, double ui) {
  const Vec2 h = size * 0.5;
  const std::vector<Vec2> corners{{-h.x, -h.y}, {h.x, -h.y}, {h.x, h.y}, {-h.x, h.y}};
  // The software rasterizer pays per covered pixel: when the background is the table's colour
  // already, the table needs no fill of its own.
  if (!(c.background == kTable)) c.fill(m(corners), kTable);
  // A 10 cm grid helps judge distances in frames and videos.
  const draw::Rgba grid{225, 225, 220, 255};
  for (double x = -std::floor(h.x * 10) / 10; x <= h.x + 1e-9; x += 0.1)
    c.line(m({x, -h.y}), m({x, h.y}), grid, ui);
  for (double y = -std::floor(h.y * 10) / 10; y <= h.y + 1e-9; y += 0.1)
    c.line(m({-h.x, y}), m({h.x, y}), grid, ui);
  c.polyline(m(corners), kInk, 2.0 * ui, true);
  for (const Polygon& o : obstacles) {
    c.fill(m(o), kObstacle);
    c.polyline(m(o), kInk, ui, true);
  }
}

void draw_marker(draw::Canvas& c, const WorldToPx& m, const MarkerView& k, double ui) {
  if (k.size <= 0.0) return;
  const double h = 0.5 * k.size;
  std::vector<Vec2> sq;
  for (Vec2 q : {Vec2{-h, -h}, Vec2{h, -h}, Vec2{h, h}, Vec2{-h, h}})
    sq.push_back(k.X_WM.transform(q));
  c.fill(m(sq), kInk);
  std::vector<Vec2> inner;
  for (Vec2 q : {Vec2{-h, -h}, Vec2{h, -h}, Vec2{h, h}, Vec2{-h, h}})
    inner.push_back(k.X_WM.transform(q * 0.62));
  c.fill(m(inner), {255, 255, 255, 255});
  // A notch on the marker's +x edge shows its orientation.
  c.fill(
      m(std::vector<Vec2>{k.X_WM.transform({0.62 * h, -0.2 * h}), k.X_WM.transform({h, -0.2 * h}),
                          k.X_WM.transform({h, 0.2 * h}), k.X_WM.transform({0.62 * h, 0.2 * h})}),
      {255, 255, 255, 255});
  const double size = std::clamp(0.5 * k.size * m.scale, 8.0 * ui, 22.0 * ui);
  const draw::Px at = m(k.X_WM.p);
  c.text({at.x, at.y + 0.35 * size}, std::to_string(k.id), size, kInk, draw::Anchor::kMiddle);
}

void draw_object(draw::Canvas& c, const WorldToPx& m, const Polygon& outline,
                 const MarkerView& marker, double ui) {
  c.fill(m(outline), kObject);
  c.polyline(m(outline), kInk, 1.5 * ui, true);
  draw_marker(c, m, marker, ui);
}

void draw_robot(draw::Canvas& c, const WorldToPx& m, const Pose2& X_WR, double radius,
                const MarkerView& marker, double ui) {
  c.disc(m(X_WR.p), radius * m.scale, kRobot, kInk, 1.5 * ui);
  draw_marker(c, m, marker, ui);
  // Heading tick across the bumper.
  c.line(m(X_WR.transform({0.7 * radius, 0.0})), m(X_WR.transform({1.15 * radius, 0.0})), kInk,
         3.0 * ui);
}

void draw_goal(draw::Canvas& c, const WorldToPx& m, Vec2 goal, double success_radius, int marker_id,
               double ui) {
  if (success_radius > 0.0)
    c.disc(m(goal), success_radius * m.scale, kGoal.with_alpha(40), kGoal, 1.5 * ui);
  const double s = 6.0 * ui;
  const draw::Px g = m(goal);
  c.line({g.x - s, g.y}, {g.x + s, g.y}, kGoal, 2.0 * ui);
  c.line({g.x, g.y - s}, {g.x, g.y + s}, kGoal, 2.0 * ui);
  if (marker_id >= 0)
    c.text({g.x + 1.4 * s, g.y - 1.4 * s}, "goal " + std::to_string(marker_id), 13.0 * ui, kGoal);
}

void draw_track(draw::Canvas& c, const WorldToPx& m, const std::vector<Vec2>& track,
                draw::Rgba colour, double width) {
  if (track.size() < 2) return;
  // Drop points closer than 3 px: long tracks stay cheap (llvmpipe pays per triangle), and
  // tracking jitter does not turn into spikes at the joins of thick lines.
  std::vector<draw::Px> pts{m(track.front())};
  for (size_t i = 1; i < track.size(); ++i) {
    const draw::Px p = m(track[i]);
    if (std::hypot(p.x - pts.back().x, p.y - pts.back().y) >= 3.0 || i + 1 == track.size())
      pts.push_back(p);
  }
  if (pts.size() >= 2) c.polyline(std::move(pts), colour, width);
}

void draw_dashed_circle(draw::Canvas& c, const WorldToPx& m, Vec2 centre, double radius,
                        draw::Rgba colour, double width) {
  const int dashes = std::max(12, static_cast<int>(radius * m.scale / 4.0));
  for (int i = 0; i < dashes; ++i) {
    const double a0 = 2.0 * kPi * i / dashes, a1 = a0 + kPi / dashes;
    std::vector<Vec2> arc;
    for (int k = 0; k <= 4; ++k) arc.push_back(centre + unit(a0 + (a1 - a0) * k / 4.0) * radius);
    c.polyline(m(arc), colour, width);
  }
}

void draw_scale_bar(draw::Canvas& c, const WorldToPx& m, draw::Px at, double ui) {
  // The largest of 1, 2, 5, 10, 20, 50 cm that fits in about 150 px.
  double len = 0.01;
  for (double l : {0.01, 0.02, 0.05, 0.1, 0.2, 0.5})
    if (l * m.scale <= 150.0 * ui) len = l;
  const double px = len * m.scale;
  c.rect({at.x, at.y - 3.0 * ui}, {at.x + px, at.y + 3.0 * ui}, kInk);
  char label[32];
  std::snprintf(label, sizeof label, "%g cm", len * 100.0);
  c.text({at.x + px + 6.0 * ui, at.y + 5.0 * ui}, label, 14.0 * ui, kInk);
}

void draw_legend(draw::Canvas& c, draw::Px top_right,
                 const std::vector<std::pair<draw::Rgba, std::string>>& entries, double ui,
                 const std::vector<double>& dashes) {
  const double size = 14.0 * ui, row = 20.0 * ui, pad = 8.0 * ui, swatch = 22.0 * ui;
  double w = 0.0;
  for (const auto& e : entries) w = std::max(w, text_width(e.second, size));
  const double bw = pad * 3 + swatch + w, bh = pad * 2 + row * entries.size();
  const draw::Px lo{top_right.x - bw, top_right.y};
  c.rect(lo, {top_right.x, top_right.y + bh}, {255, 255, 255, 225});
  c.polyline({lo, {top_right.x, lo.y}, {top_right.x, lo.y + bh}, {lo.x, lo.y + bh}},
             {160, 160, 160, 255}, ui, true);
  for (size_t i = 0; i < entries.size(); ++i) {
    const double y = lo.y + pad + row * (i + 0.5);
    const double dash = i < dashes.size() ? dashes[i] : 0.0;
    if (dash <= 0.0) {
      c.line({lo.x + pad, y}, {lo.x + pad + swatch, y}, entries[i].first, 3.0 * ui);
    } else {
      // Dashes across the swatch: two and a bit at the shortest.
      for (double x = 0.0; x < swatch; x += 2.0 * std::min(dash, swatch / 5.0))
        c.line({lo.x + pad + x, y},
               {lo.x + pad + std::min(swatch, x + std::min(dash, swatch / 5.0)), y},
               entries[i].first, 3.0 * ui);
    }
    c.text({lo.x + 2 * pad + swatch, y + 0.35 * size}, entries[i].second, size, kInk);
  }
}

namespace {
// The view's legend: rows of entries under the table, never over it.
constexpr double kLegendRows = 2;       // rows kept free under the table
constexpr double kLegendRow = 20.0;     // px per row (at ui 1)
constexpr double kLegendText = 14.0;    // px
constexpr double kLegendSwatch = 22.0;  // px
constexpr double kLegendGap = 18.0;     // px between entries

double legend_height(const ViewStyle& st) {
  return st.legend ? (kLegendRows * kLegendRow + 4.0) * st.ui : 0.0;
}
}  // namespace

WorldToPx workbench_transform(Vec2 table_size, const ViewStyle& st) {
  const double status_h = st.status ? 30.0 * st.ui : 0.0;
  const double margin = 16.0 * st.ui;
  const Vec2 h = table_size * 0.5;
  return WorldToPx::fit(-h, h, margin, margin, st.width - st.panel_width - 2 * margin,
                        st.height - 2 * margin - status_h - legend_height(st));
}

namespace {

/// Grey bands round the table (cheaper than a full-frame fill under it).
void draw_surround(draw::Canvas& c, const WorldToPx& m, Vec2 half, const ViewStyle& st) {
  const draw::Rgba surround{214, 216, 220, 255};
  const draw::Px lo = m({-half.x, half.y}), hi = m({half.x, -half.y});
  const double W = st.width, H = st.height;
  c.rect({0, 0}, {W, lo.y}, surround);
  c.rect({0, hi.y}, {W, H}, surround);
  c.rect({0, lo.y}, {lo.x, hi.y}, surround);
  c.rect({hi.x, lo.y}, {W, hi.y}, surround);
}

/// Strategy samples, faint, in the object's current frame: where pushes were learned.
void draw_samples(draw::Canvas& c, const WorldToPx& m, const SceneView& v, double ui) {
  const Pose2& X = v.object_marker.X_WM;
  for (const SampleView& sv : v.samples) {
    c.line(m(X.transform(sv.p)), m(X.transform(sv.p_plus_r)), kPush.with_alpha(70), ui);
    c.line(m(X.transform(sv.p)), m(X.transform(sv.p_plus_s)), kObjectTrack.with_alpha(90), ui);
  }
}

/// The samples the regression chose for this push, strong, sized by their weights: why the robot
/// pushes where it does.
void draw_chosen(draw::Canvas& c, const WorldToPx& m, const SceneView& v, double ui) {
  const Pose2& X = v.object_marker.X_WM;
  for (const ChosenSample& cs : v.chosen) {
    const double w = std::clamp(cs.weight, 0.0, 1.0);
    const draw::Px p = m(X.transform(cs.sample.p));
    c.arrow(p, m(X.transform(cs.sample.p_plus_r)), kChosen, (1.5 + 3.0 * w) * ui, 8.0 * ui);
    c.line(p, m(X.transform(cs.sample.p_plus_s)), kObjectTrack, (1.0 + 2.0 * w) * ui);
    c.disc(p, (3.0 + 6.0 * w) * ui, kChosen.with_alpha(150), kChosen, ui);
  }
}

/// The legend of what the frame shows, in rows under the table (clear of the table, the panels
/// and the status line), entries wrapping at the table's right edge.
void draw_view_legend(draw::Canvas& c, const WorldToPx& m, Vec2 half, const SceneView& v,
                      const ViewStyle& st) {
  const double ui = st.ui;
  const JobActivity& n = v.activity;
  std::vector<std::pair<draw::Rgba, std::string>> e{{kRobotTrack, "robot path"},
                                                    {kObjectTrack, "object path"}};
  if (n.has_goal)
    e.push_back({kGoal, n.goal_heading ? "goal, success radius, heading" : "goal, success radius"});
  if (n.has_push) e.push_back({kPush, "push"});
  if (n.has_circle) e.push_back({kCircle, "bound-all circle"});
  if (!n.path.empty()) e.push_back({kPath, "planned path"});
  if (!v.samples.empty()) e.push_back({kPush.with_alpha(120), "samples (robot, object)"});
  if (!v.chosen.empty()) e.push_back({kChosen, "chosen samples (by weight)"});
  const draw::Px bl = m({-half.x, -half.y}), br = m({half.x, -half.y});
  const double size = kLegendText * ui, row = kLegendRow * ui, swatch = kLegendSwatch * ui;
  double x = bl.x, y = bl.y + 4.0 * ui + 0.5 * row;  // px, the next entry's left and middle
  int rows = 1;
  for (const auto& [colour, label] : e) {
    const double w = swatch + 6.0 * ui + text_width(label, size);
    if (x > bl.x && x + w > br.x) {
      if (rows == static_cast<int>(kLegendRows)) break;  // no room left: the rest is not drawn
      x = bl.x, y += row, ++rows;
    }
    c.line({x, y}, {x + swatch, y}, colour, 3.0 * ui);
    c.text({x + swatch + 6.0 * ui, y + 0.35 * size}, label, size, kInk);
    x += w + kLegendGap * ui;
  }
}

/// The status line under the table: time, job and phase, object, counts.
void draw_status(draw::Canvas& c, const SceneView& v, const ViewStyle& st) {
  const JobActivity& n = v.activity;
  const double status_h = 30.0 * st.ui, margin = 16.0 * st.ui;
  char line[256];
  std::snprintf(line, sizeof line,
                "t %.1f s   %s%s%s   object %s   samples %d   pushes %d   re-positionings %d",
                v.time, n.job.empty() ? "idle" : n.job.c_str(), n.phase.empty() ? "" : " / ",
                n.phase.c_str(), v.object_name.c_str(), n.samples, n.pushes, n.repositions);
  c.rect({0, st.height - status_h}, {double(st.width - st.panel_width), double(st.height)},
         {40, 44, 52, 255});
  c.text({margin, st.height - 0.3 * status_h}, line, 16.0 * st.ui, {235, 235, 235, 255});
}

}  // namespace

draw::Canvas draw_workbench(const SceneView& v, const ViewStyle& st) {
  draw::Canvas c;
  c.width = st.width;
  c.height = st.height;
  c.background = kTable;
  const double ui = st.ui;
  const Vec2 h = v.table_size * 0.5;
  const WorldToPx m = workbench_transform(v.table_size, st);
  draw_surround(c, m, h, st);
  draw_table(c, m, v.table_size, v.obstacles, ui);

  const JobActivity& n = v.activity;
  if (!n.path.empty()) c.polyline(m(n.path), kPath, 2.0 * ui);
  draw_track(c, m, v.object_track, kObjectTrack, 2.0 * ui);
  draw_track(c, m, v.robot_track, kRobotTrack, 2.0 * ui);
  if (n.has_goal) {
    draw_goal(c, m, n.goal, n.success_radius, v.goal_marker_id, ui);
    // Goal direction: from the object's marker to the goal.
    c.arrow(m(v.object_marker.X_WM.p), m(n.goal), kGoal.with_alpha(150), 1.5 * ui, 10.0 * ui);
  }
  // A goal pose: the object's ghost where it is to lie, under everything that moves.
  if (!v.goal_outline.empty()) {
    c.fill(m(v.goal_outline), kGoal.with_alpha(45));
    c.polyline(m(v.goal_outline), kGoal.with_alpha(170), 1.5 * ui, true);
  }
  draw_samples(c, m, v, ui);
  if (n.has_circle) draw_dashed_circle(c, m, n.circle_centre, n.circle_radius, kCircle, 2.0 * ui);
  draw_object(c, m, v.object_outline, v.object_marker, ui);
  draw_robot(c, m, v.X_WR, v.robot_radius, v.robot_marker, ui);
  draw_chosen(c, m, v, ui);  // on top of the robot: they start where it stands
  if (n.has_push) c.arrow(m(n.push_from), m(n.push_to), kPush, 2.5 * ui, 10.0 * ui);
  // The goal's heading, on top of the object that ends over it: the direction the marker's
  // x axis must point at the end.
  if (n.has_goal && n.goal_heading) {
    const Vec2 tip = n.goal + Vec2{std::cos(*n.goal_heading), std::sin(*n.goal_heading)} * 0.08;
    c.arrow(m(n.goal), m(tip), kGoal, 3.0 * ui, 14.0 * ui);
  }
  if (st.scale_bar)
    draw_scale_bar(c, m, {m({-h.x, -h.y}).x + 12.0 * ui, m({-h.x, -h.y}).y - 16.0 * ui}, ui);
  if (st.legend) draw_view_legend(c, m, h, v, st);
  if (st.status) draw_status(c, v, st);
  return c;
}

}  // namespace pushbench::render
