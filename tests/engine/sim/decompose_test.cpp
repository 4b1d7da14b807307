#include "engine/sim/decompose.h"

#include <gtest/gtest.h>

#include "engine/sim/world.h"
#include "tests/test_util.h"

namespace pushbench {
namespace {

TEST(Decompose, FixturesTileEveryAssetWithSmallConvexPieces) {
  const SceneDef scene = test::quiet_scene();
  for (const auto& name : test::asset_names("objects")) {
    const ObjectDef o = test::object(name);
    const World world(scene, o, scene.start);
    // Read back what Box2D holds, not what we meant to give it.
    const auto fixtures = world.object_fixtures();
    ASSERT_FALSE(fixtures.empty()) << name;
    double area = 0.0;
    for (const Polygon& f : fixtures) {
      EXPECT_LE(f.size(), 8u) << name;
      EXPECT_TRUE(is_convex(f)) << name;
      EXPECT_GT(signed_area(f), 0.0) << name;
      area += signed_area(f);
    }
    const double outline_area = signed_area(o.outline);
    EXPECT_NEAR(area, outline_area, 1e-3 * outline_area) << name;
  }
}

TEST(Decompose, ConvexPolygonWithManyVerticesIsFanSplit) {
  Polygon ngon;
  for (int i = 0; i < 40; ++i) ngon.push_back(unit(2 * kPi * i / 40) * 0.1);
  const auto pieces = convex_decompose(ngon, 8);
  EXPECT_GE(pieces.size(), 6u);
  double area = 0.0;
  for (const auto& p : pieces) {
    EXPECT_LE(p.size(), 8u);
    EXPECT_TRUE(is_convex(p));
    area += signed_area(p);
  }
  EXPECT_NEAR(area, signed_area(ngon), 1e-12);
}

}  // namespace
}  // namespace pushbench
