// Still images that look like photographs rather than our renderer's frames: printed tags seen
// at an angle (perspective warp with bilinear resampling), uneven light, gamma, blur, sensor
// noise and JPEG compression. The detector (as `pushbench track IMAGE` runs it) must find them,
// with corners within a pixel of where the warp put them, in the library's pixel convention
// (pixel boundaries on integers: the top-left pixel's centre is at 0.5, 0.5).
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "camera/video_source.h"
#include "engine/tracking/tag_detector.h"

namespace pushbench::camera {
namespace {

struct PrintedTag {
  int id;
  double cell_px;                  // size of one cell on the sheet (px)
  std::vector<cv::Point2f> photo;  // where the sheet's corners land in the photo (px)
};

/// A sheet with the tag and a white margin, warped into `photo`; returns the black square's
/// corners in the photo in the library's corner order and pixel convention.
std::array<Vec2, 4> paste(cv::Mat& photo, const PrintedTag& t) {
  const TagPattern p = tag_pattern("tag36h11", t.id);
  const int margin = 2;  // extra white cells around the tag's own white ring
  const int cells = p.width + 2 * margin;
  const int side = static_cast<int>(cells * t.cell_px);
  cv::Mat sheet(side, side, CV_8U, cv::Scalar(230));
  for (int y = 0; y < p.width; ++y)
    for (int x = 0; x < p.width; ++x)
      if (!p.cells[y * p.width + x])
        cv::rectangle(sheet,
                      cv::Rect(int((x + margin) * t.cell_px), int((y + margin) * t.cell_px),
                               int(t.cell_px), int(t.cell_px)),
                      cv::Scalar(30), cv::FILLED);
  // OpenCV's warp puts pixel centres on integers; the library puts pixel boundaries there.
  const std::vector<cv::Point2f> sheet_corners{
      {-0.5f, -0.5f}, {side - 0.5f, -0.5f}, {side - 0.5f, side - 0.5f}, {-0.5f, side - 0.5f}};
  std::vector<cv::Point2f> to;
  for (const auto& q : t.photo) to.push_back(q - cv::Point2f(0.5f, 0.5f));
  const cv::Mat M = cv::getPerspectiveTransform(sheet_corners, to);
  cv::Mat mask(side, side, CV_8U, cv::Scalar(255)), warped, wmask;
  cv::warpPerspective(sheet, warped, M, photo.size(), cv::INTER_LINEAR);
  cv::warpPerspective(mask, wmask, M, photo.size(), cv::INTER_LINEAR);
  cv::Mat blend;
  photo.convertTo(blend, CV_32F);
  cv::Mat w, a;
  wmask.convertTo(a, CV_32F, 1.0 / 255);
  warped.convertTo(w, CV_32F);
  blend = blend.mul(1.0 - a) + w.mul(a);
  blend.convertTo(photo, CV_8U);
  // The black square's corners, library order: with y down in the image, (-1,+1), (+1,+1),
  // (+1,-1), (-1,-1) of the tag frame, i.e. bottom-left, bottom-right, top-right, top-left.
  const double b0 = (margin + 1) * t.cell_px, b1 = (margin + p.width - 1) * t.cell_px;
  std::array<Vec2, 4> out;
  const cv::Point2d src[4] = {{b0, b1}, {b1, b1}, {b1, b0}, {b0, b0}};
  for (int k = 0; k < 4; ++k) {
    std::vector<cv::Point2d> in{src[k] - cv::Point2d(0.5, 0.5)}, res;
    cv::perspectiveTransform(in, res, M);
    out[k] = {res[0].x + 0.5, res[0].y + 0.5};
  }
  return out;
}

TEST(Photo, TagsInAPhotographLikeImageAreFoundWithTheirCorners) {
  cv::Mat photo(960, 1280, CV_8U);
  // A desk: a smooth gradient with some texture.
  cv::RNG rng(4);
  for (int y = 0; y < photo.rows; ++y)
    for (int x = 0; x < photo.cols; ++x)
      photo.at<uint8_t>(y, x) =
          cv::saturate_cast<uint8_t>(90 + 40.0 * x / photo.cols + 20 * std::sin(y * 0.05));
  const std::vector<PrintedTag> tags{
      {7, 14.0, {{300, 220}, {620, 260}, {600, 600}, {260, 540}}},    // large, tilted and rotated
      {23, 5.0, {{820, 560}, {930, 585}, {915, 690}, {810, 660}}},    // small: about 75 px across
      {101, 9.0, {{880, 140}, {1150, 200}, {1110, 330}, {860, 250}}}  // strongly foreshortened
  };
  std::vector<std::array<Vec2, 4>> truth;
  for (const PrintedTag& t : tags) truth.push_back(paste(photo, t));
  // Uneven light and gamma, lens blur, sensor noise, then JPEG at quality 75.
  cv::Mat f;
  photo.convertTo(f, CV_32F, 1.0 / 255);
  for (int y = 0; y < f.rows; ++y)
    for (int x = 0; x < f.cols; ++x) {
      const double light = 1.05 - 0.45 * (std::hypot(x - 400.0, y - 300.0) / 1200.0);
      f.at<float>(y, x) = static_cast<float>(std::pow(f.at<float>(y, x) * light, 0.85));
    }
  cv::GaussianBlur(f, f, cv::Size(0, 0), 1.0);
  cv::Mat noise(f.size(), CV_32F);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, 3.0 / 255);
  f += noise;
  f.convertTo(photo, CV_8U, 255.0);
  const std::string path =
      (std::filesystem::temp_directory_path() / "pushbench_photo_test.jpg").string();
  ASSERT_TRUE(cv::imwrite(path, photo, {cv::IMWRITE_JPEG_QUALITY, 75}));

  TagDetector det;  // the library's defaults, as `pushbench track IMAGE` uses them
  const std::vector<TagDetection> found = det.detect(camera::read_gray(path));
  ASSERT_EQ(found.size(), tags.size());
  for (size_t i = 0; i < tags.size(); ++i) {
    const TagDetection* d = nullptr;
    for (const auto& x : found)
      if (x.id == tags[i].id) d = &x;
    ASSERT_NE(d, nullptr) << "tag " << tags[i].id << " not found";
    double worst = 0.0;
    for (int k = 0; k < 4; ++k) worst = std::max(worst, norm(d->corners[k] - truth[i][k]));
    std::printf("tag %d: margin %.1f, worst corner error %.2f px\n", d->id, d->margin, worst);
    EXPECT_LT(worst, 1.0) << "tag " << d->id;
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace pushbench::camera
