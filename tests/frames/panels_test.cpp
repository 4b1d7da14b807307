// The ImGui panels in the workbench frames: what a click on a widget does, frame by frame as the
// render thread drives them, and a golden of a frame with panels and the chosen samples.
#include "render/view/panels.h"

#include <gtest/gtest.h>

#include <cstdlib>

#include "render/gl/raster.h"
#include "render/view/snapshot.h"
#include "render/view/workbench_view.h"
#include "tests/frames/render_test_util.h"

namespace pushbench::render {
namespace {

constexpr int kW = 1280, kH = 720;

SessionState model(const std::string& job = "idle") {
  SessionState m;
  m.job = job;
  m.job_id = job == "idle" ? 0 : 3;
  m.phase = job == "idle" ? "" : "general";
  m.progress = job == "idle" ? 0 : 0.4;
  m.object = "L-shape";
  m.scene = "fig10";
  m.tracker = "truth";
  m.samples = 422;
  m.initial = 400;
  m.collect_target = 400;
  m.queries = 12;
  m.in_a_row = 10;
  m.success_curve = {0.0f, 0.5f, 0.33f, 0.5f, 0.6f, 0.67f, 0.71f, 0.75f, 0.78f, 0.8f, 0.9f, 1.0f};
  m.tracking.robot_fresh = m.tracking.object_fresh = true;
  m.sim_time = 123.4;
  m.has_goal = true;
  m.goal = {0.4, 0.0};
  return m;
}
const PanelPickers kPickers{{"L-shape", "disk", "scissors"}, {"default", "fig10"}};

/// Draws frames as the render thread does; returns the actions of the last one.
struct Frames {
  Panels panels;
  std::vector<PanelRect> rects;
  draw::Image img;
  std::vector<Command> frame(const SessionState& m, UiInput in) {
    std::vector<Command> actions;
    rects.clear();
    ViewStyle st;
    st.panel_width = Panels::kWidth;
    SceneView v;
    v.table_size = {1.8, 1.3};
    const draw::Canvas c = draw_workbench(v, st);
    test::rasterizer().draw(c, img, in,
                            [&] { actions = panels.build(m, kPickers, kW, kH, 1.0, &rects); });
    return actions;
  }
  UiInput at(const std::string& id, float fx = 0.5f, bool down = false) const {
    for (const PanelRect& r : rects)
      if (r.id == id) {
        UiInput in;
        in.x = r.x + fx * r.w;
        in.y = r.y + 0.5f * r.h;
        in.down[0] = down;
        return in;
      }
    ADD_FAILURE() << "no widget " << id;
    return {};
  }
};

TEST(Panels, AButtonActsOnReleaseAfterAPressSeenInAFrameOfItsOwn) {
  Frames f;
  f.frame(model("deliver"), {});
  ASSERT_FALSE(f.rects.empty());
  EXPECT_EQ(f.rects.front().id, "panel");
  EXPECT_NEAR(f.rects.front().x, kW - Panels::kWidth, 1.0);
  // Hover, press (one frame), release (the next): one stop.
  EXPECT_TRUE(f.frame(model("deliver"), f.at("stop")).empty());
  EXPECT_TRUE(f.frame(model("deliver"), f.at("stop", 0.5f, true)).empty());
  const auto a = f.frame(model("deliver"), f.at("stop"));
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].kind, Command::Kind::kStop);
  EXPECT_EQ(a[0].source, "panel");
  // A press and a release that never showed in a frame of their own do nothing: why the render
  // thread latches each button change for a frame.
  EXPECT_TRUE(f.frame(model("deliver"), f.at("stop")).empty());
}

TEST(Panels, JobButtonsAreDisabledWhileAJobRuns) {
  Frames f;
  f.frame(model("deliver"), {});
  f.frame(model("deliver"), f.at("collect"));
  f.frame(model("deliver"), f.at("collect", 0.5f, true));
  EXPECT_TRUE(f.frame(model("deliver"), f.at("collect")).empty());
  // Idle, the same clicks collect.
  f.frame(model(), f.at("collect"));
  f.frame(model(), f.at("collect", 0.5f, true));
  const auto a = f.frame(model(), f.at("collect"));
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].kind, Command::Kind::kCollect);
  EXPECT_EQ(a[0].samples, 400);  // the strategy's initial samples, at least 400
  EXPECT_FALSE(a[0].evaluate);
}

TEST(Panels, ASliderSendsItsValueWhenLetGo) {
  Frames f;
  f.frame(model(), {});
  // Press near the right end of the k slider, hold a frame, let go: k of 14 or so.
  f.frame(model(), f.at("k", 0.92f));
  EXPECT_TRUE(f.frame(model(), f.at("k", 0.92f, true)).empty());
  EXPECT_TRUE(f.frame(model(), f.at("k", 0.92f, true)).empty());
  const auto a = f.frame(model(), f.at("k", 0.92f));
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].kind, Command::Kind::kParams);
  ASSERT_TRUE(a[0].k && a[0].kw);
  EXPECT_GE(*a[0].k, 13);
  EXPECT_LE(*a[0].k, 15);
  EXPECT_NEAR(*a[0].kw, 0.018, 1e-6);  // the others as they were
}

TEST(Snapshot, WorkbenchWithPanelsAndChosenSamples) {
  const SceneDef scene = test::scene("fig10");
  Rig rig(scene, test::object("L-shape"), scene.start_named("F"), 1);
  SceneView v = make_scene_view(rig);
  v.activity.job = "learned";
  v.activity.phase = "general";
  v.activity.has_goal = true;
  v.activity.goal = scene.goal;
  v.activity.success_radius = 0.022;
  const Vec2 r = v.X_WR.p, o = v.object_marker.X_WM.p;
  v.activity.has_push = true;
  v.activity.push_from = r;
  v.activity.push_to = r + normalized(o - r) * 0.06;
  // Five chosen samples around where the robot stands, in the marker frame, with their weights.
  const Vec2 p = v.object_marker.X_WM.inverse_transform(r);
  const double w[5] = {0.4, 0.25, 0.15, 0.12, 0.08};
  for (int i = 0; i < 5; ++i) {
    const Vec2 q = p + Vec2{0.004 * i, -0.006 * i};
    v.chosen.push_back(
        {{q, q + Vec2{0.05, 0.01 * (i - 2)}, q + Vec2{0.03, 0.004 * (i - 2)}}, w[i]});
  }
  ViewStyle st;
  st.panel_width = Panels::kWidth;
  Panels panels;
  draw::Image img;
  test::rasterizer().draw(draw_workbench(v, st), img, {},
                          [&] { panels.build(model("deliver"), kPickers, kW, kH, 1.0, nullptr); });
  const char* e = std::getenv("PUSHBENCH_UPDATE_SNAPSHOTS");
  const SnapshotCheck c = check_snapshot("workbench_panels", img, PUSHBENCH_SNAPSHOT_DIR,
                                         PUSHBENCH_SNAPSHOT_OUT, e && std::string(e) == "1");
  EXPECT_TRUE(c.ok) << c.message;
}

}  // namespace
}  // namespace pushbench::render
