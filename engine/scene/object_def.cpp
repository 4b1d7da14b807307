#include "engine/scene/object_def.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/core/hash.h"
#include "engine/scene/assets.h"
#include "engine/scene/json_reader.h"

namespace pushbench {

double ObjectDef::density_factor(Vec2 q_B) const {
  double f = 1.0;
  for (const auto& r : mass_distribution)
    if (norm(q_B - r.at) <= r.radius) f *= r.factor;
  return f;
}

std::string fingerprint(const ObjectDef& def) {
  Fnv1a h;
  for (const Vec2& v : def.outline) h.add(v.x), h.add(v.y);
  h.add(def.mass);
  for (const MassRegion& r : def.mass_distribution)
    h.add(r.at.x), h.add(r.at.y), h.add(r.radius), h.add(r.factor);
  h.add(def.ground_friction);
  h.add(def.contact_friction);
  h.add(static_cast<double>(def.marker.id));
  h.add(def.marker.at.x), h.add(def.marker.at.y), h.add(def.marker.angle), h.add(def.marker.size);
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h.value()));
  return hex;
}

namespace {
using detail::IntField;
using detail::NumberField;
// Each field once: JSON key, member, and the range the simulation can run (Box2D works in
// floats; a mass of 1e300 or a density ratio of 1e40 aborts inside it).
const std::vector<NumberField<ObjectDef>> kObject = {
    {"mass", &ObjectDef::mass, 0.01, 20.0, false, "kg", true},
    {"ground_friction", &ObjectDef::ground_friction, 0.0, 2.0, false, ""},
    {"contact_friction", &ObjectDef::contact_friction, 0.0, 2.0, false, ""},
};
const std::vector<NumberField<MassRegion>> kRegion = {
    {"radius", &MassRegion::radius, 0.0, 1.0, true, "m", true},
    {"factor", &MassRegion::factor, 0.01, 100.0, false, "", true},
};
const std::vector<NumberField<MarkerDef>> kMarker = {
    {"angle", &MarkerDef::angle, -6.3, 6.3, false, "rad"},
    {"size", &MarkerDef::size, 0.0, 0.5, true, "m"},
};
const std::vector<IntField<MarkerDef>> kMarkerInts = {{"id", &MarkerDef::id, 0, 32767, true}};
// Box2D welds polygon vertices closer than a quarter millimetre at our scale; keep a margin.
constexpr double kMinEdge = 0.002;                     // m
constexpr double kMinExtent = 0.02, kMaxExtent = 1.0;  // m; the paper's objects are 10-35 cm
constexpr double kMinArea = 1e-4;                      // m^2 (1 cm^2)
constexpr size_t kMaxVertices = 200, kMaxRegions = 16;
// Overlapping regions multiply: the densest and the lightest part stay within these of the base.
constexpr double kMaxDensityProduct = 1000.0;
}  // namespace

std::vector<Problem> validate(const ObjectDef& d, const std::string& file) {
  std::vector<Problem> ps;
  auto bad = [&](const std::string& field, const std::string& why) {
    ps.push_back({file, field, why});
  };
  if (d.name.empty())
    bad("name", "must not be empty");
  else if (!is_plain_name(d.name))
    bad("name", "'" + d.name + "' is not a plain name (" + kPlainNameRule + ")");
  if (d.outline.size() < 3 || d.outline.size() > kMaxVertices) {
    bad("outline", "needs 3 to " + std::to_string(kMaxVertices) + " vertices, has " +
                       std::to_string(d.outline.size()));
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
        const double across = extent(d.outline);
        if (across > kMaxExtent || across < kMinExtent)
          bad("outline", "object is " + std::to_string(across) + " m across; " +
                             detail::range_text(kMinExtent, kMaxExtent, false, "m", across));
        else if (signed_area(d.outline) < kMinArea)
          bad("outline", "area is " + std::to_string(signed_area(d.outline) * 1e4) +
                             " cm^2; at least 1 cm^2 needed");
      }
    }
  }
  detail::check_fields(d, kObject, {}, file, "", ps);
  const bool outline_ok = std::none_of(
      ps.begin(), ps.end(), [](const Problem& p) { return p.field.rfind("outline", 0) == 0; });
  if (d.mass_distribution.size() > kMaxRegions)
    bad("mass_distribution", "at most " + std::to_string(kMaxRegions) + " regions, has " +
                                 std::to_string(d.mass_distribution.size()));
  double heavy = 1.0, light = 1.0;  // products of the factors above and below 1
  for (size_t i = 0; i < d.mass_distribution.size() && i < kMaxRegions; ++i) {
    const auto& r = d.mass_distribution[i];
    const std::string f = "mass_distribution[" + std::to_string(i) + "]";
    detail::check_fields(r, kRegion, {}, file, f + ".", ps);
    if (r.factor > 1.0) heavy *= r.factor;
    if (r.factor > 0.0 && r.factor < 1.0) light *= r.factor;
    if (outline_ok && !contains(d.outline, r.at)) bad(f + ".at", "centre lies outside the outline");
  }
  if (heavy > kMaxDensityProduct || light < 1.0 / kMaxDensityProduct)
    bad("mass_distribution",
        "overlapping regions multiply: the factors above 1 must multiply to at most 1000 and "
        "those below 1 to at least 0.001");
  detail::check_fields(d.marker, kMarker, kMarkerInts, file, "marker.", ps);
  if (outline_ok && d.marker.size > 0.0) {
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
  ObjectDef d;
  detail::read_fields(r, d, kObject, {},
                      {"name", "outline", "mass_distribution", "marker", "description"});
  d.name = r.string("name", "", true);
  d.outline = r.polygon("outline", true);
  for (auto& m : r.array("mass_distribution")) {
    if (!m.is_object()) continue;
    MassRegion reg;
    detail::read_fields(m, reg, kRegion, {}, {"at"});
    reg.at = m.vec2("at", {}, true);
    d.mass_distribution.push_back(reg);
  }
  if (!r.has("marker")) r.problem("marker", "missing required field");
  auto mk = r.child("marker");
  detail::read_fields(mk, d.marker, kMarker, kMarkerInts, {"at"});
  d.marker.at = mk.vec2("at", {}, true);
  if (!ps.empty()) throw InputError(ps);  // type errors first: validation would mislead
  ps = validate(d, file);
  if (!ps.empty()) throw InputError(ps);
  return d;
}

ObjectDef load_object(const std::string& path) { return parse_object(read_text_file(path), path); }

}  // namespace pushbench
