#include "engine/scene/random_object.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace pushbench {
namespace {

double across(const Polygon& poly) {
  double e = 0.0;
  for (Vec2 a : poly)
    for (Vec2 b : poly) e = std::max(e, norm(a - b));
  return e;
}

TEST(RandomObject, EveryObjectIsValidAndWithinTheSizes) {
  for (uint64_t seed : {1, 2, 99})
    for (int i = 0; i < 40; ++i) {
      const ObjectDef d = random_object(seed, i);
      EXPECT_TRUE(validate(d, "").empty()) << "seed " << seed << " object " << i;
      const double e = across(d.outline);
      EXPECT_GE(e, 0.10 - 1e-9);
      EXPECT_LE(e, 0.25 + 1e-9);
      EXPECT_GE(static_cast<int>(d.outline.size()), 6);
      EXPECT_LE(static_cast<int>(d.outline.size()), 12);
      ASSERT_EQ(d.mass_distribution.size(), 1u);
      EXPECT_TRUE(contains(d.outline, d.mass_distribution[0].at));
      EXPECT_TRUE(contains(d.outline, d.marker.at));
    }
}

TEST(RandomObject, TheSameSeedAndIndexGiveTheSameObject) {
  const ObjectDef a = random_object(7, 3), b = random_object(7, 3);
  ASSERT_EQ(a.outline.size(), b.outline.size());
  for (size_t i = 0; i < a.outline.size(); ++i) EXPECT_EQ(a.outline[i], b.outline[i]);
  EXPECT_EQ(a.marker.at, b.marker.at);
  EXPECT_EQ(a.mass, b.mass);
  EXPECT_EQ(a.name, "unseen-03");
  // Another index or another seed: another object.
  EXPECT_NE(random_object(7, 4).outline.front(), a.outline.front());
  EXPECT_NE(random_object(8, 3).outline.front(), a.outline.front());
}

}  // namespace
}  // namespace pushbench
