// Inside the session: numbers into the job log's lines.
#pragma once

#include <cstdio>
#include <string>

namespace pushbench {

template <typename... A>
std::string fmt(const char* f, A... a) {
  char buf[128];
  std::snprintf(buf, sizeof buf, f, a...);
  return buf;
}

}  // namespace pushbench
