// The pushbench side of the fidelity table, asserted with the fidelity bounds.
#include "engine/fidelity/pushes.h"

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "engine/fidelity/check.h"
#include "engine/fidelity/paths.h"
#include "tests/test_util.h"

namespace pushbench {
namespace {

TEST(Fidelity, CanonicalPushesCoverTheBoxDiskLShapeAndScissors) {
  const auto pushes = canonical_pushes({test::object("box"), test::object("disk"),
                                        test::object("L-shape"), test::object("scissors")});
  int box = 0, disk = 0, other = 0;
  for (const auto& p : pushes) (p.object == "box" ? box : p.object == "disk" ? disk : other)++;
  EXPECT_EQ(box, 20);  // five offsets x four angles
  EXPECT_EQ(disk, 2);
  EXPECT_GE(other, 5);  // four sides each, less those a 5 cm pusher cannot stand at
}

TEST(Fidelity, RotationErrorIsAbsoluteNearZeroAndRelativeElsewhere) {
  const RotationError near_zero = rotation_error(0.05, 0.09);
  EXPECT_TRUE(near_zero.absolute);
  EXPECT_NEAR(near_zero.value, 0.04, 1e-12);
  EXPECT_TRUE(near_zero.within());
  EXPECT_FALSE(rotation_error(0.0, 0.06).within());  // 0.06 rad/m where none is due
  const RotationError large = rotation_error(2.0, 2.08);
  EXPECT_FALSE(large.absolute);
  EXPECT_NEAR(large.value, 0.04, 1e-12);
  EXPECT_TRUE(large.within());
  EXPECT_FALSE(rotation_error(2.0, 1.88).within());  // 6 % short
  EXPECT_FALSE(rotation_error(-2.0, 2.0).within());  // the wrong way round
}

TEST(Fidelity, PushbenchIsWithinFivePercentOfTheOracleOnEveryStickingPushAndStopsDead) {
  const SceneDef scene = test::quiet_scene();
  const std::vector<ObjectDef> objects = {test::object("box"), test::object("disk"),
                                          test::object("L-shape"), test::object("scissors")};
  const FidelityCheck check = check_fidelity(scene, objects, FidelityPushes{});
  EXPECT_EQ(check.pushes.size(), canonical_pushes(objects, scene.robot.radius).size());
  int sticking = 0;
  for (const PushCheck& c : check.pushes) {
    EXPECT_LT(c.run.drift, 0.001) << c.push.name;
    if (!c.oracle.sticking) continue;
    ++sticking;
    const double a = c.oracle.rotation_per_metre, r = c.run.rotation_per_metre;
    EXPECT_LT(std::abs(c.run.slip), 0.15) << c.push.name << ": the oracle says it sticks";
    EXPECT_NEAR(r, a, std::abs(a) < 0.1 ? 0.05 : 0.05 * std::abs(a)) << c.push.name;
  }
  EXPECT_GE(sticking, 15);
  EXPECT_EQ(check.sticking, sticking);
  EXPECT_EQ(check.within, sticking);
  // The box's cone at its face's centre and 2 cm off, each within 5 degrees.
  ASSERT_EQ(check.cones.size(), 2u);
  for (const ConeCheck& k : check.cones) EXPECT_LE(std::abs(k.difference), 5.0) << k.offset;
  EXPECT_TRUE(check.met());
}

TEST(Fidelity, SlidingStartsWithinFiveDegreesOfTheMotionCone) {
  const SceneDef scene = test::quiet_scene();
  const ObjectDef box = test::object("box");
  double left = 1e9;
  for (Vec2 q : box.outline) left = std::min(left, q.x);
  CanonicalPush p{"", "box", {left, 0.0}, {1, 0}, 0.0};
  const double cone = motion_cone(analytic_push(box, p, scene.robot.radius)).left_angle;
  // Inside by 5 degrees it sticks, outside by 5 it slides.
  p.angle = cone - deg2rad(5.0);
  EXPECT_LT(std::abs(simulate_push(scene, box, p, 0.05, 0.02).slip), 0.15);
  p.angle = cone + deg2rad(5.0);
  EXPECT_GT(std::abs(simulate_push(scene, box, p, 0.05, 0.02).slip), 0.15);
}

TEST(Fidelity, APushsPathRunsFromContactToRestAndSurvivesTheFile) {
  const SceneDef scene = test::quiet_scene();
  const ObjectDef box = test::object("box");
  double left = 1e9;
  for (Vec2 q : box.outline) left = std::min(left, q.x);
  const CanonicalPush p{"box centre", "box", {left, 0.0}, {1, 0}, 0.0};
  const PushRun r = simulate_push(scene, box, p, 0.05, 0.05);
  ASSERT_GE(r.object_path.size(), 30u);  // 1 s pushing and 1 s watching at 30 Hz
  ASSERT_EQ(r.object_path.size(), r.pusher_path.size());
  // A centred push: the box goes straight on along +x by about the pusher's travel, unturned.
  const double pushed = r.pusher_path.back().x - r.pusher_path.front().x;
  EXPECT_NEAR(pushed, 0.05, 0.002);
  EXPECT_NEAR(r.object_path.back().p.x - r.object_path.front().p.x, pushed, 0.002);
  EXPECT_NEAR(r.object_path.back().p.y, 0.0, 1e-3);
  EXPECT_NEAR(r.object_path.back().theta, 0.0, 0.01);

  const std::string text =
      push_paths_json({{p.name, "box", "pushbench", r.object_path, r.pusher_path}}, 0.05);
  const auto back = parse_push_paths(text, "mem.json");
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].label, "pushbench");
  ASSERT_EQ(back[0].object_path.size(), r.object_path.size());
  EXPECT_DOUBLE_EQ(back[0].object_path.back().p.x, r.object_path.back().p.x);
  EXPECT_DOUBLE_EQ(back[0].pusher_path.back().x, r.pusher_path.back().x);
}

TEST(Fidelity, BadPathFilesNameWhatIsWrong) {
  const auto error = [](const std::string& text) {
    try {
      parse_push_paths(text, "p.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error("{").find("p.json: not JSON"), std::string::npos);
  EXPECT_NE(error(R"({"runs": []})").find("not a push paths file"), std::string::npos);
  const std::string head = R"({"format": "pushbench push paths v1", "runs": [)";
  EXPECT_NE(error(head + R"({"push": "a", "object": "box", "label": "x",
                             "object_path": [[0, 0, 0], [1, "y", 0]], "pusher_path": [[0, 0]]}]})")
                .find("runs[0].object_path[1]: not a finite number"),
            std::string::npos);
  EXPECT_NE(error(head + R"({"push": "a", "object": "box", "label": "x", "object_path": [[0, 0]],
                             "pusher_path": [[0, 0]]}]})")
                .find("runs[0].object_path[0]: not [x, y, theta]"),
            std::string::npos);
  EXPECT_NE(error(head + R"({"push": "a", "label": "x"}]})").find("runs[0].object: missing"),
            std::string::npos);
  EXPECT_NE(error(head + R"({"push": "a", "object": "box", "label": "x", "object_path": []}]})")
                .find("runs[0].object_path: missing or empty"),
            std::string::npos);
}

}  // namespace
}  // namespace pushbench
