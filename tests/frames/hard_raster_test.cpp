// The camera's CPU filler: exact coverage on hand-made shapes, the same pixels as the GL
// rasterizer on a camera frame, and region renders equal to the same part of a whole frame.
#include "draw/hard_raster.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "camera/sim_camera.h"
#include "tests/frames/render_test_util.h"

namespace pushbench::render {
namespace {

draw::Canvas blank(int w, int h) {
  draw::Canvas c;
  c.width = w;
  c.height = h;
  c.background = {10, 10, 10, 255};
  return c;
}

long count(const std::vector<uint8_t>& g, uint8_t v) { return std::count(g.begin(), g.end(), v); }

TEST(HardRaster, AxisAlignedSquareCoversExactlyItsPixels) {
  draw::Canvas c = blank(40, 30);
  c.fill({{10, 5}, {20, 5}, {20, 15}, {10, 15}}, {200, 200, 200, 255}, false);
  std::vector<uint8_t> g;
  draw::draw_hard(c, g);
  EXPECT_EQ(count(g, 200), 100);
  EXPECT_EQ(g[5 * 40 + 10], 200);  // top-left pixel is inside
  EXPECT_EQ(g[15 * 40 + 10], 10);  // the row below the bottom edge is not
  EXPECT_EQ(g[5 * 40 + 20], 10);   // nor the column right of the right edge
}

TEST(HardRaster, ConcaveShapesAndClippingKeepTheirArea) {
  draw::Canvas c = blank(50, 50);
  // An L: 20x20 square minus its 10x10 top-right quarter, then a square half outside.
  c.fill({{0, 0}, {10, 0}, {10, 10}, {20, 10}, {20, 20}, {0, 20}}, {100, 0, 0, 255}, false);
  c.fill({{40, 40}, {60, 40}, {60, 60}, {40, 60}}, {150, 0, 0, 255}, false);
  // A triangle: half of a 20x20 square, within rounding along its diagonal.
  c.fill({{25, 0}, {45, 0}, {25, 20}}, {220, 0, 0, 255}, false);
  std::vector<uint8_t> g;
  draw::draw_hard(c, g);
  EXPECT_EQ(count(g, 100), 300);
  EXPECT_EQ(count(g, 150), 100);
  EXPECT_NEAR(count(g, 220), 200, 20);
}

TEST(HardRaster, FarAndNonFinitePointsDoNotOverflow) {
  draw::Canvas c = blank(20, 20);
  c.fill({{-1e12, -1e12}, {1e12, -1e12}, {1e12, 1e12}, {-1e12, 1e12}}, {50, 0, 0, 255},
         false);                                                        // covers all
  c.fill({{0, 0}, {std::nan(""), 5}, {5, 5}}, {60, 0, 0, 255}, false);  // skipped
  std::vector<uint8_t> g;
  draw::draw_hard(c, g);
  EXPECT_EQ(count(g, 50), 400);
}

TEST(HardRaster, RefusesWhatItCannotDraw) {
  draw::Canvas c = blank(10, 10);
  c.fill({{0, 0}, {5, 0}, {5, 5}}, {1, 1, 1, 255}, true);  // anti-aliased
  std::vector<uint8_t> g;
  EXPECT_THROW(draw::draw_hard(c, g), draw::RenderError);
  draw::Canvas d = blank(10, 10);
  d.line({0, 0}, {5, 5}, {1, 1, 1, 255});
  EXPECT_THROW(draw::draw_hard(d, g), draw::RenderError);
}

TEST(HardRaster, MatchesTheGlRasterizerOnACameraFrame) {
  const SceneDef scene = test::scene("fig10");
  const ObjectDef obj = test::object("L-shape");
  World w(scene, obj, {{{-0.2, 0.1}, 0.3}, {-0.45, 0.1}, 0.0});
  SceneView v = make_world_view(w);
  v.activity.has_goal = true;
  v.activity.goal = scene.goal;
  camera::CameraRenderer cam(scene.camera);
  const draw::Canvas c = cam.draw(v);
  std::vector<uint8_t> cpu;
  draw::draw_hard(c, cpu);
  const draw::Image gl = test::rasterizer().draw(c);
  ASSERT_EQ(gl.width, c.width);
  ASSERT_EQ(gl.height, c.height);
  long differ = 0;
  for (size_t i = 0; i < cpu.size(); ++i) differ += cpu[i] != gl.rgba[4 * i];
  // Only edge pixels may be decided differently (GL snaps vertices to 1/256 px).
  EXPECT_LT(static_cast<double>(differ) / cpu.size(), 0.002)
      << differ << " of " << cpu.size() << " pixels differ";
}

TEST(HardRaster, ARegionRenderEqualsThatPartOfTheWholeFrame) {
  SceneDef scene = test::scene("fig10");
  scene.camera.noise = 0.0;  // noise is drawn per render; everything else must agree exactly
  const ObjectDef obj = test::object("L-shape");
  World w(scene, obj, scene.start_named("A"));
  SceneView v = make_world_view(w);
  v.activity.has_goal = true;
  v.activity.goal = scene.goal;
  camera::CameraRenderer cam(scene.camera);
  GrayImage whole, part;
  cam.render(v, 0.0, whole);
  const Vec2 c = cam.model().project(v.robot_marker.X_WM.p);
  const PixelRect r{int(c.x) - 22, int(c.y) - 22, int(c.x) + 22, int(c.y) + 22};
  cam.render_regions(v, 0.0, part, {}, {r});
  long differ = 0;
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x)
      differ += whole.pixels[y * whole.width + x] != part.pixels[y * part.width + x];
  EXPECT_EQ(differ, 0);
}

}  // namespace
}  // namespace pushbench::render
