// The session's command queue: commands posted from any thread, taken by the engine thread
// between its ticks, each answered through its future.
#pragma once

#include <condition_variable>
#include <deque>
#include <future>
#include <mutex>

#include "engine/api/commands.h"
#include "engine/core/clock.h"

namespace pushbench {

class CommandQueue {
 public:
  struct Pending {
    Command cmd;
    std::promise<Reply> reply;
  };
  /// Queues `c`; after shutdown() it is answered kShutdown at once.
  std::future<Reply> post(Command c);
  /// Everything queued, oldest first.
  std::deque<Pending> take();
  enum class Woken { kDue, kCommands, kShutdown };
  /// Waits until `clock` reads `t` (s), a command is queued or shutdown() is called.
  Woken wait_until(const MonotonicClock& clock, double t);
  void shutdown();
  bool shutting_down() const;
  /// Answers every command still queued kShutdown.
  void refuse_all();

 private:
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::deque<Pending> queue_;
  bool shutdown_ = false;
};

}  // namespace pushbench
