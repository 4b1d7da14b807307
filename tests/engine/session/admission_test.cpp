// The one rule for a goal, held against the session that asks it and against the re-plans of a
// delivery: a property over grids of goals in several scenes, not pinned cases.
#include "engine/deliver/admission.h"

#include <gtest/gtest.h>

#include "engine/core/rng.h"
#include "engine/session/session.h"
#include "tests/test_util.h"

namespace pushbench {
namespace {

/// The goals of a `columns` x `rows` grid over the table, its cells' centres.
std::vector<Vec2> grid(const SceneDef& s, int columns, int rows) {
  std::vector<Vec2> out;
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < columns; ++i)
      out.push_back({s.table_size.x * ((i + 0.5) / columns - 0.5),
                     s.table_size.y * ((j + 0.5) / rows - 0.5)});
  return out;
}

/// A batch session on `scene` with `object` and no strategy: a goal the rule admits is answered
/// 409 for the strategy (asked after the rule), one it refuses 422 with the rule's words; no
/// job starts either way.
SessionOptions no_strategy(const SceneDef& scene, const ObjectDef& object) {
  SessionOptions o;
  o.setup = Setup{scene, object};
  o.strategy_dir = test::fresh_temp_dir("admission-" + scene.name).string();
  o.speed = 0;
  o.publish = false;
  o.sync = false;
  return o;
}

struct Case {
  std::string scene, object;
};
void PrintTo(const Case& c, std::ostream* os) { *os << c.scene << " with " << c.object; }

class AdmissionGrid : public ::testing::TestWithParam<Case> {};

TEST_P(AdmissionGrid, TheSessionAnswersEveryGoalAsTheRuleDoes) {
  const SceneDef scene = test::scene(GetParam().scene);
  const ObjectDef object = test::object(GetParam().object);
  Session session(no_strategy(scene, object));
  int admitted = 0, refused = 0;
  for (const Vec2 g : grid(scene, 8, 6))
    for (const std::optional<double> heading : {std::optional<double>{}, std::optional(0.7)}) {
      Goal goal;
      goal.position = g;
      goal.heading = heading;
      const Admission a =
          admit(scene, object, session.rig().state().X_WO, goal, {kAdmitIterations, 1});
      Command c;
      c.kind = Command::Kind::kDeliver;
      c.goal = g;
      c.goal_heading = heading;
      c.method = "auto";
      const Reply r = session.run_job(c);
      if (a.admitted()) {
        ++admitted;
        EXPECT_EQ(r.code, Reply::Code::kConflict) << g.x << ", " << g.y << ": " << r.error;
        EXPECT_EQ(r.field, "strategy");
      } else {
        ++refused;
        EXPECT_EQ(r.code, Reply::Code::kUnprocessable) << g.x << ", " << g.y;
        EXPECT_EQ(r.field, "goal");
        EXPECT_EQ(r.error, a.why);
      }
    }
  // The grid asks both answers of every scene: the band along the table's edge has no room.
  EXPECT_GT(admitted, 10);
  EXPECT_GT(refused, 10);
}

TEST_P(AdmissionGrid, EveryReplanAsksTheGoalWhatTheRuleAsked) {
  // Whatever pose a delivery re-plans from, the goal's headings and clearances are the rule's:
  // a goal admitted stays admitted (the headings tried once turned with the object's own, and
  // a goal beside a box admitted at one heading was refused by a re-plan at another).
  const SceneDef scene = test::scene(GetParam().scene);
  const ObjectDef object = test::object(GetParam().object);
  Rng rng(7);
  int checked = 0;
  for (const Vec2 g : grid(scene, 12, 9)) {
    const std::string room = room_problem(scene, object, g);
    for (int k = 0; k < 6; ++k) {
      const Pose2 from{{rng.uniform(-0.5, 0.5) * scene.table_size.x,
                        rng.uniform(-0.5, 0.5) * scene.table_size.y},
                       rng.uniform(-kPi, kPi)};
      const PlanRequest r =
          way_request(scene.table_size, scene.obstacles, object.marker_footprint(), from, g);
      EXPECT_EQ(goal_fit_problem(r).empty(), room.empty()) << g.x << ", " << g.y;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 12 * 9 * 6);
}

INSTANTIATE_TEST_SUITE_P(Scenes, AdmissionGrid,
                         ::testing::Values(Case{"clutter", "L-shape"}, Case{"corridor", "scissors"},
                                           Case{"l-turn", "snake-shape"},
                                           Case{"narrow", "irregular-corner"},
                                           Case{"fig10", "L-shape"}),
                         [](const auto& info) {
                           std::string n = info.param.scene + "_" + info.param.object;
                           for (char& ch : n)
                             if (ch == '-') ch = '_';
                           return n;
                         });

}  // namespace
}  // namespace pushbench
