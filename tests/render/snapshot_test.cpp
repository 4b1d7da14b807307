// Snapshot tests: deterministic scenes rendered and compared with the goldens in
// tests/snapshots/. Exact hash first, then a tolerance (at most 0.1 % of pixels differ by more
// than 5/255). On failure the actual, expected and diff images are written under the build
// directory and named in the message. Regenerate with scripts/update-snapshots.sh.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "engine/core/rng.h"
#include "render/figures.h"
#include "render/image_io.h"
#include "render_test_util.h"

namespace pushbench::render {
namespace {

namespace fs = std::filesystem;

constexpr ViewStyle kStyle{.width = 640, .height = 360, .ui = 0.5};

bool updating() {
  const char* e = std::getenv("PUSHBENCH_UPDATE_SNAPSHOTS");
  return e && std::string(e) == "1";
}

void expect_matches_golden(const std::string& name, const Canvas& canvas) {
  const Image actual = test::rasterizer().draw(canvas);
  const fs::path golden = fs::path(PUSHBENCH_SNAPSHOT_DIR) / (name + ".png");
  if (updating()) {
    write_png(golden.string(), actual);
    SUCCEED() << "updated " << golden;
    return;
  }
  ASSERT_TRUE(fs::exists(golden)) << golden << " is missing: run scripts/update-snapshots.sh";
  const Image expected = read_image(golden.string());
  if (image_hash(actual) == image_hash(expected)) return;  // exact match
  const ImageDiff d = compare_images(actual, expected, 5);
  if (d.same_size && d.fraction() <= 0.001) return;  // within tolerance
  const fs::path out = fs::path(PUSHBENCH_SNAPSHOT_OUT);
  fs::create_directories(out);
  write_png((out / (name + ".actual.png")).string(), actual);
  write_png((out / (name + ".expected.png")).string(), expected);
  if (d.same_size) write_png((out / (name + ".diff.png")).string(), d.diff);
  ADD_FAILURE() << name << ": " << (d.same_size ? std::to_string(d.differing) + " of " + std::to_string(d.total) +
                                                      " pixels differ by more than 5/255 (max " +
                                                      std::to_string(d.max_delta) + ")"
                                                : std::string("size differs"))
                << "; see " << (out / (name + ".actual.png")) << ", " << (out / (name + ".expected.png")) << " and "
                << (out / (name + ".diff.png"));
}

SceneView still_view(const std::string& object) {
  const SceneDef scene = test::scene("fig10");
  Rig rig(scene, test::object(object), scene.start_named("F"), 1);
  return make_scene_view(rig);
}

TEST(Snapshot, EmptyTable) {
  SceneView v = still_view("disk");
  v.object_outline.clear();
  v.object_marker.size = 0.0;
  v.robot_radius = 0.0;
  v.robot_marker.size = 0.0;
  expect_matches_golden("empty_table", draw_workbench(v, {.width = 640, .height = 360, .ui = 0.5, .legend = false}));
}

class ObjectSnapshot : public testing::TestWithParam<std::string> {};
TEST_P(ObjectSnapshot, ObjectWithItsMarker) {
  expect_matches_golden("object_" + GetParam(), draw_workbench(still_view(GetParam()), kStyle));
}
INSTANTIATE_TEST_SUITE_P(PaperObjects, ObjectSnapshot,
                         testing::Values("irregular", "irregular-corner", "L-shape", "wire-cutter", "scissors",
                                         "snake-shape"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& ch : n)
                             if (ch == '-') ch = '_';
                           return n;
                         });

TEST(Snapshot, TrajectoryOverlay) {
  expect_matches_golden("trajectory_overlay", draw_workbench(test::pushed_view("L-shape", 8, 5), kStyle));
}

TEST(Snapshot, GoalOverlayWithRepositioningCircle) {
  SceneView v = still_view("irregular");
  v.notes.job = "learned";
  v.notes.phase = "re-positioning";
  v.notes.has_goal = true;
  v.notes.goal = {0.4, 0.0};
  v.notes.success_radius = 0.022;
  v.notes.has_circle = true;
  v.notes.circle_centre = v.object_marker.X_WM.p;
  v.notes.circle_radius = 0.21;
  v.notes.has_push = true;
  v.notes.push_from = v.X_WR.p;
  v.notes.push_to = v.X_WR.p + Vec2{0.06, 0.0};
  expect_matches_golden("goal_overlay", draw_workbench(v, kStyle));
}

TEST(Snapshot, StrategyFigure) {
  const ObjectDef object = test::object("L-shape");
  Rng rng(42);
  std::vector<PushSample> samples;
  for (int i = 0; i < 60; ++i) {
    PushSample p;
    const double a = rng.uniform(-kPi, kPi);
    p.p = unit(a) * 0.16;
    p.r = -unit(a + rng.uniform(-0.5, 0.5)) * rng.uniform(0.02, 0.06);
    p.s = p.r * rng.uniform(0.2, 0.8);
    samples.push_back(p);
  }
  expect_matches_golden("strategy_figure", figure_strategy(samples, object, {.width_in = 6.4, .height_in = 4.8, .dpi = 100}));
}

}  // namespace
}  // namespace pushbench::render
