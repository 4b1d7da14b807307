// Wall-clock time stamps for file metadata (never for results: those run on simulated time).
#pragma once

#include <ctime>
#include <string>

namespace pushbench {

/// Now as ISO 8601 UTC, "2026-12-16T19:45:00Z".
inline std::string utc_now() {
  char buf[32];
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace pushbench
