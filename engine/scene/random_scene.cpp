#include "engine/scene/random_scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "engine/core/rng.h"
#include "engine/scene/layout_drawer.h"

namespace pushbench {

namespace {
using namespace layout;
}  // namespace

RandomScene random_scene(const SceneDef& base, uint64_t seed, int index, int attempt) {
  Rng rng(layout_stream(seed, index, attempt));
  const Vec2 sizes[] = {{1.8, 1.3}, {2.4, 1.8}, {3.0, 2.0}};
  const Vec2 size = sizes[std::min(2, static_cast<int>(rng.uniform(0.0, 3.0)))];
  const Table t{size.x, size.y};
  Drawer d(rng, t);
  RandomScene out;
  const std::string name = layout_name(LayoutFamily::kMixed, seed, index);
  out.scene = begin_scene(base, name, t, d);
  SceneDef& s = out.scene;
  s.goal = {d.uniform(t.right() - 0.5, t.right() - 0.3),
            d.uniform(t.bottom() + kEdgeMargin, t.top() - kEdgeMargin)};
  double y_line = 0.0;  // the starts' mean height, where a dead end blocks the straight way
  for (const auto& [k, st] : s.starts) y_line += st.object.p.y / 6.0;
  std::vector<std::string> parts;
  const int elements = 1 + d.pick(3);
  bool pocket = false, dead_end = false;
  // Draws until `elements` are placed (an element that would leave the table is not).
  for (int tries = 0; static_cast<int>(parts.size()) < elements && tries < 50; ++tries) {
    std::string what;
    switch (d.pick(7)) {
      case 0:
        what = d.edge_wall(s.obstacles);
        break;
      case 1:
        what = d.gap_wall(s.obstacles);
        break;
      case 2:
        what = d.free_wall(s.obstacles);
        break;
      case 3:
        what = d.l_wall(s.obstacles);
        break;
      case 4:
        if (!pocket) what = d.pocket(s.goal, s.obstacles), pocket = true;
        break;
      case 5:
        if (!dead_end) what = d.dead_end(y_line, s.obstacles), dead_end = true;
        break;
      default:
        what = d.clutter(s.obstacles);
        break;
    }
    if (!what.empty()) parts.push_back(what);
  }
  out.description = Drawer::fmt("%s: %.1f x %.1f m", name.c_str(), size.x, size.y);
  for (const std::string& p : parts) out.description += "; " + p;
  out.pocket_depth = pocket ? d.pocket_depth : 0.0;
  return out;
}

const char* family_name(LayoutFamily f) {
  switch (f) {
    case LayoutFamily::kMixed:
      return "mixed";
    case LayoutFamily::kSnake:
      return "snake";
    case LayoutFamily::kPocket:
      return "pocket";
    case LayoutFamily::kBeside:
      return "beside";
    case LayoutFamily::kDeadEnd:
      return "dead-end";
  }
  return "?";
}

std::vector<LayoutFamily> layout_families() {
  return {LayoutFamily::kMixed, LayoutFamily::kSnake, LayoutFamily::kPocket, LayoutFamily::kBeside,
          LayoutFamily::kDeadEnd};
}

std::optional<LayoutFamily> parse_family(const std::string& name) {
  for (LayoutFamily f : layout_families())
    if (name == family_name(f)) return f;
  return std::nullopt;
}

std::string layout_name(LayoutFamily f, uint64_t seed, int index) {
  const char* prefix = f == LayoutFamily::kMixed     ? "gen"
                       : f == LayoutFamily::kDeadEnd ? "deadend"
                                                     : family_name(f);
  char name[48];
  std::snprintf(name, sizeof name, "%s%llu-%02d", prefix, static_cast<unsigned long long>(seed),
                index);
  return name;
}

RandomScene random_scene(const SceneDef& base, LayoutFamily f, uint64_t seed, int index,
                         int attempt) {
  if (f == LayoutFamily::kMixed) return random_scene(base, seed, index, attempt);
  return hard_layout(base, f, seed, index, attempt);
}

}  // namespace pushbench
