// The generated layouts built to be hard (random_scene.h): ways that snake between walls from
// alternating edges, goals deep in pockets that open away from the starts, goals beside walls
// and in corners, dead ends on the straight way.
#include <algorithm>
#include <cmath>

#include "engine/scene/layout_drawer.h"
#include "engine/scene/random_scene.h"

namespace pushbench {

namespace {
using namespace layout;

constexpr double kSnakeGapMin = 0.45, kSnakeGapMax = 0.60;      // m, each wall's gap
constexpr double kSnakeApartMin = 0.50, kSnakeApartMax = 0.65;  // m between walls
constexpr double kPastStarts = 0.80;  // m from the left edge: past the starts' strip
constexpr double kWayRoom = 0.45;     // m left beside a structure for the way round it
constexpr double kBesideMin = 0.12, kBesideMax = 0.20;  // m from a face to the goal

/// Two to four walls from alternating edges (two on the paper's table), the goal in the last strip
/// on the side of the last wall's root, so that the way turns back after every gap.
std::string snake(Drawer& d, const Table& t, SceneDef& s) {
  // As many walls as fit kSnakeApartMin apart between the starts' strip and room for the goal
  // beyond the last (at most four), spread over that span up to kSnakeApartMax apart.
  const double lo = t.left() + kPastStarts - 0.02, hi = t.right() - kWayRoom;
  const int n = std::min(4, 1 + static_cast<int>(std::floor((hi - lo) / kSnakeApartMin)));
  if (n < 2) return "";
  const double apart = std::min(kSnakeApartMax, (hi - lo) / (n - 1));
  const double first = lo + d.uniform(0.0, (hi - lo) - apart * (n - 1));
  std::vector<double> xs;
  for (int i = 0; i < n; ++i) xs.push_back(first + i * apart + d.uniform(-0.02, 0.02));
  const bool first_bottom = d.pick(2) == 0;
  std::string what = "walls from alternating edges at x";
  bool bottom = first_bottom;
  for (size_t i = 0; i < xs.size(); ++i, bottom = !bottom) {
    const double gap = d.uniform(kSnakeGapMin, kSnakeGapMax);
    const double y0 = bottom ? t.bottom() + 0.5 * kWall : t.top() - 0.5 * kWall;
    const double y1 = bottom ? t.top() - gap : t.bottom() + gap;
    s.obstacles.push_back(wall({xs[i], y0}, {xs[i], y1}));
    what += Drawer::fmt("%s %.2f (from the %s, its gap %.2f m)", i ? "," : "", xs[i],
                        bottom ? "bottom" : "top", gap);
  }
  const bool last_bottom = !bottom;  // the loop turned it once more
  const double gx = 0.5 * (xs.back() + t.right()) + d.uniform(-0.03, 0.03);
  const double gy =
      last_bottom ? t.bottom() + d.uniform(0.22, 0.32) : t.top() - d.uniform(0.22, 0.32);
  s.goal = {gx, gy};
  return what + Drawer::fmt("; the goal by the last wall's %s end", last_bottom ? "bottom" : "top");
}

/// A U round the goal whose opening faces away from the starts: towards the right edge (two
/// draws in three) or to a side; the goal deep inside, and maybe a free wall on the way.
std::string pocket(Drawer& d, const Table& t, SceneDef& s, double& goal_depth) {
  const bool right = d.pick(3) < 2;
  const double facing = right ? 0.0 : (d.pick(2) ? 0.5 * kPi : -0.5 * kPi);
  const double w = d.uniform(0.6, 0.85), depth = d.uniform(0.55, 0.8);
  goal_depth = d.uniform(0.3, std::min(0.55, depth - 0.15));
  const double back = depth - goal_depth;  // m from the goal to the back wall
  const double side = 0.5 * w + kWall;     // m from the goal to a side wall's outer face
  Vec2 lo, hi;                             // where the goal may lie
  if (right) {
    lo = {t.left() + kPastStarts + 0.1 + back, t.bottom() + side + kWayRoom};
    hi = {t.right() - kWayRoom - goal_depth, t.top() - side - kWayRoom};
  } else {
    const double up = facing > 0.0 ? 1.0 : -1.0;
    lo.x = t.left() + kPastStarts + 0.1 + side;
    hi.x = t.right() - side - kWayRoom;
    // Towards the edge it opens to, room for the way round the opening; behind, the back wall.
    const double open_room = kWayRoom + goal_depth, back_room = back + kWall + 0.05;
    lo.y = up > 0.0 ? t.bottom() + back_room : t.bottom() + open_room;
    hi.y = up > 0.0 ? t.top() - open_room : t.top() - back_room;
  }
  if (lo.x > hi.x || lo.y > hi.y) return "";
  s.goal = {d.uniform(lo.x, hi.x), d.uniform(lo.y, hi.y)};
  if (!d.add(u_walls(s.goal, facing, w, depth, back), s.obstacles, true)) return "";
  std::string what =
      Drawer::fmt("the goal %.2f m deep in a pocket %.2f m wide, open towards %s", goal_depth, w,
                  right        ? "the far edge"
                  : facing > 0 ? "the top"
                               : "the bottom");
  if (d.pick(2) == 0)
    if (const std::string more = d.free_wall(s.obstacles); !more.empty()) what += "; " + more;
  return what;
}

/// The goal beside a free wall's face, in the inner corner of an L of walls, or in a corner of
/// the table, with one or two other elements on the way.
std::string beside(Drawer& d, const Table& t, SceneDef& s) {
  const double g1 = d.uniform(kBesideMin, kBesideMax), g2 = d.uniform(kBesideMin, kBesideMax);
  const double top_or_bottom = d.pick(2) ? 1.0 : -1.0;
  std::string what;
  switch (d.pick(3)) {
    case 0: {  // beside a free wall across the goal strip, on the starts' side or beyond it
      const double x = t.right() - d.uniform(0.5, 0.75), len = d.uniform(0.4, 0.7);
      const double y = d.uniform(t.bottom() + 0.5 * len + 0.2, t.top() - 0.5 * len - 0.2);
      const double face = d.pick(2) ? 1.0 : -1.0;  // +1: between the wall and the far edge
      if (!d.add({wall({x, y - 0.5 * len}, {x, y + 0.5 * len})}, s.obstacles, true)) return "";
      s.goal = {x + face * (0.5 * kWall + g1), y + d.uniform(-0.2, 0.2) * len};
      what = Drawer::fmt("the goal %.2f m from a free wall of %.2f m at x %.2f, on its %s side", g1,
                         len, x, face > 0 ? "far" : "near");
      break;
    }
    case 1: {  // in the inner corner of an L of walls open towards the starts
      const Vec2 c{t.right() - d.uniform(0.25, 0.45), top_or_bottom > 0
                                                          ? t.top() - d.uniform(0.35, 0.55)
                                                          : t.bottom() + d.uniform(0.35, 0.55)};
      const double l1 = d.uniform(0.4, 0.6), l2 = d.uniform(0.4, 0.6);
      // One arm towards the starts, one away from the nearer edge: the corner faces the starts.
      const Vec2 a1 = c + Vec2{-l1, 0.0}, a2 = c + Vec2{0.0, -top_or_bottom * l2};
      if (!d.add({wall(c, a1), wall(c, a2)}, s.obstacles, true)) return "";
      s.goal = c + Vec2{-(0.5 * kWall + g1), -top_or_bottom * (0.5 * kWall + g2)};
      what = Drawer::fmt(
          "the goal in the inner corner of an L of walls (%.2f and %.2f m) at "
          "(%.2f, %.2f), %.2f and %.2f m from them",
          l1, l2, c.x, c.y, g1, g2);
      break;
    }
    default:  // in a corner of the table
      s.goal = {t.right() - g1, top_or_bottom > 0 ? t.top() - g2 : t.bottom() + g2};
      what = Drawer::fmt("the goal in the table's %s corner, %.2f and %.2f m from its edges",
                         top_or_bottom > 0 ? "top-right" : "bottom-right", g1, g2);
      break;
  }
  const int extra = 1 + d.pick(2);
  for (int i = 0, tries = 0; i < extra && tries < 20; ++tries) {
    std::string more;
    switch (d.pick(3)) {
      case 0:
        more = d.edge_wall(s.obstacles);
        break;
      case 1:
        more = d.free_wall(s.obstacles);
        break;
      default:
        more = d.clutter(s.obstacles);
        break;
    }
    if (!more.empty()) what += "; " + more, ++i;
  }
  return what;
}

/// One or two U's open towards the starts on the straight way to the goal, and maybe a wall
/// from an edge.
std::string dead_ends(Drawer& d, const Table& t, SceneDef& s) {
  s.goal = {d.uniform(t.right() - 0.5, t.right() - 0.3),
            d.uniform(t.bottom() + kEdgeMargin, t.top() - kEdgeMargin)};
  double y_line = 0.0;  // the starts' mean height
  for (const auto& [k, st] : s.starts) y_line += st.object.p.y / 6.0;
  const int n = 1 + d.pick(2);
  std::string what;
  for (int i = 0, tries = 0; i < n && tries < 20; ++tries) {
    // On the line from the starts to the goal, at a random share of the way.
    const double f = d.uniform(0.35, 0.75);
    const Vec2 on{t.left() + 0.4 + f * (s.goal.x - t.left() - 0.4),
                  y_line + f * (s.goal.y - y_line)};
    const double w = d.uniform(0.5, 0.8), depth = d.uniform(0.5, 0.8);
    const Vec2 c{on.x, std::clamp(on.y + d.uniform(-0.1, 0.1), t.bottom() + 0.5 * w + kWayRoom,
                                  t.top() - 0.5 * w - kWayRoom)};
    if (!d.add(u_walls(c, kPi, w, depth, 0.5 * depth), s.obstacles)) continue;
    what += Drawer::fmt(
        "%sa dead end %.2f m wide and %.2f m deep at (%.2f, %.2f), open towards the "
        "starts",
        i ? "; " : "", w, depth, c.x, c.y);
    ++i;
  }
  if (what.empty()) return "";
  if (d.pick(2) == 0)
    if (const std::string more = d.edge_wall(s.obstacles); !more.empty()) what += "; " + more;
  return what;
}
}  // namespace

RandomScene hard_layout(const SceneDef& base, LayoutFamily f, uint64_t seed, int index,
                        int attempt) {
  Rng rng(layout_stream(seed, index, attempt, static_cast<uint64_t>(f)));
  // The snakes on every table, the paper's too; the rest need room round their structures.
  const Vec2 sizes[] = {{1.8, 1.3}, {2.4, 1.8}, {3.0, 2.0}};
  const int first = f == LayoutFamily::kSnake || f == LayoutFamily::kBeside ? 0 : 1;
  const Vec2 size =
      sizes[first + std::min(2 - first, static_cast<int>(rng.uniform(0.0, 3 - first)))];
  const Table t{size.x, size.y};
  Drawer d(rng, t);
  RandomScene out;
  const std::string name = layout_name(f, seed, index);
  out.scene = begin_scene(base, name, t, d);
  std::string what;
  switch (f) {
    case LayoutFamily::kSnake:
      what = snake(d, t, out.scene);
      break;
    case LayoutFamily::kPocket:
      what = pocket(d, t, out.scene, out.pocket_depth);
      break;
    case LayoutFamily::kBeside:
      what = beside(d, t, out.scene);
      break;
    default:
      what = dead_ends(d, t, out.scene);
      break;
  }
  // A draw that placed nothing is no layout of its family: the caller draws again.
  if (what.empty()) out.scene.obstacles.clear(), out.pocket_depth = 0.0;
  out.description = Drawer::fmt("%s: %.1f x %.1f m", name.c_str(), size.x, size.y) +
                    (what.empty() ? "" : "; " + what);
  return out;
}

}  // namespace pushbench
