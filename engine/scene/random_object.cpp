#include "engine/scene/random_object.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>

#include "engine/core/error.h"
#include "engine/core/rng.h"

namespace pushbench {

ObjectDef random_object(uint64_t seed, int index, const RandomObjectParams& P) {
  // Each object its own stream: the tenth does not depend on how many draws the first took.
  Rng rng(seed * 0x9E3779B97F4A7C15ull + static_cast<uint64_t>(index) + 1);
  for (int attempt = 0; attempt < 1000; ++attempt) {
    ObjectDef d;
    char name[32];
    std::snprintf(name, sizeof name, "unseen-%02d", index);
    d.name = name;
    const int n = P.min_vertices +
                  static_cast<int>(rng.uniform(0.0, P.max_vertices - P.min_vertices + 1 - 1e-9));
    const double across = rng.uniform(P.min_across, P.max_across);
    // A stretch makes long shapes too, not only round blobs.
    const double stretch = rng.uniform(1.0, 2.5);
    Polygon outline;
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * kPi * (i + rng.uniform(-0.35, 0.35)) / n;
      const double r = rng.uniform(0.45, 1.0);
      outline.push_back({r * std::cos(a) * stretch, r * std::sin(a)});
    }
    const double k = across / extent(outline);
    for (Vec2& v : outline) v = v * k;
    d.outline = outline;
    d.mass = rng.uniform(0.15, 0.5);
    d.ground_friction = rng.uniform(0.25, 0.45);
    d.contact_friction = rng.uniform(0.2, 0.4);
    // Points inside, by rejection in the bounding box.
    Vec2 lo{1e9, 1e9}, hi{-1e9, -1e9};
    for (Vec2 v : outline)
      lo = {std::min(lo.x, v.x), std::min(lo.y, v.y)},
      hi = {std::max(hi.x, v.x), std::max(hi.y, v.y)};
    auto inside = [&]() -> std::optional<Vec2> {
      for (int t = 0; t < 200; ++t) {
        const Vec2 q{rng.uniform(lo.x, hi.x), rng.uniform(lo.y, hi.y)};
        if (contains(outline, q)) return q;
      }
      return std::nullopt;
    };
    const auto heavy_at = inside();
    if (!heavy_at) continue;
    const double f = rng.uniform(0.0, 1.0) < 0.3 ? rng.uniform(0.3, 0.8) : rng.uniform(1.5, 4.0);
    d.mass_distribution = {{*heavy_at, rng.uniform(0.02, 0.05), f}};
    d.marker.id = 1;
    d.marker.size = std::clamp(0.3 * across, 0.03, 0.05);
    d.marker.angle = rng.uniform(-kPi, kPi);
    bool placed = false;
    for (int t = 0; t < 50 && !placed; ++t) {
      const auto at = inside();
      if (!at) break;
      d.marker.at = *at;
      placed = validate(d, "").empty();
    }
    if (placed) return d;
  }
  throw std::runtime_error("random_object: no valid object in 1000 attempts");
}

ObjectDef scaled_object(const ObjectDef& object, double k) {
  if (!(k >= 0.2 && k <= 5.0))
    throw InputError("scale " + std::to_string(k) + ": must be in [0.2, 5]");
  ObjectDef d = object;
  for (Vec2& v : d.outline) v = v * k;
  for (MassRegion& r : d.mass_distribution) r.at = r.at * k, r.radius *= k;
  d.marker.at = d.marker.at * k;
  d.mass *= k * k;
  char suffix[32];
  std::snprintf(suffix, sizeof suffix, "-x%g", k);
  d.name += suffix;
  // The same tag where it still fits; a copy too small for it gets a scaled tag.
  if (!validate(d, d.name).empty()) d.marker.size *= std::min(1.0, k);
  const auto problems = validate(d, d.name);
  if (!problems.empty()) throw InputError(problems.front().to_string());
  return d;
}

}  // namespace pushbench
