// Inside the scene module: what the generated layouts are drawn with (random_scene.cpp, the
// mixed family, and hard_layouts.cpp, the families built to be hard): the table's strips, walls,
// boxes and U's, and a drawer that places them from a layout's own random stream.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "engine/core/rng.h"
#include "engine/scene/scene_def.h"

namespace pushbench::layout {

inline constexpr double kWall = 0.04;         // wall thickness (m)
inline constexpr double kStrip = 0.6;         // start and goal strips at the table's ends (m)
inline constexpr double kMinGap = 0.45;       // narrowest gap: the largest paper object, turned (m)
inline constexpr double kMaxGap = 0.90;       // widest gap (m)
inline constexpr double kRobotBehind = 0.27;  // robot centre from the object's body origin (m)
inline constexpr double kEdgeMargin = 0.25;  // object starts and the goal from the table's edge (m)
inline constexpr const char* kStartNames = "ABCDEF";

struct Table {
  double W, H;  // m
  double left() const { return -0.5 * W; }
  double right() const { return 0.5 * W; }
  double bottom() const { return -0.5 * H; }
  double top() const { return 0.5 * H; }
  bool holds(const Polygon& p) const {
    return std::all_of(p.begin(), p.end(), [&](Vec2 v) {
      return v.x >= left() && v.x <= right() && v.y >= bottom() && v.y <= top();
    });
  }
};

/// A counter-clockwise rectangle of thickness `t` about the segment a-b.
inline Polygon wall(Vec2 a, Vec2 b, double t = kWall) {
  const Vec2 d = normalized(b - a) * (0.5 * t);
  const Vec2 n{-d.y, d.x};
  return {a - d - n, b + d - n, b + d + n, a - d + n};
}

/// A counter-clockwise square of half side `h` about `c`, turned by `angle`.
inline Polygon box(Vec2 c, double h, double angle) {
  Polygon p;
  for (Vec2 v : {Vec2{-h, -h}, Vec2{h, -h}, Vec2{h, h}, Vec2{-h, h}})
    p.push_back(c + rotate(v, angle));
  return p;
}

/// Walls of a U with its opening towards `facing` (rad), inner width `w` and depth `depth`
/// (m), its back wall `back` beyond `centre` (m).
inline std::vector<Polygon> u_walls(Vec2 centre, double facing, double w, double depth,
                                    double back) {
  const auto at = [&](double x, double y) { return centre + rotate(Vec2{x, y}, facing + kPi); };
  // In the U's frame the opening faces -x: the back wall at x = back, the sides at y = +-w/2.
  const double x0 = back - depth, h = 0.5 * w + 0.5 * kWall;
  return {wall(at(back, -h), at(back, h)), wall(at(x0, -h), at(back, -h)),
          wall(at(x0, h), at(back, h))};
}

class Drawer {
 public:
  Drawer(Rng& rng, Table t) : rng_(rng), t_(t) {}

  double uniform(double lo, double hi) { return rng_.uniform(lo, hi); }
  int pick(int n) { return std::min(n - 1, static_cast<int>(rng_.uniform(0.0, n))); }
  /// An x between the start and the goal strips.
  double middle_x() { return uniform(t_.left() + kStrip + 0.1, t_.right() - kStrip - 0.1); }
  Vec2 middle_point() { return {middle_x(), uniform(t_.bottom() + 0.2, t_.top() - 0.2)}; }

  /// Adds the polygons when every one lies on the table and, unless `anywhere` (a pocket round
  /// the goal), between the start and the goal strips; false (nothing added) otherwise.
  bool add(const std::vector<Polygon>& ps, std::vector<Polygon>& out, bool anywhere = false) {
    for (const Polygon& p : ps) {
      if (!t_.holds(p)) return false;
      for (Vec2 v : p)
        if (!anywhere && (v.x < t_.left() + kStrip || v.x > t_.right() - kStrip)) return false;
    }
    out.insert(out.end(), ps.begin(), ps.end());
    return true;
  }

  std::string edge_wall(std::vector<Polygon>& out) {
    const double x = middle_x(), gap = uniform(kMinGap, kMaxGap);
    const bool from_bottom = pick(2) == 0;
    const double y0 = from_bottom ? t_.bottom() : t_.top();
    const double y1 = from_bottom ? t_.top() - gap : t_.bottom() + gap;
    if (!add({wall({x, y0 + (from_bottom ? 0.5 : -0.5) * kWall}, {x, y1})}, out)) return "";
    return fmt("a wall from the %s edge at x %.2f, its gap %.2f m against the %s edge",
               from_bottom ? "bottom" : "top", x, gap, from_bottom ? "top" : "bottom");
  }

  std::string gap_wall(std::vector<Polygon>& out) {
    const double x = middle_x(), gap = uniform(kMinGap, kMaxGap);
    const double c = uniform(t_.bottom() + 0.3 + 0.5 * gap, t_.top() - 0.3 - 0.5 * gap);
    if (!add({wall({x, t_.bottom() + 0.5 * kWall}, {x, c - 0.5 * gap}),
              wall({x, c + 0.5 * gap}, {x, t_.top() - 0.5 * kWall})},
             out))
      return "";
    return fmt("a wall across at x %.2f with a %.2f m gap at y %.2f", x, gap, c);
  }

  std::string free_wall(std::vector<Polygon>& out) {
    const Vec2 c = middle_point();
    const double len = uniform(0.3, 0.7), a = uniform(-kPi, kPi);
    const Vec2 d = rotate(Vec2{0.5 * len, 0.0}, a);
    if (!add({wall(c - d, c + d)}, out)) return "";
    return fmt("a free wall of %.2f m at (%.2f, %.2f)", len, c.x, c.y);
  }

  std::string l_wall(std::vector<Polygon>& out) {
    const Vec2 c = middle_point();
    const double a = uniform(-kPi, kPi), l1 = uniform(0.3, 0.6), l2 = uniform(0.3, 0.6);
    if (!add({wall(c, c + rotate(Vec2{l1, 0.0}, a)), wall(c, c + rotate(Vec2{0.0, l2}, a))}, out))
      return "";
    return fmt("an L of walls (%.2f and %.2f m) at (%.2f, %.2f)", l1, l2, c.x, c.y);
  }

  std::string pocket(Vec2 goal, std::vector<Polygon>& out) {
    // Open towards the starts or to a side, never towards the table's near edge.
    const double facings[] = {kPi, 0.5 * kPi, -0.5 * kPi};
    const double facing = facings[pick(3)];
    // Room inside for the largest paper object with the planner's clearance on both sides.
    const double w = uniform(0.75, 1.0), depth = uniform(0.55, 0.75);
    const double room = facing == kPi ? t_.right() - goal.x
                        : facing > 0  ? goal.y - t_.bottom()
                                      : t_.top() - goal.y;
    const double back = std::min(0.3, room - 0.03);
    const bool ok = add(u_walls(goal, facing, w, depth, back), out, true);
    if (ok) pocket_depth = depth - back;
    return ok ? fmt("the goal in a pocket %.2f m wide, open towards %s", w,
                    facing == kPi ? "the starts"
                    : facing > 0  ? "the top"
                                  : "the bottom")
              : "";
  }

  std::string dead_end(double y_line, std::vector<Polygon>& out) {
    const Vec2 c{middle_x(),
                 std::clamp(y_line + uniform(-0.15, 0.15), t_.bottom() + 0.45, t_.top() - 0.45)};
    const double w = uniform(0.5, 0.7), depth = uniform(0.4, 0.6);
    const bool ok = add(u_walls(c, kPi, w, depth, 0.5 * depth), out);
    return ok ? fmt("a dead end %.2f m wide at (%.2f, %.2f), open towards the starts", w, c.x, c.y)
              : "";
  }

  std::string clutter(std::vector<Polygon>& out) {
    const int n = 4 + pick(7);
    std::vector<std::pair<Vec2, double>> placed;
    for (int i = 0, tries = 0; i < n && tries < 200; ++tries) {
      const Vec2 c = middle_point();
      const double h = uniform(0.03, 0.10);
      const bool apart = std::all_of(placed.begin(), placed.end(), [&](const auto& q) {
        return norm(q.first - c) > q.second + h + 0.35;
      });
      if (!apart) continue;
      if (!add({box(c, h, uniform(0.0, 0.5 * kPi))}, out)) continue;
      placed.push_back({c, h});
      ++i;
    }
    if (placed.empty()) return "";
    return fmt("%d boxes of 6-20 cm", static_cast<int>(placed.size()));
  }

  template <class... A>
  static std::string fmt(const char* f, A... a) {
    char b[160];
    std::snprintf(b, sizeof b, f, a...);
    return b;
  }

  double pocket_depth = 0.0;  // m: the goal's distance inside the last pocket from its opening

 private:
  Rng& rng_;
  Table t_;
};

inline StartPose draw_start(Drawer& d, const Table& t) {
  StartPose s;
  for (int tries = 0; tries < 100; ++tries) {
    s.object = {{d.uniform(t.left() + 0.3, t.left() + 0.5),
                 d.uniform(t.bottom() + kEdgeMargin, t.top() - kEdgeMargin)},
                d.uniform(-kPi, kPi)};
    const double a = d.uniform(-kPi, kPi);
    s.robot = s.object.p + rotate(Vec2{kRobotBehind, 0.0}, a);
    const double m = 0.08;  // the robot's radius and a margin (m)
    if (s.robot.x > t.left() + m && s.robot.x < t.left() + kStrip - m &&
        s.robot.y > t.bottom() + m && s.robot.y < t.top() - m)
      return s;
  }
  return s;
}

/// A layout's own random stream: each layout and attempt its own, as random_object's.
inline uint64_t layout_stream(uint64_t seed, int index, int attempt, uint64_t family = 0) {
  return seed * 0x9E3779B97F4A7C15ull + static_cast<uint64_t>(index) * 0x100000001B3ull +
         static_cast<uint64_t>(attempt) + 1 + family * 0xD1B54A32D192ED03ull;
}

/// `base` on table `t` named `name`, its obstacles cleared and starts A-F drawn in the left strip
/// (start A the default).
inline SceneDef begin_scene(const SceneDef& base, const std::string& name, const Table& t,
                            Drawer& d) {
  SceneDef s = base;
  s.name = name;
  s.table_size = {t.W, t.H};
  s.obstacles.clear();
  s.starts.clear();
  for (const char* c = kStartNames; *c; ++c) s.starts[std::string(1, *c)] = draw_start(d, t);
  s.start = s.starts.at("A");
  return s;
}

}  // namespace pushbench::layout

namespace pushbench {
struct RandomScene;
enum class LayoutFamily;
/// A layout of one of the hard families (hard_layouts.cpp).
RandomScene hard_layout(const SceneDef& base, LayoutFamily f, uint64_t seed, int index,
                        int attempt);
}  // namespace pushbench
