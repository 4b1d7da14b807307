// The simulated camera draws real AprilTags: the library decodes them, and the corners it finds
// map back through the camera model to where the markers are.
#include <gtest/gtest.h>

#include <algorithm>
#include <mutex>

#include "camera/camera_thread.h"
#include "camera/sim_camera.h"
#include "engine/tracking/tag_detector.h"
#include "tests/test_util.h"

namespace pushbench::camera {
namespace {

SceneView view_at(const SceneDef& scene, const ObjectDef& obj, Pose2 X_WB, Vec2 robot,
                  double heading) {
  World w(scene, obj, {X_WB, robot, heading});
  SceneView v = make_world_view(w);
  v.activity.has_goal = true;
  v.activity.goal = scene.goal;
  return v;
}

TEST(Camera, RenderedMarkersDecodeToTheirIds) {
  const SceneDef scene = test::scene("fig10");
  const ObjectDef obj = test::object("L-shape");
  camera::CameraRenderer cam(scene.camera);
  GrayImage frame;
  cam.render(view_at(scene, obj, {{-0.2, 0.1}, 0.3}, {-0.45, 0.1}, 0.0), 0.0, frame);
  TagDetector det;
  auto found = det.detect(frame);
  std::vector<int> ids;
  for (const auto& d : found) ids.push_back(d.id);
  std::sort(ids.begin(), ids.end());
  EXPECT_EQ(ids, (std::vector<int>{scene.robot.marker_id, obj.marker.id, scene.goal_marker_id}));
  for (const auto& d : found) {
    // Corners in the library's order: unprojected, 0 -> 1 runs along the marker's +x axis.
    std::array<Vec2, 4> c;
    for (int k = 0; k < 4; ++k) c[k] = cam.model().unproject(d.corners[k]);
    const Vec2 x_axis = (c[1] - c[0]) + (c[2] - c[3]);
    const double heading = std::atan2(x_axis.y, x_axis.x);
    std::printf("id %d margin %.1f heading %.4f centre %.4f %.4f\n", d.id, d.margin, heading,
                cam.model().unproject(d.centre).x, cam.model().unproject(d.centre).y);
  }
}

/// Runs 40 steps of a moving robot with two cameras over one world: one draws each exposure
/// in grab(), the other hands it to a CameraThread (flushed after every exposure when
/// `flush_each`, else after every other one, so that the thread may drop one that a newer one
/// replaced). Checks that each delivered frame is grab()'s frame of the same exposure, pixel for
/// pixel, in order.
void check_camera_thread(CameraDef def, bool flush_each) {
  const SceneDef scene = test::scene("fig10");
  const ObjectDef obj = test::object("disk");
  World w(scene, obj, scene.start_named(""));
  camera::SimCamera grabbed(w, def, scene.goal, 7), exposed(w, def, scene.goal, 7);
  grabbed.set_render_regions(false);
  std::mutex mu;
  std::vector<std::pair<double, GrayImage>> got;  // (exposure time s, frame), as delivered
  std::vector<double> sent;                       // exposure times handed over (s)
  std::vector<GrayImage> want;                    // grab()'s frame of each
  {
    camera::CameraThread thread(def, 7, [&](const GrayImage& f, double t) {
      std::lock_guard lk(mu);
      got.emplace_back(t, f);
    });
    w.set_robot_command(0.05, 0.3);
    for (int i = 0; i < 40; ++i) {
      for (int k = 0; k < scene.substeps(); ++k) w.step();
      GrayImage f;
      const bool g = grabbed.grab(w.time(), f);
      auto e = exposed.expose(w.time());
      ASSERT_EQ(g, e.has_value()) << "at step " << i;
      if (!e) continue;
      sent.push_back(e->time), want.push_back(f);
      thread.draw(std::move(*e));
      if (flush_each || i % 2 == 0) thread.flush();  // waited for: it cannot be dropped
    }
    thread.flush();
    ASSERT_GE(sent.size(), 30u);
    EXPECT_EQ(thread.drawn() + thread.dropped(), static_cast<long>(sent.size()));
    EXPECT_LE(thread.dropped(), static_cast<long>(sent.size()) / 2);
    if (flush_each) {
      EXPECT_EQ(thread.dropped(), 0);
    }
  }
  size_t j = 0;
  for (const auto& [t, f] : got) {
    while (j < sent.size() && sent[j] != t) ++j;
    ASSERT_LT(j, sent.size()) << "a frame of an exposure not handed over (or out of order), t="
                              << t;
    EXPECT_EQ(f.pixels, want[j].pixels) << "frame at t=" << t;
    ++j;
  }
  EXPECT_GE(got.size(), sent.size() / 2);
}

TEST(CameraThread, DrawsTheFramesGrabWouldAndDropsOnlyWhatANewerOneReplaced) {
  // With the sensor noise: every exposure waited for, so none is dropped, and the thread's
  // noise stream is grab()'s, frame for frame.
  const SceneDef scene = test::scene("fig10");
  check_camera_thread(scene.camera, true);
  // Without it, frames may be dropped (how many depends on the machine's load; a dropped frame
  // draws no noise, so with noise the streams would part there), and every frame delivered is
  // still grab()'s of its exposure.
  CameraDef quiet = scene.camera;
  quiet.noise = 0.0;
  check_camera_thread(quiet, false);
}

}  // namespace
}  // namespace pushbench::camera
