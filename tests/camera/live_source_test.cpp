// LiveSource: a blocking camera read on its own thread, the newest frame kept. Waits are for
// states (frames counted), bounded only against a hang.
#include "camera/live_source.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

namespace pushbench::camera {
namespace {

/// A camera whose read blocks 5 ms and whose frames carry their number in every pixel; it
/// stops after `count` frames.
struct NumberedCamera final : FrameSource {
  explicit NumberedCamera(int count) : count(count) {}
  bool grab(double, GrayImage& out) override {
    if (next >= count) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    out.width = out.height = 8;
    out.pixels.assign(64, static_cast<uint8_t>(next++));
    return true;
  }
  int count;
  std::atomic<int> next{0};
};

template <class F>
bool wait_until(F f) {
  for (int i = 0; i < 6000; ++i) {  // 60 s: a hang bound
    if (f()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

TEST(LiveSource, GrabGivesTheNewestFrameOnceAndSaysWhenOneCame) {
  camera::LiveSource live(std::make_unique<NumberedCamera>(200));
  GrayImage f;
  ASSERT_TRUE(wait_until([&] { return live.frames() >= 5; }));
  ASSERT_TRUE(live.frame_waiting());
  ASSERT_TRUE(live.grab(12.5, f));
  EXPECT_EQ(f.time, 12.5);  // stamped with the caller's clock
  // The newest, not the oldest queued: at least the 5th (number 4), never the first.
  EXPECT_GE(f.pixels[0], 4);
  const int first = f.pixels[0];
  // Taken: nothing waits until the next frame comes.
  if (!live.frame_waiting()) {
    EXPECT_FALSE(live.grab(13.0, f));
  }
  ASSERT_TRUE(wait_until([&] { return live.frame_waiting(); }));
  ASSERT_TRUE(live.grab(13.5, f));
  EXPECT_GT(f.pixels[0], first);
  // The camera stops: ended, and the last frame is given once.
  ASSERT_TRUE(wait_until([&] { return live.ended(); }));
  EXPECT_EQ(live.frames(), 200);
  if (live.frame_waiting()) {
    ASSERT_TRUE(live.grab(20.0, f));
    EXPECT_EQ(f.pixels[0], 199);
  }
  EXPECT_FALSE(live.grab(21.0, f));
}

}  // namespace
}  // namespace pushbench::camera
