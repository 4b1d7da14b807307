#include "engine/scene/random_object.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "engine/core/error.h"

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

TEST(RandomObject, AScaledCopyScalesItsOutlineMassAndMarkerPlace) {
  ObjectDef box;
  box.name = "box";
  box.outline = {{-0.1, -0.05}, {0.1, -0.05}, {0.1, 0.05}, {-0.1, 0.05}};
  box.mass = 0.4;
  box.mass_distribution = {{{0.05, 0.0}, 0.02, 2.0}};
  box.marker.at = {0.02, 0.01};
  box.marker.size = 0.05;
  const ObjectDef big = scaled_object(box, 1.25);
  EXPECT_EQ(big.name, "box-x1.25");
  EXPECT_NEAR(big.outline[2].x, 0.125, 1e-12);
  EXPECT_NEAR(big.mass, 0.4 * 1.5625, 1e-12);
  EXPECT_NEAR(big.mass_distribution[0].at.x, 0.0625, 1e-12);
  EXPECT_NEAR(big.mass_distribution[0].radius, 0.025, 1e-12);
  EXPECT_NEAR(big.marker.at.x, 0.025, 1e-12);
  EXPECT_DOUBLE_EQ(big.marker.size, 0.05);  // the same tag
  // At 0.5 the 5 cm tag no longer fits the 5 cm wide box: it is scaled with the copy.
  EXPECT_DOUBLE_EQ(scaled_object(box, 0.5).marker.size, 0.025);
  EXPECT_THROW(scaled_object(box, 0.0), InputError);
  EXPECT_THROW(scaled_object(box, 0.1), InputError);  // below [0.2, 5]
}

}  // namespace
}  // namespace pushbench
