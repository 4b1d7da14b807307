#include "engine/core/clock.h"

#include <chrono>

namespace pushbench {

namespace {
class SteadyClock final : public MonotonicClock {
 public:
  double now() const override {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - origin_).count();
  }
  bool wait_until(double t, std::condition_variable& cv, std::unique_lock<std::mutex>& lock,
                  const std::function<bool()>& ready) const override {
    const auto at = origin_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                  std::chrono::duration<double>(t));
    return cv.wait_until(lock, at, ready);
  }

 private:
  const std::chrono::steady_clock::time_point origin_ = std::chrono::steady_clock::now();
};
}  // namespace

const MonotonicClock& steady_clock() {
  static const SteadyClock clock;
  return clock;
}

bool ManualClock::wait_until(double t, std::condition_variable& cv,
                             std::unique_lock<std::mutex>& lock,
                             const std::function<bool()>& ready) const {
  while (!ready() && now() < t) cv.wait_for(lock, std::chrono::milliseconds(1));
  return ready();
}

}  // namespace pushbench
