// Where the render thread leaves each encoded frame of the workbench view for the viewers: the
// newest frame only, and a wake-up for each viewer. A viewer that is busy sending skips frames;
// nothing here ever waits for a viewer.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>

namespace pushbench::server {

class FrameHub {
 public:
  struct Frame {
    long seq = 0;                             // 0 = none yet
    std::shared_ptr<const std::string> jpeg;  // JPEG bytes
  };
  /// Replaces the newest frame and wakes every subscriber (which must not block).
  void publish(std::shared_ptr<const std::string> jpeg) {
    std::map<long, std::function<void()>> wake;
    {
      std::lock_guard lk(mu_);
      latest_ = {latest_.seq + 1, std::move(jpeg)};
      wake = subscribers_;
    }
    for (auto& [id, f] : wake) f();
  }
  Frame latest() const {
    std::lock_guard lk(mu_);
    return latest_;
  }
  long subscribe(std::function<void()> on_frame) {
    std::lock_guard lk(mu_);
    subscribers_[++next_id_] = std::move(on_frame);
    return next_id_;
  }
  void unsubscribe(long id) {
    std::lock_guard lk(mu_);
    subscribers_.erase(id);
  }

 private:
  mutable std::mutex mu_;
  Frame latest_;
  std::map<long, std::function<void()>> subscribers_;
  long next_id_ = 0;
};

}  // namespace pushbench::server
