// The rasterizer draws what the canvas says, where it says, on both GL backends.
#include <gtest/gtest.h>

#include "media/image_io.h"
#include "tests/frames/render_test_util.h"

namespace pushbench::render {
namespace {

using test::ink_pixels;
using test::near_colour;
using test::rasterizer;

const testing::Environment* const kClose =
    testing::AddGlobalTestEnvironment(new test::CloseRasterizers);

constexpr draw::Rgba kWhite{255, 255, 255, 255};
constexpr draw::Rgba kRed{220, 20, 20, 255};

TEST(Raster, FilledRectangleCoversExactlyItsPixels) {
  draw::Canvas c;
  c.width = 200;
  c.height = 100;
  c.rect({50, 20}, {150, 60}, kRed);
  const draw::Image img = rasterizer().draw(c);
  ASSERT_EQ(img.width, 200);
  ASSERT_EQ(img.height, 100);
  EXPECT_TRUE(near_colour(img.pixel(100, 40), kRed, 2));    // inside
  EXPECT_TRUE(near_colour(img.pixel(52, 22), kRed, 2));     // just inside a corner
  EXPECT_TRUE(near_colour(img.pixel(47, 40), kWhite, 2));   // outside, left
  EXPECT_TRUE(near_colour(img.pixel(100, 64), kWhite, 2));  // outside, below: y runs down
  // Coverage-weighted area (edge pixels count by how red they are): the anti-aliasing fringe
  // may add at most half a pixel on every side, 101 x 41 px.
  double area = 0.0;
  for (int y = 0; y < 100; ++y)
    for (int x = 0; x < 200; ++x) area += (255.0 - img.pixel(x, y)[1]) / (255.0 - kRed.g);
  EXPECT_GE(area, 100 * 40 - 5);
  EXPECT_LE(area, 101 * 41 + 5);
}

TEST(Raster, ConcavePolygonLeavesItsNotchEmpty) {
  draw::Canvas c;
  c.width = 120;
  c.height = 120;
  // An L: the top-right quarter of the square is the notch.
  c.fill({{10, 10}, {50, 10}, {50, 60}, {110, 60}, {110, 110}, {10, 110}}, kRed);
  const draw::Image img = rasterizer().draw(c);
  EXPECT_TRUE(near_colour(img.pixel(30, 30), kRed, 2));    // vertical arm
  EXPECT_TRUE(near_colour(img.pixel(90, 90), kRed, 2));    // horizontal arm
  EXPECT_TRUE(near_colour(img.pixel(85, 30), kWhite, 2));  // notch
}

TEST(Raster, TextIsDrawnWithTheTrueTypeFontAndAnchored) {
  draw::Canvas c;
  c.width = 400;
  c.height = 200;
  c.text({200, 60}, "Scale 10 cm", 28.0, {0, 0, 0, 255}, draw::Anchor::kMiddle);
  c.text({40, 190}, "vertical", 20.0, {0, 0, 0, 255}, draw::Anchor::kStart, true);
  const draw::Image img = rasterizer().draw(c);
  const double w = text_width("Scale 10 cm", 28.0);
  EXPECT_GT(w, 100.0);  // a real font at 28 px, not the 13 px bitmap font
  // Ink sits around the anchor: centred horizontally, above the baseline.
  const long left = ink_pixels(img, int(200 - w / 2) - 2, 30, 200, 62, kWhite);
  const long right = ink_pixels(img, 200, 30, int(200 + w / 2) + 2, 62, kWhite);
  EXPECT_GT(left, 80);
  EXPECT_GT(right, 80);
  EXPECT_LT(std::abs(left - right), 0.5 * (left + right));
  EXPECT_EQ(ink_pixels(img, 0, 0, 400, 28, kWhite), 0) << "nothing far above the text";
  // Vertical text runs upward from its anchor: a tall, narrow box.
  const long tall = ink_pixels(img, 20, 100, 45, 192, kWhite);
  EXPECT_GT(tall, 80);
  EXPECT_EQ(ink_pixels(img, 60, 150, 400, 200, kWhite), 0);
}

TEST(Raster, VerticalTextNearTheEdgeIsNotClippedBeforeRotation) {
  // Centred at x = 15, the unrotated text would start far left of the canvas.
  auto ink = [](double x) {
    draw::Canvas c;
    c.width = 300;
    c.height = 300;
    c.text({x, 150}, "success rate (%)", 18.0, {0, 0, 0, 255}, draw::Anchor::kMiddle, true);
    const draw::Image img = rasterizer().draw(c);
    return ink_pixels(img, 0, 0, img.width, img.height, kWhite);
  };
  const long edge = ink(15.0), middle = ink(150.0);
  EXPECT_GT(middle, 300);
  EXPECT_NEAR(edge, middle, 0.05 * middle);
}

TEST(Raster, BothBackendsDrawTheSameWorkbenchImage) {
  const SceneView v = test::pushed_view("L-shape", 4, 11);
  const draw::Canvas c = draw_workbench(v, {.width = 640, .height = 360, .ui = 0.5});
  const draw::Image a = rasterizer(GlBackend::kOsMesa).draw(c);
  const draw::Image b = rasterizer(GlBackend::kEgl).draw(c);
  const media::ImageDiff d = media::compare_images(a, b, 5);
  ASSERT_TRUE(d.same_size);
  EXPECT_LE(d.fraction(), 0.001) << d.differing << " pixels differ by more than 5/255";
  EXPECT_GT(ink_pixels(a, 0, 0, a.width, a.height, palette::kTable), 0.1 * a.width * a.height);
}

TEST(Raster, ManyVerticesSplitIntoDrawCommandsCorrectly) {
  // More than 65,536 vertices: ImGui's 16-bit indices need the vertex offsets honoured.
  draw::Canvas c;
  c.width = 300;
  c.height = 300;
  for (int i = 0; i < 4000; ++i) c.disc({10.0 + (i % 70) * 4, 10.0 + (i / 70) * 4.5}, 1.5, kRed);
  c.rect({0, 280}, {300, 300}, {0, 0, 255, 255});  // drawn last, after the split
  const draw::Image img = rasterizer().draw(c);
  EXPECT_TRUE(near_colour(img.pixel(150, 290), {0, 0, 255, 255}, 2));
  EXPECT_TRUE(near_colour(img.pixel(10, 10), kRed, 40));
}

TEST(Raster, BackendNamesParseAndBadNamesAreRejected) {
  EXPECT_EQ(parse_backend("egl", "--gl"), GlBackend::kEgl);
  EXPECT_EQ(parse_backend("osmesa", "--gl"), GlBackend::kOsMesa);
  try {
    parse_backend("vulkan", "--gl");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--gl"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("vulkan"), std::string::npos);
  }
}

}  // namespace
}  // namespace pushbench::render
