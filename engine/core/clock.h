// Clocks. What must read the time or wait for it takes a MonotonicClock, so that a test can
// drive it; results run on simulated time and read none. utc_now() stamps file metadata only.
#pragma once

#include <atomic>
#include <condition_variable>
#include <ctime>
#include <functional>
#include <mutex>
#include <string>

namespace pushbench {

/// A monotonic clock (s from an origin of its own).
class MonotonicClock {
 public:
  virtual ~MonotonicClock() = default;
  virtual double now() const = 0;
  /// Waits on `cv` (`lock` held, as cv.wait does) until now() >= `t` or `ready()` holds;
  /// returns ready().
  virtual bool wait_until(double t, std::condition_variable& cv, std::unique_lock<std::mutex>& lock,
                          const std::function<bool()>& ready) const = 0;
};

/// The machine's steady clock.
const MonotonicClock& steady_clock();

/// A clock that moves only when told: a test drives what reads it and waits on it, step by
/// step. Its waits look at it once a millisecond.
class ManualClock final : public MonotonicClock {
 public:
  explicit ManualClock(double start = 0.0) : t_(start) {}
  double now() const override { return t_.load(); }
  bool wait_until(double t, std::condition_variable& cv, std::unique_lock<std::mutex>& lock,
                  const std::function<bool()>& ready) const override;
  void advance(double seconds) { t_ = t_.load() + seconds; }

 private:
  std::atomic<double> t_;
};

/// Now as ISO 8601 UTC, "2026-12-16T19:45:00Z".
inline std::string utc_now() {
  char buf[32];
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace pushbench
