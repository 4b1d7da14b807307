#include "engine/core/stats.h"

#include <algorithm>

namespace pushbench {

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  const size_t i =
      std::min(values.size() - 1, static_cast<size_t>(std::clamp(q, 0.0, 1.0) * values.size()));
  std::nth_element(values.begin(), values.begin() + static_cast<long>(i), values.end());
  return values[i];
}

}  // namespace pushbench
