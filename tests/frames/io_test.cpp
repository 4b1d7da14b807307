// PNG files, image comparison, video sinks and the SVG writer.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/videoio.hpp>

#include "draw/svg.h"
#include "engine/core/error.h"
#include "media/image_io.h"
#include "media/sink.h"
#include "tests/frames/render_test_util.h"

namespace pushbench::render {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("pushbench-render-test-" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d / name;
}

draw::Image gradient(int w, int h) {
  draw::Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      uint8_t* p = img.pixel(x, y);
      p[0] = static_cast<uint8_t>(x * 255 / w), p[1] = static_cast<uint8_t>(y * 255 / h), p[2] = 77,
      p[3] = 255;
    }
  return img;
}

TEST(ImageIo, PngRoundTripIsExactAndCarriesTheDpi) {
  const draw::Image img = gradient(64, 48);
  const fs::path p = scratch("round.png");
  media::write_png(p.string(), img, 300.0);
  const draw::Image back = media::read_image(p.string());
  EXPECT_EQ(media::image_hash(back), media::image_hash(img));
  // pHYs: 300 dpi = 11811 pixels per metre on both axes, unit metre.
  std::ifstream f(p, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(f)), {});
  const size_t at = bytes.find("pHYs");
  ASSERT_NE(at, std::string::npos);
  auto u32 = [&](size_t i) {
    return (uint32_t(uint8_t(bytes[i])) << 24) | (uint32_t(uint8_t(bytes[i + 1])) << 16) |
           (uint32_t(uint8_t(bytes[i + 2])) << 8) | uint32_t(uint8_t(bytes[i + 3]));
  };
  EXPECT_EQ(u32(at + 4), 11811u);
  EXPECT_EQ(u32(at + 8), 11811u);
  EXPECT_EQ(bytes[at + 12], 1);
}

TEST(ImageIo, UnreadableImagesAreInputErrorsNamingThePath) {
  const fs::path junk = scratch("junk.png");
  std::ofstream(junk) << "not a png";
  for (const std::string& path : {junk.string(), scratch("missing.png").string()}) {
    try {
      media::read_image(path);
      FAIL() << path;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
}

TEST(ImageIo, UnwritablePathIsAnInputErrorAndLeavesNothing) {
  EXPECT_THROW(media::write_png("/proc/pushbench-cannot-write.png", gradient(8, 8)), InputError);
  EXPECT_FALSE(fs::exists("/proc/pushbench-cannot-write.png"));
}

TEST(ImageIo, CompareCountsPixelsAboveTheThreshold) {
  const draw::Image a = gradient(100, 10);
  draw::Image b = a;
  for (int x = 0; x < 7; ++x)
    b.pixel(x, 3)[1] = static_cast<uint8_t>(b.pixel(x, 3)[1] + 9);  // 7 px by 9 levels
  b.pixel(50, 5)[0] = static_cast<uint8_t>(b.pixel(50, 5)[0] + 4);  // 1 px by 4 levels
  const media::ImageDiff d = media::compare_images(b, a, 5);
  EXPECT_TRUE(d.same_size);
  EXPECT_EQ(d.differing, 7);
  EXPECT_EQ(d.max_delta, 9);
  EXPECT_NEAR(d.fraction(), 7.0 / 1000.0, 1e-12);
  EXPECT_EQ(d.diff.pixel(3, 3)[0], 255);
  EXPECT_EQ(d.diff.pixel(3, 3)[1], 0);
  EXPECT_FALSE(media::compare_images(gradient(10, 10), a, 5).same_size);
}

int frames_in(const fs::path& p) {
  cv::VideoCapture cap(p.string());
  int n = 0;
  for (cv::Mat m; cap.read(m);) ++n;
  return n;
}

TEST(Sink, VideoIsRenamedIntoPlaceOnlyWhenFinished) {
  ASSERT_TRUE(media::h264_available()) << "Debian's OpenCV should encode H.264 (avc1)";
  const fs::path p = scratch("clip.mp4");
  {
    auto s = media::make_video_sink(p.string(), 30.0);
    for (int i = 0; i < 12; ++i) s->write(gradient(161, 121));  // odd sizes are cropped to even
    EXPECT_FALSE(fs::exists(p)) << "no file under the final name before finish()";
    s->finish();
  }
  ASSERT_TRUE(fs::exists(p));
  EXPECT_EQ(frames_in(p), 12);
  for (const auto& e : fs::directory_iterator(p.parent_path()))
    EXPECT_EQ(e.path().filename().string().find(".part"), std::string::npos) << e.path();
}

TEST(Sink, AnAbandonedVideoLeavesNoFileBehind) {
  const fs::path p = scratch("abandoned.avi");
  {
    auto s = media::make_video_sink(p.string(), 30.0);
    s->write(gradient(64, 64));
  }  // destroyed without finish(): the run failed
  EXPECT_FALSE(fs::exists(p));
  for (const auto& e : fs::directory_iterator(p.parent_path()))
    EXPECT_EQ(e.path().filename().string().find("abandoned"), std::string::npos) << e.path();
}

TEST(Sink, BadVideoRequestsFailUpFrontWithClearErrors) {
  EXPECT_THROW(media::make_video_sink(scratch("x.mkv").string(), 30.0),
               InputError);  // unknown extension
  EXPECT_THROW(media::make_video_sink("/proc/nope/x.mp4", 30.0),
               InputError);  // unwritable directory
  try {
    media::make_video_sink(scratch("x.mp4").string(), 30.0, "ZZZZ");
    FAIL() << "a codec that does not exist opened";
  } catch (const draw::RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("ZZZZ"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(scratch("x.mp4")));
}

TEST(Sink, PngDirectoryGetsNumberedFrames) {
  const fs::path d = scratch("frames");
  auto s = media::make_png_sink(d.string());
  for (int i = 0; i < 3; ++i) s->write(gradient(20, 10));
  s->finish();
  EXPECT_TRUE(fs::exists(d / "frame_000000.png"));
  EXPECT_TRUE(fs::exists(d / "frame_000002.png"));
  EXPECT_FALSE(fs::exists(d / "frame_000003.png"));
  EXPECT_EQ(s->frames(), 3);
}

TEST(Svg, EveryPrimitiveBecomesOneElementAndTextIsEscaped) {
  draw::Canvas c;
  c.width = 300;
  c.height = 200;
  c.line({0, 0}, {10, 10}, {1, 2, 3, 255}, 2.0);
  c.polyline({{0, 0}, {5, 5}, {9, 1}}, {1, 2, 3, 128}, 1.0, true);
  c.fill({{0, 0}, {5, 0}, {5, 5}}, {9, 9, 9, 255});
  c.disc({50, 50}, 4.0, {200, 0, 0, 255}, {0, 0, 0, 255}, 1.0);
  c.text({20, 20}, "a < b & c", 12.0, {0, 0, 0, 255}, draw::Anchor::kEnd, true);
  const std::string svg = draw::to_svg(c, 100.0);
  auto count = [&](const std::string& needle) {
    int n = 0;
    for (size_t at = svg.find(needle); at != std::string::npos; at = svg.find(needle, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("<polyline "), 1);
  EXPECT_EQ(count("<polygon "), 2);  // the closed stroke and the fill
  EXPECT_EQ(count("<circle "), 1);
  EXPECT_EQ(count("<text "), 1);
  EXPECT_NE(svg.find("a &lt; b &amp; c"), std::string::npos);
  EXPECT_NE(svg.find("text-anchor=\"end\""), std::string::npos);
  EXPECT_NE(svg.find("rotate(-90"), std::string::npos);
  EXPECT_NE(svg.find("width=\"3.00in\""), std::string::npos);
  EXPECT_NE(svg.find("stroke-opacity=\"0.50\""), std::string::npos);
}

}  // namespace
}  // namespace pushbench::render
