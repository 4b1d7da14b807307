// The user's parameters of the engine's jobs and their ranges: one table and one set of messages
// for the command line, the session and the command socket alike.
#pragma once

#include <optional>
#include <string>

namespace pushbench {

/// A parameter's range, as the user sees it.
struct ParamRange {
  const char* name;      // as the API spells it; the command line adds "--"
  double lo, hi;         // bounds (the parameter's unit)
  bool lo_open = false;  // lo itself is outside the range
  const char* unit = "";
  const char* zero = "";  // what 0 means, where it means something
};

namespace param {
inline constexpr ParamRange kK{"k", 1, 15};  // regression neighbours (a whole number)
inline constexpr ParamRange kKw{"kw", 0, 0.5, true, "m"};
inline constexpr ParamRange kOffset{"offset", 0,   0.5,
                                    false,    "m", "the 90th percentile of the strategy's |s|"};
inline constexpr ParamRange kTimeLimit{"time-limit", 0, 86400, true, "s"};
inline constexpr ParamRange kSamples{"samples", 1, 1000000};  // a whole number
// An active strategy's initial samples in a sweep (a whole number).
inline constexpr ParamRange kActiveSamples{"active-samples", 0, 1000000, false, "", "--samples"};
inline constexpr ParamRange kSpeed{"speed", 0.1, 1000, false, "simulated s per wall s"};
// A goal's tolerances: the marker's distance, the heading, the coverage of the outline.
inline constexpr ParamRange kTolerancePosition{"tolerance", 0, 1, true, "m (the position's)"};
inline constexpr ParamRange kToleranceHeading{"tolerance", 0, 180, true, "degrees (the heading's)"};
inline constexpr ParamRange kCoverage{"coverage", 0, 1, true};
}  // namespace param

/// "" when `value` lies in `range`; else "PREFIXNAME: must be in [lo, hi] UNIT (0 = ZERO)", with
/// `prefix` "--" on the command line. NaN is outside every range.
std::string range_problem(const ParamRange& range, double value, const std::string& prefix = "");

/// What a user chooses for a delivery.
struct DeliveryOptions {
  int k = 5;                  // regression neighbours
  double kw = 0.018;          // kernel width Kw (m)
  double offset = 0.0;        // |s| of the query (m); 0 = the 90th percentile of the strategy's |s|
  double time_limit = 480.0;  // simulated s (the paper's 8 minutes)
};
/// The first field of `o` out of its range, as range_problem says it; "" when all are in range.
std::string options_problem(const DeliveryOptions& o, const std::string& prefix = "");

/// How near its goal a delivery must end: by default the paper's rule, the marker within 2.2 cm
/// and, with a goal heading, the heading within 10 degrees. With a coverage, success is the
/// object covering at least that share of its outline placed at the goal pose instead.
struct GoalTolerance {
  double position = 0.022;         // m
  double heading = 10.0;           // degrees
  std::optional<double> coverage;  // in (0, 1]; none: judged by position and heading
  bool paper() const { return position == 0.022 && heading == 10.0 && !coverage; }
};

/// "" when `t` is in its ranges and has what it needs (a coverage needs a goal heading); else
/// what is wrong, named as `prefix` + the field ("--tolerance", "--coverage").
std::string tolerance_problem(const GoalTolerance& t, bool has_heading,
                              const std::string& prefix = "");

}  // namespace pushbench
