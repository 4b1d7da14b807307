// The path figures: Fig. 8's deliveries on the table, the canonical pushes' paths, a scene's
// layout.
#include <algorithm>
#include <cmath>
#include <map>

#include "render/figures/figure_parts.h"
#include "render/figures/figures.h"
#include "render/view/workbench_view.h"

namespace pushbench::render {

using namespace palette;
using namespace figure_detail;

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
  const double legend_h = 28.0 * ui, title_h = 16.0 * ui, m = 6.0 * ui;
  const PanelGrid grid = panel_grid(c, panels.size(), legend_h);
  const double pw = grid.pw, ph = grid.ph;
  std::vector<std::pair<draw::Rgba, std::string>> legend;
  for (size_t i = 0; i < panels.size(); ++i) {
    const PushPathPanel& P = panels[i];
    const double x0 = grid.corner(i).x, y0 = grid.corner(i).y;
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

draw::Canvas figure_placements(const std::vector<PlacementPanel>& panels, const FigureStyle& st) {
  draw::Canvas c = blank(st);
  const double ui = st.ui();
  const double legend_h = 28.0 * ui, title_h = 16.0 * ui, m = 6.0 * ui;
  const PanelGrid grid = panel_grid(c, panels.size(), legend_h);
  const double pw = grid.pw, ph = grid.ph;
  const draw::Rgba end_colour = line_colour(1);
  for (size_t i = 0; i < panels.size(); ++i) {
    const PlacementPanel& P = panels[i];
    const double x0 = grid.corner(i).x, y0 = grid.corner(i).y;
    const Polygon goal = transformed(P.footprint, P.goal), end = transformed(P.footprint, P.end);
    Vec2 lo{1e9, 1e9}, hi{-1e9, -1e9};
    for (const Polygon* poly : {&goal, &end})
      for (Vec2 q : *poly) {
        lo = {std::min(lo.x, q.x), std::min(lo.y, q.y)};
        hi = {std::max(hi.x, q.x), std::max(hi.y, q.y)};
      }
    const Vec2 pad{0.01, 0.01};
    const WorldToPx w = WorldToPx::fit(lo - pad, hi + pad, x0 + m, y0 + m + title_h, pw - 2 * m,
                                       ph - 2 * m - title_h);
    c.fill(w(goal), kGoal.with_alpha(70));
    c.polyline(w(goal), kGoal, 1.0 * ui, true);
    c.polyline(w(end), end_colour, 1.6 * ui, true);
    // The marker frames' x axes, 2 cm long: the heading each is judged by.
    for (const auto& [X, col] : {std::pair{P.goal, kGoal}, std::pair{P.end, end_colour}}) {
      c.arrow(w(X.p), w(X.transform({0.02, 0.0})), col, 1.2 * ui, 5.0 * ui);
      c.disc(w(X.p), 2.0 * ui, col);
    }
    // Smaller where the panels are narrow, so that titles never run into each other.
    const double size = std::min(10.0 * ui, 1.7 * (pw - m) / std::max<size_t>(1, P.title.size()));
    c.text({x0 + 0.5 * pw, y0 + m + 0.8 * title_h}, P.title, size, kInk, draw::Anchor::kMiddle);
  }
  legend_row(c, {{kGoal, "outline at the goal pose"}, {end_colour, "where it ended"}},
             c.height - 0.5 * legend_h, 200.0 * ui, 12.0 * ui, ui);
  return c;
}

namespace {
// What became of a goal, as a mark and a colour.
constexpr draw::Rgba kFailed{200, 30, 30, 255}, kNoRoom{220, 140, 0, 255},
    kNoWay{120, 40, 170, 255}, kRefused{120, 120, 120, 255};

draw::Rgba goal_colour(LayoutGoal::Kind k) {
  switch (k) {
    case LayoutGoal::Kind::kDelivered:
      return kGoal;
    case LayoutGoal::Kind::kFailed:
      return kFailed;
    case LayoutGoal::Kind::kNoRoom:
      return kNoRoom;
    case LayoutGoal::Kind::kNoWay:
      return kNoWay;
    default:
      return kRefused;
  }
}

/// A goal's mark: delivered a disc, not delivered a cross, refused a hollow square; its heading
/// a short tick.
void draw_layout_goal(draw::Canvas& c, const WorldToPx& w, const LayoutGoal& g, double ui) {
  const draw::Px p = w(g.at);
  const draw::Rgba col = goal_colour(g.kind);
  const double r = 4.0 * ui;
  if (g.kind == LayoutGoal::Kind::kDelivered) {
    c.disc(p, r, col);
  } else if (g.kind == LayoutGoal::Kind::kFailed) {
    c.line({p.x - r, p.y - r}, {p.x + r, p.y + r}, col, 1.8 * ui);
    c.line({p.x - r, p.y + r}, {p.x + r, p.y - r}, col, 1.8 * ui);
  } else {
    c.polyline({{p.x - r, p.y - r}, {p.x + r, p.y - r}, {p.x + r, p.y + r}, {p.x - r, p.y + r}},
               col, 1.4 * ui, true);
  }
  if (g.heading)
    c.line(p, w(g.at + Vec2{std::cos(*g.heading), std::sin(*g.heading)} * 0.04), col, 1.2 * ui);
}
}  // namespace

draw::Canvas figure_layout(const SceneDef& scene, const ObjectDef& object, const FigureStyle& st,
                           const std::vector<LayoutGoal>& goals) {
  draw::Canvas c = blank(st);
  const double ui = st.ui(), m = 12.0 * ui;
  const double legend_h = goals.empty() ? 0.0 : 26.0 * ui;
  const Vec2 h = scene.table_size * 0.5;
  const WorldToPx w = WorldToPx::fit(-h, h, m, m, c.width - 2 * m, c.height - 2 * m - legend_h);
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
  if (goals.empty()) {
    draw_goal(c, w, scene.goal, 0.022, scene.goal_marker_id, ui);
  } else {
    std::map<LayoutGoal::Kind, int> count;
    for (const LayoutGoal& g : goals) {
      draw_layout_goal(c, w, g, ui);
      ++count[g.kind];
    }
    const std::pair<LayoutGoal::Kind, const char*> names[] = {
        {LayoutGoal::Kind::kDelivered, "delivered"},
        {LayoutGoal::Kind::kFailed, "not delivered"},
        {LayoutGoal::Kind::kNoRoom, "refused: no room"},
        {LayoutGoal::Kind::kNoWay, "refused: no way"},
        {LayoutGoal::Kind::kObjectBlocked, "refused: object on an obstacle"},
        {LayoutGoal::Kind::kOffTable, "refused: off the table"}};
    std::vector<std::pair<draw::Rgba, std::string>> legend;
    for (const auto& [kind, name] : names)
      if (count.count(kind))
        legend.push_back(
            {goal_colour(kind), std::string(name) + " " + std::to_string(count[kind])});
    legend_row(c, legend, c.height - 0.5 * legend_h, 150.0 * ui, 12.0 * ui, ui);
  }
  draw_scale_bar(c, w, {w({-h.x, -h.y}).x + 10 * ui, w({-h.x, -h.y}).y - 14 * ui}, ui);
  return c;
}

}  // namespace pushbench::render
