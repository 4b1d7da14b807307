// The camera tracker against simulation truth: accuracy and recall on rendered, noisy frames
// across the table (corners of the view included), the deadman on occlusion, and bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "camera/sim_camera.h"
#include "engine/deliver/dipole.h"
#include "engine/tracking/apriltag_tracker.h"
#include "engine/tracking/calibrate.h"
#include "tests/test_util.h"

namespace pushbench::render {
namespace {

double p95(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[static_cast<size_t>(0.95 * (v.size() - 1))];
}

TEST(CameraTracking, StaticPosesAcrossTheViewAreAccurate) {
  // Markers placed on a grid over the whole table, corners of the view included, at random
  // headings; every frame with sensor noise (1 grey level), blur, vignetting and distortion.
  const SceneDef scene = test::scene("fig10");
  const ObjectDef obj = test::object("disk");
  camera::CameraRenderer cam(scene.camera);
  cam.set_seed(3);
  TagDetector det;
  Rng rng(5);
  std::vector<double> pos_err, head_err;
  int expected = 0, found = 0;
  for (double x = -0.80; x <= 0.801; x += 0.2)
    for (double y = -0.56; y <= 0.561; y += 0.16) {
      const Pose2 X_WB{{x, y}, rng.uniform(-kPi, kPi)};
      World w(scene, obj, {X_WB, {x > 0 ? x - 0.2 : x + 0.2, y}, rng.uniform(-kPi, kPi)});
      SceneView v = make_world_view(w);
      GrayImage frame;
      cam.render(v, 0.0, frame);
      for (const TagDetection& d : det.detect(frame)) {
        const MarkerView* truth = d.id == v.object_marker.id  ? &v.object_marker
                                  : d.id == v.robot_marker.id ? &v.robot_marker
                                                              : nullptr;
        if (!truth) continue;
        const Pose2 p = marker_pose(cam.model(), d.corners);
        pos_err.push_back(norm(p.p - truth->X_WM.p));
        head_err.push_back(std::abs(wrap_angle(p.theta - truth->X_WM.theta)));
        ++found;
      }
      expected += 2;
    }
  EXPECT_EQ(found, expected) << "every marker in view is found";
  EXPECT_LT(p95(pos_err), 0.002) << "95th percentile position error (m)";
  EXPECT_LT(p95(head_err), deg2rad(0.5)) << "95th percentile heading error (rad)";
  std::printf("static: %d markers, p95 position %.2f mm, heading %.3f deg, max %.2f mm\n", found,
              p95(pos_err) * 1000, rad2deg(p95(head_err)),
              *std::max_element(pos_err.begin(), pos_err.end()) * 1000);
}

TEST(CameraTracking, BoardCalibrationFitsAnUnknownLensDistortion) {
  // A camera with twice the scene's barrel distortion, calibrated from one noisy frame of the
  // default board by a user who assumes none: the fitted distortion and homography map the
  // whole table within 1 mm, where a homography alone is off by several millimetres.
  SceneDef scene = test::scene("fig10");
  scene.camera.k1 = -0.06;
  scene.camera.k2 = 0.0;
  const ObjectDef obj = test::object("disk");
  World w(scene, obj, scene.start);
  SceneView v = make_world_view(w);
  for (const KnownMarker& k : default_board(scene.table_size))
    v.markers.push_back({k.id, {k.at, k.angle}, k.size});
  camera::CameraRenderer cam(scene.camera);
  GrayImage frame;
  cam.render(v, 0.0, frame);
  TagDetector det;
  CameraDef assumed = scene.camera;
  assumed.k1 = 0.0;
  const CameraModel guess = ceiling_camera(assumed);
  const CalibrationFit fit =
      calibrate(det.detect(frame), default_board(scene.table_size), guess, true, scene.table_size);
  const CalibrationFit flat =
      calibrate(det.detect(frame), default_board(scene.table_size), guess, false);
  EXPECT_EQ(fit.markers_used, 8);
  // A board around the table's edge pins the distortion down over the table (calibrate warns
  // above 1 px).
  EXPECT_LT(fit.distortion_sd_px, 1.0);
  EXPECT_EQ(flat.distortion_sd_px, 0.0);
  EXPECT_LT(fit.rms_px, 0.5);
  EXPECT_GT(flat.rms_px, 1.0) << "without the distortion fit the corners do not fit";
  double worst_fit = 0.0, worst_flat = 0.0;
  const CameraModel truth = ceiling_camera(scene.camera);
  for (double x = -0.8; x <= 0.801; x += 0.1)
    for (double y = -0.55; y <= 0.551; y += 0.1) {
      const Vec2 px = truth.project({x, y});
      worst_fit = std::max(worst_fit, norm(fit.model.unproject(px) - Vec2{x, y}));
      worst_flat = std::max(worst_flat, norm(flat.model.unproject(px) - Vec2{x, y}));
    }
  std::printf(
      "calibration: k1 %.4f k2 %.4f, rms %.3f px (flat %.3f); worst table error %.2f mm (flat %.2f "
      "mm)\n",
      fit.model.k1, fit.model.k2, fit.rms_px, flat.rms_px, worst_fit * 1000, worst_flat * 1000);
  EXPECT_LT(worst_fit, 0.001);
  EXPECT_GT(worst_flat, 0.003);
}

TEST(CameraTracking, ADeliveryIsTrackedAccuratelyWithFullRecall) {
  const SceneDef scene = test::scene("fig10");
  const ObjectDef obj = test::object("disk");
  StartPose start{{{0.1, 0.1}, 0.0}, {-0.05, 0.1}};
  camera::CameraRig cr = camera::make_camera_rig(scene, obj, start, 11);
  Rig& rig = *cr.rig;
  // Truth by tick time; the tracked state carries the time its frame was exposed.
  std::map<long, std::pair<Pose2, Pose2>> truth;  // time in microseconds -> robot, object marker
  std::vector<double> pos_err, head_err;
  long frames = 0, robot_seen = 0, object_seen = 0;
  rig.set_tick_observer([&](const Rig& r) {
    truth[std::lround(r.time() * 1e6)] = {r.world().robot_pose(), r.world().object_marker_pose()};
    const TrackedState& s = r.state();
    auto it = truth.find(std::lround(s.time * 1e6));
    if (it == truth.end()) return;
    ++frames;
    if (s.robot_fresh) {
      ++robot_seen;
      pos_err.push_back(norm(s.X_WR.p - it->second.first.p));
      head_err.push_back(std::abs(wrap_angle(s.X_WR.theta - it->second.first.theta)));
    }
    if (s.object_fresh) {
      ++object_seen;
      pos_err.push_back(norm(s.X_WO.p - it->second.second.p));
      head_err.push_back(std::abs(wrap_angle(s.X_WO.theta - it->second.second.theta)));
    }
  });
  rig.tracker().set_goal({0.5, 0.35});
  DeliveryRequest p = delivery_to({0.5, 0.35});
  p.options.time_limit = 60.0;
  const DeliveryResult r = deliver_dipole(rig, p);
  rig.set_tick_observer(nullptr);
  EXPECT_TRUE(r.success()) << outcome_name(r.outcome);
  ASSERT_GT(frames, 300);
  EXPECT_GE(robot_seen, 0.999 * frames);
  EXPECT_GE(object_seen, 0.999 * frames);
  EXPECT_LT(p95(pos_err), 0.002);
  EXPECT_LT(p95(head_err), deg2rad(0.5));
  EXPECT_EQ(rig.deadman_stops(), 0);
  const auto& st = cr.tracker->stats();
  std::printf(
      "stats: frames %ld full %ld region %ld rej margin %ld dup %ld jump %ld seen %ld %ld %ld\n",
      st.frames, st.full_frame_detections, st.region_detections, st.rejected_margin,
      st.rejected_duplicate, st.rejected_jump, st.seen[0], st.seen[1], st.seen[2]);
  std::printf(
      "delivery: %ld frames, recall robot %.4f object %.4f, p95 %.2f mm %.3f deg; %.1f sim s\n",
      frames, double(robot_seen) / frames, double(object_seen) / frames, p95(pos_err) * 1000,
      rad2deg(p95(head_err)), r.time);
}

}  // namespace
}  // namespace pushbench::render

namespace pushbench::render {
namespace {

// The scene's noise stream reseeds the camera's sensor noise only: an open-loop drive gives the
// same true motion, and other (still accurate) tracked poses.
TEST(CameraTracking, NoiseStreamReseedsTheSensorNoiseOnly) {
  auto run = [](int stream) {
    SceneDef scene = test::scene("fig10");
    scene.tracking.noise_stream = stream;
    camera::CameraRig cr =
        camera::make_camera_rig(scene, test::object("disk"), {{{0.1, 0.1}, 0.0}, {-0.2, 0.1}}, 11);
    std::vector<double> seen;
    double worst = 0.0;  // m
    for (int i = 0; i < 40; ++i) {
      cr.rig->command(0.05, 0.3);
      cr.rig->tick();
      const Pose2& R = cr.rig->state().X_WR;
      seen.insert(seen.end(), {R.p.x, R.p.y, R.theta});
      if (i > 2) worst = std::max(worst, norm(R.p - cr.rig->world().robot_pose().p));
    }
    return std::make_tuple(cr.rig->trajectory_hash(), seen, worst);
  };
  const auto [hash0, seen0, worst0] = run(0);
  const auto [hash1, seen1, worst1] = run(1);
  EXPECT_EQ(hash0, hash1);
  EXPECT_NE(seen0, seen1);
  // The tracked pose lags the truth by a frame; 5 cm/s for 33 ms is 1.7 mm.
  EXPECT_LT(worst0, 0.004);
  EXPECT_LT(worst1, 0.004);
}

TEST(CameraTracking, CoveringTheRobotMarkerStopsTheRobotAndTheDeliveryThenCompletes) {
  const SceneDef scene = test::scene("fig10");
  const ObjectDef obj = test::object("disk");
  camera::CameraRig cr = camera::make_camera_rig(scene, obj, {{{0.1, 0.1}, 0.0}, {-0.05, 0.1}}, 11);
  Rig& rig = *cr.rig;
  const double t_cover = rig.time() + 3.0;
  bool covered = false;
  double last_fresh = -1.0, stopped_at = -1.0, last_fresh_covered = -1.0;
  Pose2 prev = rig.world().robot_pose();
  double prev_t = rig.time();
  rig.set_tick_observer([&](const Rig& r) {
    const Pose2 now = r.world().robot_pose();
    const double speed = norm(now.p - prev.p) / std::max(1e-9, r.time() - prev_t);
    if (r.state().robot_fresh) last_fresh = r.time();
    if (!covered && r.time() >= t_cover) {
      // Hide the robot's marker for 0.5 s under an 8 cm square.
      const Vec2 c = now.p;
      cr.camera->occlude({c + Vec2{-0.04, -0.04}, c + Vec2{0.04, -0.04}, c + Vec2{0.04, 0.04},
                          c + Vec2{-0.04, 0.04}},
                         r.time() + 0.5);
      covered = true;
    }
    if (covered && last_fresh_covered < 0 && !r.state().robot_fresh)
      last_fresh_covered = last_fresh;
    // The robot stood still over the tick that ended now: it stopped at the tick before.
    if (covered && last_fresh_covered > 0 && stopped_at < 0 && speed < 1e-3) stopped_at = prev_t;
    prev = now;
    prev_t = r.time();
  });
  rig.tracker().set_goal({0.5, 0.35});
  DeliveryRequest p = delivery_to({0.5, 0.35});
  p.options.time_limit = 60.0;
  const DeliveryResult res = deliver_dipole(rig, p);
  rig.set_tick_observer(nullptr);
  ASSERT_TRUE(covered) << "the delivery ended before the cover";
  EXPECT_GE(rig.deadman_stops(), 1);
  EXPECT_GT(rig.deadman_time(), 0.3) << "the job paused while the marker was hidden";
  ASSERT_GT(stopped_at, 0.0);
  // The robot stands still within 100 ms of the last fresh pose of its marker.
  EXPECT_LE(stopped_at - last_fresh_covered, 0.1 + 1e-6)
      << "stopped " << stopped_at - last_fresh_covered << " s after the last fresh pose";
  EXPECT_GT(stopped_at - last_fresh_covered, 0.05) << "not before the deadman's 100 ms";
  EXPECT_TRUE(res.success()) << outcome_name(res.outcome);
  EXPECT_FALSE(rig.tracking_lost());
}

TEST(CameraTracking, TrackingLostForLongerThanTheScenesGiveUpTimeFailsTheQuery) {
  for (const double give_up : {1.0, 2.5}) {
    SceneDef scene = test::scene("fig10");
    scene.tracking.give_up_after = give_up;  // the scene's "tracking": {"give_up_after": ...}
    const ObjectDef obj = test::object("disk");
    camera::CameraRig cr =
        camera::make_camera_rig(scene, obj, {{{0.1, 0.1}, 0.0}, {-0.05, 0.1}}, 11);
    Rig& rig = *cr.rig;
    // The whole table hidden from now on.
    cr.camera->occlude({{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}, 1e9);
    DeliveryRequest p = delivery_to({0.5, 0.35});
    p.options.time_limit = 60.0;
    const DeliveryResult res = deliver_dipole(rig, p);
    EXPECT_EQ(res.outcome, Outcome::kTrackingLost);
    // It waits the give-up time after the deadman (0.1 s) and then fails, without a hang.
    EXPECT_GE(res.time, give_up + 0.1 - 1e-6) << "give up " << give_up;
    EXPECT_LT(res.time, give_up + 1.0) << "give up " << give_up;
  }
}

}  // namespace
}  // namespace pushbench::render
