#include "engine/scene/object_def.h"

#include <cmath>

#include "engine/scene/assets.h"
#include "engine/scene/json_reader.h"

namespace pushbench {

double ObjectDef::density_factor(Vec2 q_B) const {
  double f = 1.0;
  for (const auto& r : mass_distribution)
    if (norm(q_B - r.at) <= r.radius) f *= r.factor;
  return f;
}

namespace {
// Box2D welds polygon vertices closer than a quarter millimetre at our scale; keep a margin.
constexpr double kMinEdge = 0.002;  // m
constexpr double kMaxExtent = 1.0;  // m; the paper's objects are 10-35 cm
}  // namespace

std::vector<Problem> validate(const ObjectDef& d, const std::string& file) {
  std::vector<Problem> ps;
  auto bad = [&](const std::string& field, const std::string& why) {
    ps.push_back({file, field, why});
  };
  if (d.name.empty()) bad("name", "must not be empty");
  if (d.outline.size() < 3) {
    bad("outline", "needs at least 3 vertices, has " + std::to_string(d.outline.size()));
  } else {
    bool edges_ok = true;
    for (size_t i = 0; i < d.outline.size(); ++i) {
      const double len = norm(d.outline[(i + 1) % d.outline.size()] - d.outline[i]);
      if (len < kMinEdge) {
        bad("outline[" + std::to_string(i) + "]", "edge to the next vertex is " +
                                                      std::to_string(len * 1000) +
                                                      " mm; at least 2 mm needed");
        edges_ok = false;
      }
    }
    if (edges_ok) {
      if (auto c = first_crossing(d.outline)) {
        bad("outline", "self-intersecting: edge " + std::to_string(c->first) + " crosses edge " +
                           std::to_string(c->second));
      } else if (signed_area(d.outline) < 0.0) {
        bad("outline", "vertices are clockwise; list them counter-clockwise");
      } else {
        double extent = 0.0;
        for (Vec2 a : d.outline)
          for (Vec2 b : d.outline) extent = std::max(extent, norm(a - b));
        if (extent > kMaxExtent)
          bad("outline", "object is " + std::to_string(extent) + " m across; at most 1 m allowed");
      }
    }
  }
  if (!(d.mass > 0.0)) bad("mass", "must be positive (kg), got " + std::to_string(d.mass));
  if (!(d.ground_friction >= 0.0 && d.ground_friction <= 2.0))
    bad("ground_friction", "must be in [0, 2]");
  if (!(d.contact_friction >= 0.0 && d.contact_friction <= 2.0))
    bad("contact_friction", "must be in [0, 2]");
  const bool outline_ok = ps.empty() || std::none_of(ps.begin(), ps.end(), [](const Problem& p) {
                            return p.field.rfind("outline", 0) == 0;
                          });
  for (size_t i = 0; i < d.mass_distribution.size(); ++i) {
    const auto& r = d.mass_distribution[i];
    const std::string f = "mass_distribution[" + std::to_string(i) + "]";
    if (!(r.radius > 0.0)) bad(f + ".radius", "must be positive (m)");
    if (!(r.factor > 0.0)) bad(f + ".factor", "must be positive");
    if (outline_ok && d.outline.size() >= 3 && !contains(d.outline, r.at))
      bad(f + ".at", "centre lies outside the outline");
  }
  if (d.marker.id < 0) bad("marker.id", "must be a non-negative integer");
  if (!(d.marker.size > 0.0)) {
    bad("marker.size", "must be positive (m)");
  } else if (outline_ok && d.outline.size() >= 3) {
    const Pose2 X = d.X_BO();
    const double h = 0.5 * d.marker.size;
    for (Vec2 c : {Vec2{-h, -h}, Vec2{h, -h}, Vec2{h, h}, Vec2{-h, h}}) {
      if (!contains(d.outline, X.transform(c))) {
        bad("marker", "marker off the object: its square reaches outside the outline");
        break;
      }
    }
  }
  return ps;
}

ObjectDef parse_object(const std::string& text, const std::string& file) {
  std::vector<Problem> ps;
  const auto j = detail::JsonReader::parse(text, file, ps);
  if (!ps.empty()) throw InputError(ps);
  detail::JsonReader r(j, file, ps);
  if (!r.is_object()) throw InputError(ps);
  r.allow_only({"name", "outline", "mass", "mass_distribution", "ground_friction",
                "contact_friction", "marker", "description"});
  ObjectDef d;
  d.name = r.string("name", "", true);
  d.outline = r.polygon("outline", true);
  d.mass = r.number("mass", d.mass, true);
  for (auto& m : r.array("mass_distribution")) {
    if (!m.is_object()) continue;
    m.allow_only({"at", "radius", "factor"});
    d.mass_distribution.push_back(
        {m.vec2("at", {}, true), m.number("radius", 0.0, true), m.number("factor", 1.0, true)});
  }
  d.ground_friction = r.number("ground_friction", d.ground_friction);
  d.contact_friction = r.number("contact_friction", d.contact_friction);
  if (!r.has("marker")) r.problem("marker", "missing required field");
  auto mk = r.child("marker");
  mk.allow_only({"id", "at", "angle", "size"});
  d.marker.id = mk.integer("id", d.marker.id, true);
  d.marker.at = mk.vec2("at", {}, true);
  d.marker.angle = mk.number("angle", 0.0);
  d.marker.size = mk.number("size", d.marker.size);
  if (!ps.empty()) throw InputError(ps);  // type errors first: validation would mislead
  ps = validate(d, file);
  if (!ps.empty()) throw InputError(ps);
  return d;
}

ObjectDef load_object(const std::string& path) { return parse_object(read_text_file(path), path); }

}  // namespace pushbench
