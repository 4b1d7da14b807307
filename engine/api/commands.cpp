#include "engine/api/commands.h"

#include <optional>
#include <utility>

namespace pushbench {

const char* command_name(Command::Kind k) {
  switch (k) {
    case Command::Kind::kDeliver:
      return "deliver";
    case Command::Kind::kCollect:
      return "collect";
    case Command::Kind::kStop:
      return "stop";
    case Command::Kind::kReset:
      return "reset";
    case Command::Kind::kObject:
      return "object";
    case Command::Kind::kScene:
      return "scene";
    case Command::Kind::kStrategy:
      return "strategy";
    case Command::Kind::kParams:
      return "params";
  }
  return "?";
}

Reply validate(const Command& c) {
  using K = Command::Kind;
  auto bad = [](const ParamRange& r, double v) -> Reply {
    const std::string p = range_problem(r, v);
    if (p.empty()) return {};
    return {Reply::Code::kBadInput, p, r.name, 0};
  };
  switch (c.kind) {
    case K::kParams:
      for (const auto& [range, value] :
           {std::pair{&param::kK, c.k ? std::optional<double>(*c.k) : std::nullopt},
            std::pair{&param::kKw, c.kw}, std::pair{&param::kOffset, c.offset},
            std::pair{&param::kSpeed, c.speed}})
        if (value)
          if (Reply r = bad(*range, *value); !r.ok()) return r;
      return {};
    case K::kCollect:
      return bad(param::kSamples, c.samples);
    case K::kDeliver:
      if (c.method != "auto" && c.method != "learned" && c.method != "dipole" &&
          c.method != "planned")
        return {Reply::Code::kBadInput, "method: must be 'auto', 'learned', 'planned' or 'dipole'",
                "method", 0};
      if (c.goal_heading && c.method == "dipole")
        return {Reply::Code::kBadInput,
                "theta: a heading needs a learned method; the dipole field delivers a position "
                "only",
                "theta", 0};
      if (std::string p = tolerance_problem(c.tolerance, c.goal_heading.has_value()); !p.empty())
        return {Reply::Code::kBadInput, p, p.substr(0, p.find(':')), 0};
      if (c.time_limit) return bad(param::kTimeLimit, *c.time_limit);
      return {};
    default:
      return {};
  }
}

}  // namespace pushbench
