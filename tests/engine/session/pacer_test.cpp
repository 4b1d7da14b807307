// The session's pace on a clock the test drives: when each tick is due, the deadlines it misses,
// and the queue that wakes the engine for commands or when a tick is due.
#include "engine/session/pacer.h"

#include <gtest/gtest.h>

#include <thread>

#include "engine/core/clock.h"
#include "engine/session/command_queue.h"
#include "engine/session/session.h"
#include "tests/test_util.h"

namespace pushbench {
namespace {

TEST(Pacer, TicksOnTimeMissNothingAndALateOneCatchesUp) {
  ManualClock clock(10.0);
  Pacer p(clock);
  const double step = 1.0 / 30.0;                        // a period at 1x
  EXPECT_DOUBLE_EQ(p.next_due(step, 1.0), 10.0 + step);  // anchored at the first tick
  clock.advance(step);
  EXPECT_DOUBLE_EQ(p.next_due(step, 1.0), 10.0 + 2 * step);
  EXPECT_EQ(p.misses(), 0);
  EXPECT_EQ(p.max_lateness(), 0.0);
  // Half a step late: late, but within its period, so no deadline missed.
  clock.advance(2.5 * step);
  p.next_due(step, 1.0);
  EXPECT_EQ(p.misses(), 0);
  EXPECT_NEAR(p.max_lateness(), 0.5 * step, 1e-12);
  // Three steps late: a deadline missed, and the next is due one step from now, not at once.
  clock.advance(4.0 * step);
  const double due = p.next_due(step, 1.0);
  EXPECT_EQ(p.misses(), 1);
  EXPECT_NEAR(due, clock.now(), 1e-12);
  EXPECT_NEAR(p.next_due(step, 1.0), clock.now() + step, 1e-12);
  // At 4x a tick is due a quarter period on; a restart anchors afresh.
  p.restart();
  EXPECT_NEAR(p.next_due(step, 4.0), clock.now() + step / 4, 1e-12);
}

TEST(CommandQueue, WakesWhenATickIsDueACommandComesOrItShutsDown) {
  ManualClock clock;
  CommandQueue q;
  std::atomic<int> woken{-1};
  std::thread waiter([&] { woken = static_cast<int>(q.wait_until(clock, 1.0)); });
  clock.advance(0.5);
  EXPECT_EQ(woken.load(), -1);  // not due yet (the waiter looks once a millisecond)
  clock.advance(0.6);
  waiter.join();
  EXPECT_EQ(woken.load(), static_cast<int>(CommandQueue::Woken::kDue));
  std::thread commands([&] { woken = static_cast<int>(q.wait_until(clock, 100.0)); });
  std::future<Reply> f = q.post(Command{});
  commands.join();
  EXPECT_EQ(woken.load(), static_cast<int>(CommandQueue::Woken::kCommands));
  ASSERT_EQ(q.take().size(), 1u);
  q.shutdown();
  EXPECT_EQ(q.wait_until(clock, 100.0), CommandQueue::Woken::kShutdown);
  EXPECT_EQ(q.post(Command{}).get().code, Reply::Code::kShutdown);
}

TEST(Session, PacedTicksFollowTheClockAndCommandsBetweenThemMissNoDeadline) {
  // The engine at 1x on a clock the test moves a period at a time: it ticks once per period,
  // and fifty commands posted between ticks are all answered without a tick starting late.
  ManualClock clock;
  SessionOptions o;
  o.object = "disk";
  o.strategy_dir = test::fresh_temp_dir("session-paced").string();
  o.speed = 1.0;
  o.clock = &clock;
  o.publish_period = 0.0;  // every tick published: the ticks the test reads are the engine's
  o.sync = false;
  Session session(o);
  std::thread engine([&] { session.run(); });
  const double period = session.state().period;
  auto ticks_reach = [&](long n) {
    while (session.ticks() < n) std::this_thread::yield();
  };
  ticks_reach(1);
  long before = -1;  // the ticks when the last round's commands were answered
  for (int round = 0; round < 10; ++round) {
    std::vector<std::future<Reply>> replies;
    for (int i = 0; i < 5; ++i) {
      Command p;
      p.kind = Command::Kind::kParams;
      p.k = 1 + (5 * round + i) % 15;
      replies.push_back(session.post(p));
    }
    for (auto& r : replies) EXPECT_TRUE(r.get().ok());  // answered while the tick waits
    const long now = session.ticks();                   // as published when they were answered
    if (before >= 0) {
      EXPECT_EQ(now, before + 1) << "one tick per period of the clock";
    }
    before = now;
    clock.advance(period);
    ticks_reach(now + 1);
  }
  const SessionState s = session.state();
  EXPECT_EQ(s.deadline_misses, 0);
  EXPECT_EQ(s.k, 1 + 49 % 15);  // the last params command took
  session.shutdown();
  engine.join();
}

}  // namespace
}  // namespace pushbench
