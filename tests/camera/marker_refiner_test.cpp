// The marker refiner on the simulated camera's frames: from an expected square off by up to
// 1.5 px it finds the marker's corners where the camera model puts them, as closely as the
// detector does, and it never takes another marker, an empty place or a square too far off
// for a marker.
#include "engine/tracking/marker_refiner.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "camera/sim_camera.h"
#include "engine/core/rng.h"
#include "engine/tracking/apriltag_tracker.h"
#include "tests/test_util.h"

namespace pushbench::camera {
namespace {

/// A marker's black square in the image, in the detector's corner order.
std::array<Vec2, 4> true_corners(const CameraModel& m, const MarkerView& mk) {
  const double h = 0.5 * mk.size;
  std::array<Vec2, 4> c;
  const Vec2 local[4] = {{-h, -h}, {h, -h}, {h, h}, {-h, h}};
  for (int k = 0; k < 4; ++k) c[k] = m.project(mk.X_WM.transform(local[k]));
  return c;
}

double worst_corner(const std::array<Vec2, 4>& a, const std::array<Vec2, 4>& b) {
  double w = 0.0;
  for (int k = 0; k < 4; ++k) w = std::max(w, norm(a[k] - b[k]));
  return w;
}

/// The expected square as a tracker predicts it: the truth moved and turned by what a frame's
/// prediction misses, up to `off` px at the corners.
std::array<Vec2, 4> misplaced(std::array<Vec2, 4> c, double off, Rng& rng) {
  const Vec2 centre = (c[0] + c[1] + c[2] + c[3]) * 0.25;
  const double turn = rng.uniform(-0.5, 0.5) * off / norm(c[0] - centre);
  const Vec2 shift = unit(rng.uniform(-kPi, kPi)) * (0.5 * off);
  for (Vec2& q : c) q = centre + rotate(q - centre, turn) + shift;
  return c;
}

struct Frames {
  SceneDef scene = test::scene("fig10");
  ObjectDef object = test::object("L-shape");
  CameraRenderer cam{scene.camera};
  struct Shot {
    GrayImage frame;
    MarkerView robot, object;
  };
  std::vector<Shot> shots;
  /// Object and robot at random places and headings over the table, fresh noise in each frame.
  explicit Frames(int n) {
    Rng rng(97);
    for (int i = 0; i < n; ++i) {
      const Pose2 X_WB{{rng.uniform(-0.45, 0.45), rng.uniform(-0.3, 0.3)}, rng.uniform(-kPi, kPi)};
      const Vec2 robot = X_WB.p + unit(rng.uniform(-kPi, kPi)) * 0.3;
      World w(scene, object, {X_WB, robot, rng.uniform(-kPi, kPi)});
      SceneView v = make_world_view(w);
      cam.set_seed(i + 1);
      Shot s;
      cam.render(v, 0.0, s.frame);
      s.robot = v.robot_marker;
      s.object = v.object_marker;
      shots.push_back(std::move(s));
    }
  }
  TagPattern pattern(int id) const { return tag_pattern(scene.camera.family, id); }
};

TEST(MarkerRefiner, FindsTheCornersAsCloselyAsTheDetector) {
  Frames f(60);
  TagDetector detector({.min_contrast = 20});
  Rng rng(3);
  std::vector<double> refined, detected, pos_err, head_err, dpos, dhead;
  double radial = 0.0;  // px, corners' error away from the centre, summed
  int nrad = 0;
  for (const auto& s : f.shots)
    for (const MarkerView& mk : {s.robot, s.object}) {
      const auto truth = true_corners(f.cam.model(), mk);
      if (std::min({truth[0].x, truth[0].y, truth[2].x, truth[2].y}) < 20.0) continue;
      const auto got = refine_marker(s.frame, misplaced(truth, 1.5, rng), f.pattern(mk.id), mk.id);
      ASSERT_TRUE(got) << "marker " << mk.id << " at " << mk.X_WM.p.x << ", " << mk.X_WM.p.y;
      EXPECT_EQ(got->id, mk.id);
      EXPECT_LE(got->hamming, 0);
      EXPECT_GT(got->margin, 60.0);
      refined.push_back(worst_corner(got->corners, truth));
      const Pose2 pose = marker_pose(f.cam.model(), got->corners);
      pos_err.push_back(norm(pose.p - mk.X_WM.p));
      head_err.push_back(std::abs(wrap_angle(pose.theta - mk.X_WM.theta)));
      for (const TagDetection& d : detector.detect(s.frame))
        if (d.id == mk.id) {
          detected.push_back(worst_corner(d.corners, truth));
          const Pose2 dp = marker_pose(f.cam.model(), d.corners);
          dpos.push_back(norm(dp.p - mk.X_WM.p));
          dhead.push_back(std::abs(wrap_angle(dp.theta - mk.X_WM.theta)));
        }
      const Vec2 centre = (truth[0] + truth[1] + truth[2] + truth[3]) * 0.25;
      for (int k = 0; k < 4; ++k, ++nrad)
        radial += dot(got->corners[k] - truth[k], (truth[k] - centre) / norm(truth[k] - centre));
    }
  ASSERT_GE(refined.size(), 100u);
  ASSERT_EQ(detected.size(), refined.size());
  auto p95 = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[static_cast<size_t>(0.95 * (v.size() - 1))];
  };
  std::printf("worst corner p95: refined %.3f px, detected %.3f px; pose p95 %.3f mm %.3f deg\n",
              p95(refined), p95(detected), p95(pos_err) * 1000, rad2deg(p95(head_err)));
  std::printf("detector pose p95 %.3f mm %.3f deg; mean radial error of the corners %.3f px\n",
              p95(dpos) * 1000, rad2deg(p95(dhead)), radial / nrad);
  // The tracker's targets are 2 mm and 0.5 deg at the 95th percentile; the refiner stands in
  // for the detector and must stay near it (these frames were not the ones it was built on).
  EXPECT_LT(p95(refined), 0.35);
  EXPECT_LT(p95(refined), 1.25 * p95(detected));
  EXPECT_LT(p95(pos_err), 0.0005);
  EXPECT_LT(p95(pos_err), 1.5 * p95(dpos));
  EXPECT_LT(p95(head_err), deg2rad(0.35));
  EXPECT_LT(p95(head_err), 1.25 * p95(dhead));
  EXPECT_LT(std::abs(radial / nrad), 0.05);  // no bias in or out
}

TEST(MarkerRefiner, TakesNoOtherMarkerNoEmptyPlaceAndNoSquareTooFarOff) {
  Frames f(12);
  Rng rng(5);
  int found_far = 0, tried_far = 0;
  for (const auto& s : f.shots) {
    const auto truth = true_corners(f.cam.model(), s.object);
    // Another marker's code at this marker's place.
    EXPECT_FALSE(refine_marker(s.frame, truth, f.pattern(s.object.id + 1), s.object.id + 1));
    // The square moved off the marker onto the table or the object.
    std::array<Vec2, 4> away = truth;
    for (Vec2& q : away) q += Vec2{60.0, 0.0};
    EXPECT_FALSE(refine_marker(s.frame, away, f.pattern(s.object.id), s.object.id));
    // Further off than its search: either not found, or found where the marker is.
    for (double off : {3.0, 5.0, 8.0}) {
      const auto got =
          refine_marker(s.frame, misplaced(truth, off, rng), f.pattern(s.object.id), s.object.id);
      ++tried_far;
      if (!got) continue;
      ++found_far;
      EXPECT_LT(worst_corner(got->corners, truth), 0.5) << "off by " << off << " px";
    }
  }
  EXPECT_LT(found_far, tried_far);  // it does not find what it was not near
  // A family with data cells outside the border square: its outer edge is not a clean step.
  const TagPattern standard = tag_pattern("tagStandard41h12", 3);
  const auto truth = true_corners(f.cam.model(), f.shots[0].object);
  EXPECT_FALSE(refine_marker(f.shots[0].frame, truth, standard, 3));
}

}  // namespace
}  // namespace pushbench::camera
