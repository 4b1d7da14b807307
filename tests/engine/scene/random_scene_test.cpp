#include "engine/scene/random_scene.h"

#include <gtest/gtest.h>

#include <set>

#include "engine/core/error.h"

namespace pushbench {
namespace {

SceneDef base_scene() {
  SceneDef s;
  s.name = "base";
  s.robot.actuation_noise = 0.02;
  s.tracking.noise_stream = 3;
  s.start = {{{0.0, 0.0}, 0.0}, {-0.25, 0.0}};
  return s;
}

TEST(RandomScene, EveryDrawIsAValidSceneWithSixStartsOnItsTable) {
  std::set<double> widths;
  for (uint64_t seed : {1, 2, 77})
    for (int i = 0; i < 30; ++i) {
      const RandomScene r = random_scene(base_scene(), seed, i, 0);
      const std::vector<Problem> problems = validate(r.scene, "");
      EXPECT_TRUE(problems.empty()) << r.description << ": " << InputError(problems).what();
      EXPECT_EQ(r.scene.starts.size(), 6u);
      EXPECT_GE(r.scene.obstacles.size(), 1u) << r.description;
      // The starts in the left strip, the goal in the right one: the way crosses the table.
      for (const auto& [k, st] : r.scene.starts) {
        EXPECT_LT(st.object.p.x, -0.5 * r.scene.table_size.x + 0.6);
        EXPECT_NEAR(norm(st.robot - st.object.p), 0.27, 1e-9);
      }
      EXPECT_GT(r.scene.goal.x, 0.5 * r.scene.table_size.x - 0.6);
      widths.insert(r.scene.table_size.x);
      // The base scene's robot and tracking, not the defaults.
      EXPECT_EQ(r.scene.robot.actuation_noise, 0.02);
      EXPECT_EQ(r.scene.tracking.noise_stream, 3);
    }
  EXPECT_EQ(widths.size(), 3u) << "the paper's table and both larger ones";
}

TEST(RandomScene, TheSameArgumentsGiveTheSameLayoutAndAnotherAttemptAnother) {
  const RandomScene a = random_scene(base_scene(), 2, 5, 0),
                    b = random_scene(base_scene(), 2, 5, 0);
  EXPECT_EQ(scene_json_text(a.scene, a.description), scene_json_text(b.scene, b.description));
  const RandomScene c = random_scene(base_scene(), 2, 5, 1),
                    d = random_scene(base_scene(), 3, 5, 0);
  EXPECT_NE(scene_json_text(a.scene, ""), scene_json_text(c.scene, ""));
  EXPECT_NE(scene_json_text(a.scene, ""), scene_json_text(d.scene, ""));
  EXPECT_EQ(a.scene.name, "gen2-05");
}

TEST(RandomScene, TheSetHoldsEveryKindOfObstacle) {
  std::set<std::string> kinds;
  for (int i = 0; i < 40; ++i) {
    const std::string d = random_scene(base_scene(), 1, i, 0).description;
    for (const char* k : {"from the bottom edge", "from the top edge", "wall across", "free wall",
                          "an L of walls", "in a pocket", "dead end", "boxes"})
      if (d.find(k) != std::string::npos) kinds.insert(k);
  }
  EXPECT_EQ(kinds.size(), 8u);
}

TEST(SceneJson, WhatIsWrittenReadsBackToTheSameScene) {
  const RandomScene r = random_scene(base_scene(), 4, 2, 0);
  const std::string text = scene_json_text(r.scene, r.description);
  const SceneDef back = parse_scene(text, "round-trip.json");
  EXPECT_EQ(scene_json_text(back, r.description), text);
  EXPECT_EQ(back.obstacles.size(), r.scene.obstacles.size());
  EXPECT_EQ(back.starts.size(), 6u);
  EXPECT_EQ(back.goal, r.scene.goal);
  EXPECT_EQ(back.time_step, r.scene.time_step);
  EXPECT_NE(text.find(r.description), std::string::npos);
}

}  // namespace
}  // namespace pushbench
