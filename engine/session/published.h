// What the session publishes for other threads: its state, the view, the job log, the strategy
// as it is now and the last results, copied in and out under one lock; the engine thread
// writes, the server's and the render thread's readers read.
#pragma once

#include <deque>
#include <memory>
#include <mutex>
#include <vector>

#include "engine/api/commands.h"
#include "engine/core/scene_view.h"
#include "engine/strategy/strategy.h"

namespace pushbench {

class Published {
 public:
  SessionState state() const;
  SceneView view() const;
  long ticks() const;
  /// Job log lines after `seq` (the last 500 are kept).
  std::vector<SessionEvent> events_since(long seq) const;
  std::shared_ptr<const PushStrategy> strategy() const;
  /// Adds a line to the job log, stamped with the published simulated time and `job`.
  void event(const std::string& kind, const std::string& text, long job);
  /// Keeps a finished job's result (the last 20).
  void add_result(const JobResult& r);
  /// The strategy as it is now, and its samples as the view draws them.
  void set_strategy(const PushStrategy& strategy);
  /// Publishes `state` and `view`; the results, the last event's number and the strategy's
  /// samples are filled in from what is published already.
  void set(SessionState state, SceneView view);

 private:
  mutable std::mutex mu_;
  SessionState state_;
  SceneView view_;
  std::vector<SampleView> sample_views_;
  std::deque<SessionEvent> events_;
  long event_seq_ = 0;
  std::shared_ptr<const PushStrategy> strategy_;
  std::vector<JobResult> results_;
};

}  // namespace pushbench
