// What every link plant does, on a clock the test drives: a robot played by the test answers
// (or does not) each command as the plant reads, and the clock moves only as the plant waits, so
// the periods, the lost link and the controller's own silence are exact states, not wall-time
// windows.
#include "link/plant/link_plant.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/core/clock.h"
#include "link/protocol/udp_protocol.h"
#include "link/transport/udp_link.h"
#include "tests/link/test_disk.h"

namespace pushbench::link {
namespace {

/// A plant over a robot played by the test on `clock`: each command sent is answered at the
/// plant's next read while `answering`; a read of `timeout_ms` moves the clock by that much.
class ScriptedPlant final : public LinkPlant {
 public:
  explicit ScriptedPlant(ManualClock& clock)
      : LinkPlant("test:robot", SceneDef{}, test_disk(), clock), clock_(clock) {}
  bool answering = true;
  uint8_t bits = 0;
  int sends = 0, stops = 0, pending = 0;

 private:
  void send(double v, double omega, int64_t) override {
    ++sends;
    stops += v == 0.0 && omega == 0.0;
    ++pending;
  }
  bool receive(int timeout_ms, int64_t) override {
    if (answering && pending > 0) {
      pending = 0;
      return true;
    }
    clock_.advance(timeout_ms / 1000.0);
    return false;
  }
  uint8_t bumps() const override { return bits; }
  ManualClock& clock_;
};

TEST(LinkPlant, APeriodLastsItsTimeAndSendsTheHeldCommandOnce) {
  ManualClock clock;
  ScriptedPlant p(clock);
  const SceneDef scene;
  const double period = scene.substeps() * scene.time_step;
  p.command(0.05, 0.0);  // a new command goes at once
  EXPECT_EQ(p.sends, 1);
  for (int i = 1; i <= 6; ++i) {
    const double t0 = p.time();
    p.advance(scene.substeps());
    // A period, to the millisecond its reads wait in (the deadline is a whole millisecond).
    EXPECT_NEAR(p.time() - t0, period, 0.0011) << i;
  }
  EXPECT_EQ(p.sends, 6);  // the first period's at the command, then one each period
  EXPECT_EQ(p.stops, 0);
}

TEST(LinkPlant, ALinkGoneQuietIsLostAt250msWithAPeriodsCommandsUnansweredAndTheRobotToldToStop) {
  ManualClock clock;
  ScriptedPlant p(clock);
  const SceneDef scene;
  p.command(0.05, 0.0);
  for (int i = 0; i < 3; ++i) p.advance(scene.substeps());
  const int64_t heard = p.heard_ms();
  ASSERT_GE(heard, 0);
  p.answering = false;
  const int stops_before = p.stops;
  try {
    for (int i = 0; i < 100; ++i) p.advance(scene.substeps());
    FAIL() << "the link was never lost";
  } catch (const PlantFault& e) {
    const int64_t quiet = static_cast<int64_t>(std::floor(p.time() * 1000.0)) - p.heard_ms();
    EXPECT_GE(quiet, kLinkLost_ms) << e.what();
    EXPECT_LE(quiet, kLinkLost_ms + 1) << e.what();  // the first read after the silence
    EXPECT_NE(std::string(e.what()).find("robot link lost"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("7 commands unanswered"), std::string::npos) << e.what();
  }
  EXPECT_EQ(p.heard_ms(), heard);
  EXPECT_EQ(p.stops - stops_before, 3);  // told to stop, three times
}

TEST(LinkPlant, TheControllersOwnSilenceIsNotALostLink) {
  // A controller stalled (a slow frame on a busy machine) sends nothing for longer than the
  // link's 250 ms: the robot was not refused an answer, so the link is not lost, and spoken to
  // again, it answers.
  ManualClock clock;
  ScriptedPlant p(clock);
  const SceneDef scene;
  p.command(0.05, 0.0);
  for (int i = 0; i < 3; ++i) p.advance(scene.substeps());
  clock.advance((kLinkLost_ms + 150) / 1000.0);
  EXPECT_NO_THROW(p.drain(20));
  const int64_t heard = p.heard_ms();
  EXPECT_NO_THROW(for (int i = 0; i < 3; ++i) p.advance(scene.substeps()));
  EXPECT_GT(p.heard_ms(), heard);
}

TEST(LinkPlant, OnTheCamerasClockAPeriodEndsWithTheNextFrameNotBeforeHalfAPeriod) {
  ManualClock clock;
  ScriptedPlant p(clock);
  const SceneDef scene;
  const double period = scene.substeps() * scene.time_step;
  double frame_at = 0.3 * period;  // a frame ready early: the period still lasts half of itself
  p.set_frame_clock([&] { return p.time() >= frame_at; });
  p.advance(scene.substeps());
  EXPECT_NEAR(p.time(), 0.5 * period, 0.0015);
  frame_at = p.time() + 0.8 * period;  // the next one 0.8 periods on: the period ends with it
  const double t0 = p.time();
  p.advance(scene.substeps());
  EXPECT_NEAR(p.time() - t0, 0.8 * period, 0.0015);
  frame_at = 1e9;  // no frame: a tenth late after a period a frame ended, then full periods
  const double t1 = p.time();
  p.advance(scene.substeps());
  EXPECT_NEAR(p.time() - t1, 1.1 * period, 0.0015);
  const double t2 = p.time();
  p.advance(scene.substeps());
  EXPECT_NEAR(p.time() - t2, period, 0.0015);
}

TEST(LinkPlant, ABumpAwayFromTheObjectOrAWheelDropStopsTheJob) {
  ManualClock clock;
  ScriptedPlant p(clock);
  const SceneDef scene;
  p.advance(scene.substeps());  // heard
  TrackedState touching;        // robot rim on the disk's edge
  touching.X_WR = {{-(scene.robot.radius + 0.05), 0.0}, 0.0};
  TrackedState far = touching;
  far.X_WR.p.x = -0.4;
  p.bits = kBumpLeft | kBumpRight;
  EXPECT_NO_THROW(p.tracked(touching));  // pushing: the bumper is meant to be pressed
  const int stops = p.stops;
  try {
    p.tracked(far);
    FAIL() << "no fault";
  } catch (const PlantFault& e) {
    EXPECT_NE(std::string(e.what()).find("not the object"), std::string::npos) << e.what();
  }
  EXPECT_EQ(p.stops - stops, 3);
  p.bits = kBumpWheelDropLeft;
  EXPECT_THROW(p.tracked(touching), PlantFault);
}

}  // namespace
}  // namespace pushbench::link
