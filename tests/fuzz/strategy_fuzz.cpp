// libFuzzer target: the strategy CSV reader on any bytes. It may accept (then every row is
// finite, within a table's reach, and the text it writes reads back the same) or throw
// InputError; nothing else.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "engine/core/error.h"
#include "engine/core/limits.h"
#include "engine/strategy/strategy.h"
#include "fuzz_outcome.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace pushbench;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    std::string warning;
    const PushStrategy st = parse_strategy(text, "fuzz.csv", &warning);
    for (const PushSample& s : st.samples)
      for (double v : {s.p.x, s.p.y, s.r.x, s.r.y, s.s.x, s.s.y, s.dtheta})
        if (!std::isfinite(v) || std::abs(v) > kMaxTableDiagonal) std::abort();
    if (parse_strategy(format_strategy(st), "again.csv").samples != st.samples) std::abort();
    fuzz::report("accepted " + std::to_string(st.samples.size()) + " samples");
  } catch (const InputError&) {
    fuzz::report("rejected");
  }
  return 0;
}
