// What a fuzz target made of one input ("accepted", "rejected", "status 404", ...), for the
// corpus replay to hold against the outcomes recorded for the committed corpus: without
// sanitizers a changed outcome fails the replay, not only a crash.
#pragma once

#include <string>

namespace pushbench::fuzz {

inline std::string& outcome() {
  static std::string o;
  return o;
}
inline void report(const std::string& what) { outcome() += (outcome().empty() ? "" : " ") + what; }

}  // namespace pushbench::fuzz
