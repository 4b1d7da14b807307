// A real photograph: ViSP's AprilTag.pgm (Debian package visp-images-data), twelve tag36h11
// tags printed on a sheet on a desk, seen obliquely by a webcam, with ViSP's reference corners
// (ground_truth_detection.txt). The detector, as `pushbench track IMAGE` and `--camera FILE`
// run it, must find exactly those tags at those corners, also after JPEG compression, darker
// light and as frames of a video.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "camera/video_source.h"
#include "engine/tracking/apriltag_tracker.h"
#include "engine/tracking/calibrate.h"
#include "engine/tracking/tag_detector.h"
#include "media/image_io.h"
#include "media/sink.h"

namespace pushbench::camera {
namespace {

namespace fs = std::filesystem;

const fs::path kDir = fs::path(PUSHBENCH_VISP_IMAGES) / "AprilTag";

using Corners = std::array<Vec2, 4>;

/// ViSP's reference: "36h11_id:_N" then four lines "row column" (px, library order).
std::map<int, Corners> reference() {
  std::ifstream in(kDir / "ground_truth_detection.txt");
  std::map<int, Corners> out;
  std::string label;
  while (in >> label) {
    const int id = std::stoi(label.substr(label.rfind('_') + 1));
    Corners c;
    for (Vec2& p : c) in >> p.y >> p.x;
    out[id] = c;
  }
  return out;
}

/// The tags' places on the sheet, from ViSP's poses (ground_truth_pose.txt: camera-frame
/// translation (m) and theta-u rotation of each tag, 53 mm tags): centres and headings in a
/// frame of the sheet's plane (origin at their mean, x along tag 12's x axis, z to the camera).
std::map<int, KnownMarker> sheet_layout() {
  struct V3 {
    double x, y, z;
    V3 operator-(const V3& o) const { return {x - o.x, y - o.y, z - o.z}; }
    V3 operator*(double k) const { return {x * k, y * k, z * k}; }
    double dot(const V3& o) const { return x * o.x + y * o.y + z * o.z; }
    V3 cross(const V3& o) const {
      return {y * o.z - z * o.y, z * o.x - x * o.z, x * o.y - y * o.x};
    }
    V3 unit() const { return *this * (1.0 / std::sqrt(dot(*this))); }
  };
  std::ifstream in(kDir / "ground_truth_pose.txt");
  std::map<int, std::pair<V3, V3>> tag;  // id -> (centre, x axis), camera frame
  V3 normal{0, 0, 0}, mean{0, 0, 0};
  std::string label;
  while (in >> label) {
    V3 t, u;
    in >> t.x >> t.y >> t.z >> u.x >> u.y >> u.z;
    // Rodrigues: the rotation's first and third columns (the tag's x axis and normal).
    const double th = std::sqrt(u.dot(u));
    const V3 k = u * (1.0 / th);
    const double c = std::cos(th), s = std::sin(th), C = 1 - c;
    const V3 xaxis{c + k.x * k.x * C, k.y * k.x * C + k.z * s, k.z * k.x * C - k.y * s};
    const V3 zaxis{k.x * k.z * C + k.y * s, k.y * k.z * C - k.x * s, c + k.z * k.z * C};
    tag[std::stoi(label.substr(label.rfind('_') + 1))] = {t, xaxis};
    normal = {normal.x + zaxis.x, normal.y + zaxis.y, normal.z + zaxis.z};
    mean = {mean.x + t.x, mean.y + t.y, mean.z + t.z};
  }
  mean = mean * (1.0 / tag.size());
  normal = normal.unit();
  if (normal.dot(mean) > 0) normal = normal * -1.0;  // toward the camera, as the table's z
  const V3 x12 = tag.at(12).second;
  const V3 e1 = (x12 - normal * x12.dot(normal)).unit(), e2 = normal.cross(e1);
  std::map<int, KnownMarker> out;
  for (const auto& [id, tx] : tag) {
    const V3 d = tx.first - mean;
    out[id] = {id, {d.dot(e1), d.dot(e2)}, std::atan2(tx.second.dot(e2), tx.second.dot(e1)), 0.053};
  }
  return out;
}

class RealPhoto : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(fs::is_regular_file(kDir / "AprilTag.pgm"))
        << kDir
        << ": missing; the Debian package visp-images-data provides it (scripts/install-deps.sh)";
    ref_ = reference();
    ASSERT_EQ(ref_.size(), 12u)
        << "ground_truth_detection.txt: expected the 12 tags of the photograph";
  }

  /// Every reference tag found once, nothing else; returns the worst corner error (px).
  double check(const std::vector<TagDetection>& found, Vec2 shift = {0, 0}) {
    std::map<int, int> seen;
    double worst = 0.0;
    for (const TagDetection& d : found) {
      ++seen[d.id];
      const auto it = ref_.find(d.id);
      if (it == ref_.end()) {
        ADD_FAILURE() << "tag " << d.id << " is not in the photograph";
        continue;
      }
      for (int k = 0; k < 4; ++k)
        worst = std::max(worst, norm(d.corners[k] - (it->second[k] - shift)));
    }
    for (const auto& [id, c] : ref_) EXPECT_EQ(seen[id], 1) << "tag " << id;
    return worst;
  }

  std::map<int, Corners> ref_;
};

TEST_F(RealPhoto, EveryTagIsFoundAtTheReferenceCorners) {
  TagDetector det;  // the library's defaults, as `pushbench track IMAGE` uses them
  const double worst = check(det.detect(camera::read_gray((kDir / "AprilTag.pgm").string())));
  std::printf("worst corner error against ViSP's reference: %.3f px\n", worst);
  EXPECT_LT(worst, 0.25);
}

// A still image has no frame budget, so `track IMAGE` detects at full resolution: the same
// photograph, shrunk until its tags are ~SIDE px across, loses tags at the library's
// decimation of 2 that full resolution still finds.
TEST_F(RealPhoto, SmallTagsAreFoundAtFullResolutionNotAtDecimateTwo) {
  const cv::Mat photo = cv::imread((kDir / "AprilTag.pgm").string(), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(photo.empty());
  cv::Mat small;
  cv::resize(photo, small, {}, 0.4, 0.4, cv::INTER_AREA);  // tags ~25 px across
  const fs::path path = fs::temp_directory_path() / "pushbench_small_tags.png";
  ASSERT_TRUE(cv::imwrite(path.string(), small));
  const GrayImage g = camera::read_gray(path.string());
  fs::remove(path);
  TagDetector full;  // `pushbench track IMAGE`'s default
  ASSERT_EQ(full.options().decimate, 1.0f);
  std::set<int> ids;
  for (const TagDetection& d : full.detect(g)) ids.insert(d.id);
  EXPECT_EQ(ids.size(), 12u);
  EXPECT_EQ(*ids.begin(), 8);
  EXPECT_EQ(*ids.rbegin(), 19);
  DetectorOptions d2;
  d2.decimate = 2.0f;  // `--decimate 2`, the library's own default
  TagDetector half(d2);
  const size_t at_half = half.detect(g).size();
  std::printf("tags ~25 px: full resolution %zu of 12, decimate 2 %zu\n", ids.size(), at_half);
  EXPECT_LE(at_half, 8u);
}

// The size check reads headers only; it must read the same size the decoder will.
TEST(ImageHeader, SizeIsReadWithoutDecodingInEveryFormatChecked) {
  const cv::Mat img(37, 53, CV_8UC3, cv::Scalar(10, 200, 90));
  for (const char* ext : {".png", ".jpg", ".pgm", ".ppm", ".bmp"}) {
    const fs::path path = fs::temp_directory_path() / (std::string("pushbench_header") + ext);
    cv::Mat out = img;
    if (std::string(ext) == ".pgm") cv::cvtColor(img, out, cv::COLOR_BGR2GRAY);
    ASSERT_TRUE(cv::imwrite(path.string(), out)) << ext;
    const auto size = media::peek_image_size(path.string());
    ASSERT_TRUE(size.has_value()) << ext;
    EXPECT_EQ(size->first, 53) << ext;
    EXPECT_EQ(size->second, 37) << ext;
    EXPECT_EQ(camera::read_gray(path.string()).width, 53) << ext;
    fs::remove(path);
  }
  // A text file and a truncated header tell nothing; they are left to the decoder's error.
  const fs::path junk = fs::temp_directory_path() / "pushbench_header.txt";
  std::ofstream(junk) << "P5 12";
  EXPECT_FALSE(media::peek_image_size(junk.string()).has_value());
  fs::remove(junk);
}

TEST_F(RealPhoto, JpegAndDarkerLightKeepTheCorners) {
  const cv::Mat photo = cv::imread((kDir / "AprilTag.pgm").string(), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(photo.empty());
  // Half the light and a gamma, as from an underexposed webcam, then JPEG at quality 60.
  cv::Mat dark;
  photo.convertTo(dark, CV_32F, 1.0 / 255);
  cv::pow(dark, 1.3, dark);
  dark.convertTo(dark, CV_8U, 0.5 * 255);
  const fs::path path = fs::temp_directory_path() / "pushbench_real_photo.jpg";
  ASSERT_TRUE(cv::imwrite(path.string(), dark, {cv::IMWRITE_JPEG_QUALITY, 60}));
  TagDetector det;
  const double worst = check(det.detect(camera::read_gray(path.string())));
  std::printf("darker, JPEG 60: worst corner error %.3f px\n", worst);
  EXPECT_LT(worst, 0.6);
  fs::remove(path);
}

TEST_F(RealPhoto, FramesOfAVideoPanningOverThePhotographAreTracked) {
  const cv::Mat photo = cv::imread((kDir / "AprilTag.pgm").string(), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(photo.empty());
  // A 520x400 window sliding right by 4 px a frame: the camera moving over the desk.
  const int w = 520, h = 400, frames = 30;
  const fs::path path =
      fs::temp_directory_path() /
      (media::h264_available() ? "pushbench_real_pan.mp4" : "pushbench_real_pan.avi");
  {
    auto sink = media::make_video_sink(path.string(), 30.0);
    draw::Image f(w, h);
    for (int i = 0; i < frames; ++i) {
      const cv::Mat crop = photo(cv::Rect(4 * i, 20, w, h));
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          uint8_t* p = f.pixel(x, y);
          p[0] = p[1] = p[2] = crop.at<uint8_t>(y, x);
          p[3] = 255;
        }
      sink->write(f);
    }
    sink->finish();
  }
  camera::VideoSource src(path.string());
  TagDetector det;
  GrayImage g;
  int n = 0, found = 0, expected = 0;
  double worst = 0.0;
  while (src.grab(0.0, g)) {
    const Vec2 shift{4.0 * n, 20.0};
    // Tags wholly inside the window, 2 px from its edge, must be found where the photo has them.
    std::map<int, bool> inside;
    for (const auto& [id, c] : ref_) {
      bool in = true;
      for (const Vec2& p : c)
        in = in && p.x - shift.x > 2 && p.x - shift.x < w - 2 && p.y - shift.y > 2 &&
             p.y - shift.y < h - 2;
      inside[id] = in;
      expected += in;
    }
    for (const TagDetection& d : det.detect(g)) {
      ASSERT_TRUE(ref_.count(d.id))
          << "frame " << n << ": tag " << d.id << " is not in the photograph";
      if (!inside[d.id]) continue;
      ++found;
      for (int k = 0; k < 4; ++k)
        worst = std::max(worst, norm(d.corners[k] - (ref_[d.id][k] - shift)));
    }
    ++n;
  }
  std::printf("%d frames, %d of %d tag sightings, worst corner error %.3f px\n", n, found, expected,
              worst);
  EXPECT_EQ(n, frames);
  EXPECT_GT(expected, 8 * frames);  // most tags are in view in most frames
  EXPECT_EQ(found, expected);
  EXPECT_LT(worst, 1.0);
  fs::remove(path);
}

TEST_F(RealPhoto, CalibratingOnHalfTheSheetPlacesTheOtherHalf) {
  const std::map<int, KnownMarker> sheet = sheet_layout();
  ASSERT_EQ(sheet.size(), 12u);
  // The four outer corners of the sheet and two inside calibrate; the other six (four of them
  // rotated on the sheet) are where the calibration is checked.
  const std::set<int> board_ids{8, 10, 13, 15, 17, 19};
  std::vector<KnownMarker> board;
  for (int id : board_ids) board.push_back(sheet.at(id));
  TagDetector det;
  const std::vector<TagDetection> found =
      det.detect(camera::read_gray((kDir / "AprilTag.pgm").string()));
  // The user's guess of the intrinsics: a 55 deg webcam, principal point at the centre.
  CameraModel guess;
  guess.width = 640;
  guess.height = 480;
  guess.fx = guess.fy = 320.0 / std::tan(27.5 * M_PI / 180.0);
  guess.cx = 320.0;
  guess.cy = 240.0;
  for (const bool fit_distortion : {false, true}) {
    const CalibrationFit fit = calibrate(found, board, guess, fit_distortion);
    EXPECT_EQ(fit.markers_used, 6);
    // ViSP's per-tag poses are themselves off the sheet's plane by up to 5 mm: the board is
    // known to about a pixel, not better.
    EXPECT_LT(fit.rms_px, 2.5);
    double worst_mm = 0.0, worst_deg = 0.0;
    int checked = 0;
    for (const TagDetection& d : found) {
      if (board_ids.count(d.id)) continue;
      const Pose2 p = marker_pose(fit.model, d.corners);
      const KnownMarker& m = sheet.at(d.id);
      worst_mm = std::max(worst_mm, 1000.0 * norm(p.p - m.at));
      worst_deg = std::max(worst_deg, std::abs(wrap_angle(p.theta - m.angle)) * 180.0 / M_PI);
      ++checked;
    }
    std::printf(
        "distortion %s: board %.2f px rms, k1 %.3f k2 %.3f (+-%.1f px); held-out tags worst %.1f "
        "mm, %.2f deg\n",
        fit_distortion ? "fitted" : "none", fit.rms_px, fit.model.k1, fit.model.k2,
        fit.distortion_sd_px, worst_mm, worst_deg);
    // Six tags known to about a pixel leave k1, k2 unobserved, and the fit says so (calibrate
    // warns above 1 px).
    if (fit_distortion) {
      EXPECT_GT(fit.distortion_sd_px, 1.0);
    }
    EXPECT_EQ(checked, 6);
    EXPECT_LT(worst_mm, 5.0);
    EXPECT_LT(worst_deg, 2.5);
  }
}

}  // namespace
}  // namespace pushbench::camera
