#include "engine/strategy/coverage.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace pushbench {

namespace {
/// The bin of an angle in [0, 2 pi) cut into n equal sectors, the first centred on 0.
int sector(double angle, int n) {
  const double w = 2.0 * kPi / n;
  const int b = static_cast<int>(std::floor((wrap_angle(angle) + 0.5 * w) / w));
  return ((b % n) + n) % n;
}
}  // namespace

Coverage::Coverage(const CoverageParams& p)
    : params(p),
      control(p.contact_bins * p.direction_bins, 0),
      motion(p.motion_bins, 0),
      contact_motion(p.contact_bins * p.motion_bins, 0) {}

int Coverage::contact_bin(Vec2 p) const {
  return sector(std::atan2(p.y, p.x), params.contact_bins);
}

int Coverage::direction_bin(Vec2 p, Vec2 r) const {
  // The push against the line from the robot to the marker (-p).
  const double a = wrap_angle(std::atan2(r.y, r.x) - std::atan2(-p.y, -p.x));
  const double t =
      (std::clamp(a, -params.max_direction, params.max_direction) + params.max_direction) /
      direction_width();
  return std::clamp(static_cast<int>(t), 0, params.direction_bins - 1);
}

int Coverage::motion_bin(Vec2 s) const { return sector(std::atan2(s.y, s.x), params.motion_bins); }

double Coverage::contact_centre(int bin) const {
  return wrap_angle(2.0 * kPi * bin / params.contact_bins);
}

double Coverage::direction_centre(int bin) const {
  return -params.max_direction + (bin + 0.5) * direction_width();
}

double Coverage::direction_width() const {
  return 2.0 * params.max_direction / params.direction_bins;
}

void Coverage::add(const PushSample& s) {
  ++samples;
  const int c = contact_bin(s.p);
  ++control[c * params.direction_bins + direction_bin(s.p, s.r)];
  const int m = motion_bin(s.s);
  ++motion[m];
  ++contact_motion[c * params.motion_bins + m];
}

double Coverage::control_filled() const {
  const auto n = std::count_if(control.begin(), control.end(), [](int k) { return k > 0; });
  return control.empty() ? 0.0 : static_cast<double>(n) / control.size();
}

double Coverage::motion_filled() const {
  const auto n = std::count_if(motion.begin(), motion.end(), [](int k) { return k > 0; });
  return motion.empty() ? 0.0 : static_cast<double>(n) / motion.size();
}

int Coverage::control_min() const {
  return control.empty() ? 0 : *std::min_element(control.begin(), control.end());
}
int Coverage::control_max() const {
  return control.empty() ? 0 : *std::max_element(control.begin(), control.end());
}

std::string Coverage::summary() const {
  char b[256];
  std::snprintf(b, sizeof b,
                "coverage: %d of %zu stance x direction bins filled (%.0f %%), %d-%d samples per "
                "bin; object motion in %d of %zu directions",
                static_cast<int>(std::lround(control_filled() * control.size())), control.size(),
                100.0 * control_filled(), control_min(), control_max(),
                static_cast<int>(std::lround(motion_filled() * motion.size())), motion.size());
  return b;
}

std::string Coverage::text_map() const {
  std::string out = "stance (deg) | push direction (deg):";
  char b[64];
  for (int d = 0; d < params.direction_bins; ++d) {
    std::snprintf(b, sizeof b, " %+4.0f", rad2deg(direction_centre(d)));
    out += b;
  }
  out += "\n";
  for (int c = 0; c < params.contact_bins; ++c) {
    std::snprintf(b, sizeof b, "%12.0f |%21s", rad2deg(contact_centre(c)), "");
    out += b;
    for (int d = 0; d < params.direction_bins; ++d) {
      std::snprintf(b, sizeof b, " %4d", control[c * params.direction_bins + d]);
      out += b;
    }
    out += "\n";
  }
  return out;
}

Coverage coverage_of(const std::vector<PushSample>& samples, const CoverageParams& p) {
  Coverage c(p);
  for (const PushSample& s : samples) c.add(s);
  return c;
}

}  // namespace pushbench
