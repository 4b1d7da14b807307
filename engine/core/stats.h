// Order statistics: the one quantile rule every percentile of the workbench uses.
#pragma once

#include <vector>

namespace pushbench {

/// The q-quantile of `values` (q clamped to [0, 1]): the value at index min(n - 1, floor(q n))
/// of them in order; 0 when there are none. q = 0.5 is the median (the upper one of an even
/// count), q = 1 the largest.
double quantile(std::vector<double> values, double q);

}  // namespace pushbench
