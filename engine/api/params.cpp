#include "engine/api/params.h"

#include <cmath>
#include <cstdio>

namespace pushbench {

std::string range_problem(const ParamRange& r, double v, const std::string& prefix) {
  const bool in = (r.lo_open ? v > r.lo : v >= r.lo) && v <= r.hi;  // NaN: false
  if (in) return "";
  auto number = [](double x) {  // whole numbers in full, others as %g
    char n[32];
    std::snprintf(n, sizeof n, x == std::floor(x) && std::abs(x) < 1e15 ? "%.0f" : "%g", x);
    return std::string(n);
  };
  char b[160];
  std::snprintf(b, sizeof b, "must be in %s%s, %s]", r.lo_open ? "(" : "[", number(r.lo).c_str(),
                number(r.hi).c_str());
  std::string m = prefix + r.name + ": " + b;
  if (*r.unit) m += std::string(" ") + r.unit;
  if (*r.zero) m += std::string(" (0 = ") + r.zero + ")";
  return m;
}

std::string options_problem(const DeliveryOptions& o, const std::string& prefix) {
  for (const auto& [range, value] :
       {std::pair{param::kK, static_cast<double>(o.k)}, std::pair{param::kKw, o.kw},
        std::pair{param::kOffset, o.offset}, std::pair{param::kTimeLimit, o.time_limit}})
    if (std::string p = range_problem(range, value, prefix); !p.empty()) return p;
  return "";
}

std::string tolerance_problem(const GoalTolerance& t, bool has_heading, const std::string& prefix) {
  if (std::string p = range_problem(param::kTolerancePosition, t.position, prefix); !p.empty())
    return p;
  if (std::string p = range_problem(param::kToleranceHeading, t.heading, prefix); !p.empty())
    return p;
  if (t.coverage) {
    if (std::string p = range_problem(param::kCoverage, *t.coverage, prefix); !p.empty()) return p;
    if (!has_heading)
      return prefix + "coverage: needs a goal heading (x,y,theta): the outline is placed at a pose";
  }
  return "";
}

}  // namespace pushbench
