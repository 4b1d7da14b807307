// Snapshot tests: deterministic scenes rendered and compared with the goldens in
// tests/snapshots/. Exact hash first, then a tolerance (at most 0.1 % of pixels differ by more
// than 5/255). On failure the actual, expected and diff images are written under the build
// directory and named in the message. Regenerate with scripts/update-snapshots.sh.
#include "render/view/snapshot.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "engine/core/rng.h"
#include "engine/deliver/planned.h"
#include "engine/plan/planner.h"
#include "media/image_io.h"
#include "render/figures/figures.h"
#include "tests/frames/render_test_util.h"

namespace pushbench::render {
namespace {

namespace fs = std::filesystem;

constexpr ViewStyle kStyle{.width = 640, .height = 360, .ui = 0.5};

bool updating() {
  const char* e = std::getenv("PUSHBENCH_UPDATE_SNAPSHOTS");
  return e && std::string(e) == "1";
}

void expect_matches_golden(const std::string& name, const draw::Canvas& canvas) {
  const SnapshotCheck r =
      check_snapshot(name, test::rasterizer().draw(canvas), PUSHBENCH_SNAPSHOT_DIR,
                     PUSHBENCH_SNAPSHOT_OUT, updating());
  EXPECT_TRUE(r.ok) << r.message;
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
  expect_matches_golden(
      "empty_table", draw_workbench(v, {.width = 640, .height = 360, .ui = 0.5, .legend = false}));
}

TEST(Legend, EveryEntryLiesUnderTheTableNeverOverItNorThePanelsNorTheStatusLine) {
  // A view with every entry the legend has: goal with heading, push, circle, planned path,
  // samples and chosen samples, on the served size with its panels.
  SceneView v = still_view("L-shape");
  JobActivity& a = v.activity;
  a.has_goal = true;
  a.goal = {0.5, 0.2};
  a.goal_heading = 1.0;
  a.has_push = true;
  a.has_circle = true;
  a.path = {{0.0, 0.0}, {0.5, 0.2}};
  v.samples.push_back({{0.0, 0.0}, {0.01, 0.0}, {0.02, 0.0}});
  v.chosen.push_back({{{0.0, 0.0}, {0.01, 0.0}, {0.02, 0.0}}, 1.0});
  const std::vector<std::string> labels = {"robot path",
                                           "object path",
                                           "goal, success radius, heading",
                                           "push",
                                           "bound-all circle",
                                           "planned path",
                                           "samples (robot, object)",
                                           "chosen samples (by weight)"};
  for (const ViewStyle st : {ViewStyle{.width = 1280, .height = 720, .panel_width = 300},
                             ViewStyle{.width = 640, .height = 360, .ui = 0.5}}) {
    const draw::Canvas c = draw_workbench(v, st);
    const WorldToPx m = workbench_transform(v.table_size, st);
    const draw::Px top_left = m(v.table_size * -0.5 + Vec2{0.0, v.table_size.y});
    const draw::Px bottom_right = m(Vec2{v.table_size.x, 0.0} - v.table_size * 0.5);
    int found = 0;
    for (const draw::Primitive& p : c.items) {
      const auto* t = std::get_if<draw::Text>(&p);
      if (!t || std::find(labels.begin(), labels.end(), t->text) == labels.end()) continue;
      ++found;
      const double top = t->at.y - t->size;  // px, the text's top above its baseline
      EXPECT_GT(top, bottom_right.y) << t->text << " reaches into the table";
      EXPECT_GE(t->at.x, top_left.x) << t->text;
      EXPECT_LE(t->at.x + text_width(t->text, t->size), st.width - st.panel_width) << t->text;
      EXPECT_LT(t->at.y, st.height - 30.0 * st.ui) << t->text << " on the status line";
    }
    EXPECT_EQ(found, static_cast<int>(labels.size())) << "every entry drawn at " << st.width;
  }
}

class ObjectSnapshot : public testing::TestWithParam<std::string> {};
TEST_P(ObjectSnapshot, ObjectWithItsMarker) {
  expect_matches_golden("object_" + GetParam(), draw_workbench(still_view(GetParam()), kStyle));
}
INSTANTIATE_TEST_SUITE_P(PaperObjects, ObjectSnapshot,
                         testing::Values("irregular", "irregular-corner", "L-shape", "wire-cutter",
                                         "scissors", "snake-shape"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& ch : n)
                             if (ch == '-') ch = '_';
                           return n;
                         });

// The obstacle scenes as the workbench draws them: walls and boxes, the L-shape at
// start F, the goal, and the planner's way between them.
class SceneSnapshot : public testing::TestWithParam<std::string> {};
TEST_P(SceneSnapshot, ObstaclesStartAndGoal) {
  const SceneDef scene = test::scene(GetParam());
  Rig rig(scene, test::object("L-shape"), scene.start_named("F"), 1);
  SceneView v = make_scene_view(rig);
  v.activity.has_goal = true;
  v.activity.goal = scene.goal;
  ASSERT_FALSE(v.obstacles.empty());
  PlanRequest r;
  r.start = scene.start_named("F").object * test::object("L-shape").X_BO();  // X_WO
  r.goal = scene.goal;
  r.footprint = test::object("L-shape").marker_footprint();
  r.table_size = scene.table_size;
  r.obstacles = scene.obstacles;
  const PlanResult plan = plan_object_path(r);
  ASSERT_TRUE(plan.found()) << plan.why;
  for (const Pose2& X : plan.path) v.activity.path.push_back(X.p);
  std::string n = GetParam();
  for (char& ch : n)
    if (ch == '-') ch = '_';
  expect_matches_golden("scene_" + n, draw_workbench(v, kStyle));
}
INSTANTIATE_TEST_SUITE_P(ObstacleScenes, SceneSnapshot,
                         testing::Values("corridor", "l-turn", "clutter", "narrow"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& ch : n)
                             if (ch == '-') ch = '_';
                           return n;
                         });

TEST(Snapshot, TrajectoryOverlay) {
  expect_matches_golden("trajectory_overlay",
                        draw_workbench(test::pushed_view("L-shape", 8, 5), kStyle));
}

TEST(Snapshot, GoalOverlayWithRepositioningCircle) {
  SceneView v = still_view("irregular");
  v.activity.job = "learned";
  v.activity.phase = "re-positioning";
  v.activity.has_goal = true;
  v.activity.goal = {0.4, 0.0};
  v.activity.success_radius = 0.022;
  v.activity.has_circle = true;
  v.activity.circle_centre = v.object_marker.X_WM.p;
  v.activity.circle_radius = 0.21;
  v.activity.has_push = true;
  v.activity.push_from = v.X_WR.p;
  v.activity.push_to = v.X_WR.p + Vec2{0.06, 0.0};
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
  expect_matches_golden(
      "strategy_figure",
      figure_strategy(samples, object, {.width_in = 6.4, .height_in = 4.8, .dpi = 100}));
}

TEST(SnapshotCheck, SmallDifferencesPassAndLargeOnesWriteTheThreeImages) {
  const fs::path dir = fs::temp_directory_path() / ("pushbench-snap-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  draw::Image golden(100, 100);
  for (size_t i = 0; i < golden.rgba.size(); ++i)
    golden.rgba[i] = static_cast<uint8_t>(i % 4 == 3 ? 255 : 128);
  ASSERT_TRUE(check_snapshot("g", golden, dir.string(), (dir / "out").string(), true)
                  .ok);  // create the golden
  EXPECT_TRUE(check_snapshot("g", golden, dir.string(), (dir / "out").string(), false).exact);
  draw::Image near = golden;
  for (int x = 0; x < 10; ++x)
    near.pixel(x, 0)[0] = 140;  // 10 px (0.1 %) differ by 12 levels: allowed
  for (int x = 0; x < 50; ++x)
    near.pixel(x, 1)[1] = 131;  // 50 px differ by 3 levels: below the threshold
  const SnapshotCheck ok = check_snapshot("g", near, dir.string(), (dir / "out").string(), false);
  EXPECT_TRUE(ok.ok) << ok.message;
  EXPECT_FALSE(ok.exact);
  draw::Image far = near;
  far.pixel(50, 50)[2] = 0;  // the 11th pixel over the threshold: 0.11 %
  const SnapshotCheck bad = check_snapshot("g", far, dir.string(), (dir / "out").string(), false);
  EXPECT_FALSE(bad.ok);
  for (const char* f : {"g.actual.png", "g.expected.png", "g.diff.png"}) {
    EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
    EXPECT_NE(bad.message.find(f), std::string::npos) << bad.message;
  }
  EXPECT_NE(bad.message.find("11 of 10000 pixels"), std::string::npos) << bad.message;
  EXPECT_FALSE(check_snapshot("missing", golden, dir.string(), (dir / "out").string(), false).ok);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace pushbench::render
