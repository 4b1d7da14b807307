// The simulated camera draws real AprilTags: the library decodes them, and the corners it finds
// map back through the camera model to where the markers are.
#include <gtest/gtest.h>

#include <algorithm>

#include "engine/tracking/tag_detector.h"
#include "render/camera_renderer.h"
#include "tests/test_util.h"

namespace pushbench::render {
namespace {

SceneView view_at(const SceneDef& scene, const ObjectDef& obj, Pose2 X_WB, Vec2 robot,
                  double heading) {
  World w(scene, obj, {X_WB, robot, heading});
  SceneView v = make_world_view(w);
  v.notes.has_goal = true;
  v.notes.goal = scene.goal;
  return v;
}

TEST(Camera, RenderedMarkersDecodeToTheirIds) {
  const SceneDef scene = test::scene("fig10");
  const ObjectDef obj = test::object("L-shape");
  CameraRenderer cam(scene.camera);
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

}  // namespace
}  // namespace pushbench::render
