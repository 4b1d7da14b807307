#include "engine/session/command_queue.h"

namespace pushbench {

namespace {
Reply shutting_down_reply() {
  return {Reply::Code::kShutdown, "the server is shutting down", "", 0};
}
}  // namespace

std::future<Reply> CommandQueue::post(Command c) {
  Pending p{std::move(c), {}};
  std::future<Reply> f = p.reply.get_future();
  {
    std::lock_guard lk(mu_);
    if (shutdown_) {
      p.reply.set_value(shutting_down_reply());
      return f;
    }
    queue_.push_back(std::move(p));
  }
  cv_.notify_all();
  return f;
}

std::deque<CommandQueue::Pending> CommandQueue::take() {
  std::deque<Pending> out;
  std::lock_guard lk(mu_);
  out.swap(queue_);
  return out;
}

CommandQueue::Woken CommandQueue::wait_until(const MonotonicClock& clock, double t) {
  std::unique_lock lk(mu_);
  if (shutdown_) return Woken::kShutdown;
  if (!clock.wait_until(t, cv_, lk, [&] { return !queue_.empty() || shutdown_; }))
    return Woken::kDue;
  return shutdown_ ? Woken::kShutdown : Woken::kCommands;
}

void CommandQueue::shutdown() {
  {
    std::lock_guard lk(mu_);
    shutdown_ = true;
  }
  cv_.notify_all();
}

bool CommandQueue::shutting_down() const {
  std::lock_guard lk(mu_);
  return shutdown_;
}

void CommandQueue::refuse_all() {
  for (Pending& p : take()) p.reply.set_value(shutting_down_reply());
}

}  // namespace pushbench
