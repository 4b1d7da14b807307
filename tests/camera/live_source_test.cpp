// LiveSource: a blocking camera read on its own thread, the newest frame kept. The camera is the
// test's: it gives a frame only when let, so every state is known when it is asserted.
#include "camera/live_source.h"

#include <gtest/gtest.h>

#include <condition_variable>
#include <mutex>
#include <thread>

namespace pushbench::camera {
namespace {

/// A camera whose read blocks until the test lets the next frame through; each frame carries
/// its number in every pixel. After `count` frames it ends.
struct GatedCamera final : FrameSource {
  explicit GatedCamera(int count) : count(count) {}
  bool grab(double, GrayImage& out) override {
    std::unique_lock lk(mu);
    cv.wait(lk, [&] { return allowed > next || closing; });
    if (closing || next >= count) return false;
    out.width = out.height = 8;
    out.pixels.assign(64, static_cast<uint8_t>(next++));
    return true;
  }
  /// Lets `n` more frames through (and the end after the last).
  void let(int n) {
    {
      std::lock_guard lk(mu);
      allowed += n;
    }
    cv.notify_all();
  }
  void close() {
    {
      std::lock_guard lk(mu);
      closing = true;
    }
    cv.notify_all();
  }
  const int count;
  std::mutex mu;
  std::condition_variable cv;
  int allowed = 0, next = 0;
  bool closing = false;
};

template <class F>
void wait_until(F f) {
  while (!f()) std::this_thread::yield();  // a state, not a time
}

TEST(LiveSource, GrabGivesTheNewestFrameOnceAndSaysWhenOneCame) {
  auto owned = std::make_unique<GatedCamera>(8);
  GatedCamera& cam = *owned;
  camera::LiveSource live(std::move(owned));
  GrayImage f;
  EXPECT_FALSE(live.frame_waiting());
  EXPECT_FALSE(live.grab(1.0, f));  // nothing has come
  cam.let(5);
  wait_until([&] { return live.frames() == 5; });
  ASSERT_TRUE(live.frame_waiting());
  ASSERT_TRUE(live.grab(12.5, f));
  EXPECT_EQ(f.time, 12.5);    // stamped with the caller's clock
  EXPECT_EQ(f.pixels[0], 4);  // the newest, not the oldest queued
  EXPECT_FALSE(live.frame_waiting());
  EXPECT_FALSE(live.grab(13.0, f));  // taken: nothing until the next frame comes
  cam.let(1);
  wait_until([&] { return live.frame_waiting(); });
  ASSERT_TRUE(live.grab(13.5, f));
  EXPECT_EQ(f.pixels[0], 5);
  // The camera gives its last two and ends: ended, and the last frame is given once.
  cam.let(3);
  wait_until([&] { return live.ended(); });
  EXPECT_EQ(live.frames(), 8);
  ASSERT_TRUE(live.grab(20.0, f));
  EXPECT_EQ(f.pixels[0], 7);
  EXPECT_FALSE(live.grab(21.0, f));
}

TEST(LiveSource, ACameraThatNeverGivesAFrameHoldsNothingUp) {
  auto owned = std::make_unique<GatedCamera>(8);
  GatedCamera& cam = *owned;
  {
    camera::LiveSource live(std::move(owned));
    GrayImage f;
    for (int i = 0; i < 3; ++i) EXPECT_FALSE(live.grab(i, f));  // answers at once, no frame
    EXPECT_EQ(live.frames(), 0);
    cam.close();  // the device read returns (a camera unplugged): the source can be closed
  }
}

}  // namespace
}  // namespace pushbench::camera
