#include "engine/core/stats.h"

#include <gtest/gtest.h>

namespace pushbench {
namespace {

TEST(Quantile, TheValueAtTheFloorOfQTimesNInOrder) {
  const std::vector<double> v = {5, 1, 4, 2, 3};  // in order: 1 2 3 4 5
  EXPECT_EQ(quantile(v, 0.0), 1);
  EXPECT_EQ(quantile(v, 0.5), 3);             // index 2
  EXPECT_EQ(quantile(v, 0.9), 5);             // index 4
  EXPECT_EQ(quantile(v, 0.79), 4);            // index 3
  EXPECT_EQ(quantile(v, 1.0), 5);             // clamped to the last
  EXPECT_EQ(quantile({1, 2, 3, 4}, 0.5), 3);  // the upper median of an even count
  EXPECT_EQ(quantile(v, -1.0), 1);            // q clamped to [0, 1]
  EXPECT_EQ(quantile(v, 7.0), 5);
  EXPECT_EQ(quantile({}, 0.5), 0.0);
}

}  // namespace
}  // namespace pushbench
