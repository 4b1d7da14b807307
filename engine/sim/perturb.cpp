#include "engine/sim/perturb.h"

#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>

#include "engine/core/hash.h"
#include "engine/core/rng.h"
#include "engine/sim/support.h"

namespace pushbench {

namespace {
double parse_number(const std::string& v, const std::string& what, const std::string& flag) {
  size_t used = 0;
  double x = 0.0;
  try {
    x = std::stod(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size() || !std::isfinite(x))
    throw InputError(flag + ": " + what + ": '" + v + "' is not a number");
  return x;
}

double edge_distance(const Polygon& poly, Vec2 q) {
  double best = 1e9;
  for (size_t i = 0; i < poly.size(); ++i) {
    const Vec2 a = poly[i], b = poly[(i + 1) % poly.size()], ab = b - a;
    const double t = std::clamp(dot(q - a, ab) / std::max(1e-18, dot(ab, ab)), 0.0, 1.0);
    best = std::min(best, norm(q - (a + ab * t)));
  }
  return best;
}

/// The object with one dense disc added on the ray from its centre of mass towards `angle`
/// (body frame), as far out as the disc fits, so that the centre of mass moves `shift` (m);
/// and what was done. None, with `why`, when the outline has no room for it.
std::optional<std::pair<ObjectDef, std::string>> shift_com(const ObjectDef& object, double shift,
                                                           double angle, std::string* why) {
  const Vec2 dir = unit(angle);
  const Vec2 com0 = make_footprint(object).com_B;
  char deg[32];
  std::snprintf(deg, sizeof deg, "%.0f deg", rad2deg(angle));
  // 15 mm across where there is room, smaller near an edge.
  for (double radius : {0.015, 0.01, 0.005}) {
    double reach = 0.0;
    for (double t = 0.0; t < 0.5; t += 0.001) {
      const Vec2 q = com0 + dir * t;
      if (!contains(object.outline, q)) break;
      if (edge_distance(object.outline, q) >= radius) reach = t;
    }
    if (reach <= 0.0) continue;
    auto shifted = [&](double factor) {
      ObjectDef o = object;
      o.mass_distribution.push_back({com0 + dir * reach, radius, factor});
      return std::pair<ObjectDef, double>{o, dot(make_footprint(o).com_B - com0, dir)};
    };
    double lo = 1.0, hi = 2.0;
    while (hi <= 4096.0 && shifted(hi).second < shift) hi *= 2.0;
    if (hi > 4096.0) continue;
    for (int i = 0; i < 40 && hi - lo > 1e-4; ++i) {
      const double mid = 0.5 * (lo + hi);
      (shifted(mid).second < shift ? lo : hi) = mid;
    }
    const auto [o, moved] = shifted(hi);
    char b[256];
    std::snprintf(b, sizeof b,
                  "centre of mass moved %.1f mm towards %s (body frame; a %.1fx disc of %.0f mm "
                  "at %.0f mm from it)",
                  1000.0 * moved, deg, hi, 1000.0 * radius, 1000.0 * reach);
    return std::pair<ObjectDef, std::string>{o, b};
  }
  *why = "the centre of mass cannot move " +
         std::to_string(static_cast<int>(std::lround(shift * 1000.0))) + " mm towards " + deg +
         " (body frame) inside the outline";
  return std::nullopt;
}
}  // namespace

Perturbation parse_perturbation(const std::string& text, const std::string& flag) {
  Perturbation p;
  std::stringstream in(text);
  std::string part;
  bool seen_g = false, seen_c = false, seen_m = false;
  while (std::getline(in, part, ',')) {
    const size_t eq = part.find('=');
    if (eq == std::string::npos)
      throw InputError(flag + ": '" + part + "' is not key=value (keys: ground, contact, com)");
    const std::string k = part.substr(0, eq), v = part.substr(eq + 1);
    auto once = [&](bool& seen) {
      if (seen) throw InputError(flag + ": " + k + " given twice");
      seen = true;
    };
    if (k == "ground" || k == "contact") {
      once(k == "ground" ? seen_g : seen_c);
      const double f = parse_number(v, k, flag);
      if (!(f >= 0.05 && f <= 20.0))
        throw InputError(flag + ": " + k + ": the factor must be in [0.05, 20], got " + v);
      (k == "ground" ? p.ground : p.contact) = f;
    } else if (k == "com") {
      once(seen_m);
      const size_t at = v.find('@');
      p.com_shift = parse_number(v.substr(0, at), "com", flag);
      if (!(p.com_shift >= 0.0 && p.com_shift <= 0.1))
        throw InputError(flag + ": com: the shift must be in [0, 0.1] m, got " + v.substr(0, at));
      if (at != std::string::npos)
        p.com_angle = deg2rad(parse_number(v.substr(at + 1), "com direction", flag));
    } else {
      throw InputError(flag + ": unknown key '" + k + "' (keys: ground, contact, com)");
    }
  }
  if (!seen_g && !seen_c && !seen_m) throw InputError(flag + ": give ground=, contact= or com=");
  return p;
}

ObjectDef perturbed_object(const ObjectDef& object, const Perturbation& p, uint64_t seed,
                           std::string* description) {
  ObjectDef out = object;
  out.ground_friction *= p.ground;
  out.contact_friction *= p.contact;
  char b[256];
  std::string text;
  if (p.ground != 1.0) {
    std::snprintf(b, sizeof b, "ground friction %.3f -> %.3f; ", object.ground_friction,
                  out.ground_friction);
    text += b;
  }
  if (p.contact != 1.0) {
    std::snprintf(b, sizeof b, "contact friction %.3f -> %.3f; ", object.contact_friction,
                  out.contact_friction);
    text += b;
  }
  if (p.com_shift > 0.0) {
    // A drawn direction the outline has no room for is drawn again (the object's own stream).
    Fnv1a h;
    h.add(object.name.data(), object.name.size());
    Rng rng(seed ^ h.value());
    std::string why;
    for (int attempt = 0; attempt < (p.com_angle ? 1 : 32); ++attempt) {
      const double angle = p.com_angle ? *p.com_angle : rng.uniform(-kPi, kPi);
      if (const auto moved = shift_com(object, p.com_shift, angle, &why)) {
        out.mass_distribution = moved->first.mass_distribution;
        text += moved->second + "; ";
        why.clear();
        break;
      }
    }
    if (!why.empty()) throw InputError(object.name + ": " + why);
  }
  if (text.empty()) text = "unchanged; ";
  text.resize(text.size() - 2);
  if (description) *description = object.name + ": " + text;
  return out;
}

}  // namespace pushbench
