#include "engine/session/published.h"

namespace pushbench {

namespace {
constexpr size_t kMaxEvents = 500;
constexpr size_t kMaxResults = 20;
}  // namespace

SessionState Published::state() const {
  std::lock_guard lk(mu_);
  return state_;
}

SceneView Published::view() const {
  std::lock_guard lk(mu_);
  return view_;
}

long Published::ticks() const {
  std::lock_guard lk(mu_);
  return state_.ticks;
}

std::vector<SessionEvent> Published::events_since(long seq) const {
  std::lock_guard lk(mu_);
  std::vector<SessionEvent> out;
  for (const auto& e : events_)
    if (e.seq > seq) out.push_back(e);
  return out;
}

std::shared_ptr<const PushStrategy> Published::strategy() const {
  std::lock_guard lk(mu_);
  return strategy_;
}

void Published::event(const std::string& kind, const std::string& text, long job) {
  std::lock_guard lk(mu_);
  SessionEvent e;
  e.seq = ++event_seq_;
  e.sim_time = state_.sim_time;  // the published time: events come from any thread
  e.kind = kind;
  e.text = text;
  e.job = job;
  events_.push_back(std::move(e));
  while (events_.size() > kMaxEvents) events_.pop_front();
}

void Published::add_result(const JobResult& r) {
  std::lock_guard lk(mu_);
  results_.push_back(r);
  if (results_.size() > kMaxResults) results_.erase(results_.begin());
}

void Published::set_strategy(const PushStrategy& strategy) {
  auto copy = std::make_shared<PushStrategy>(strategy);
  std::vector<SampleView> views;
  views.reserve(strategy.samples.size());
  for (const auto& s : strategy.samples) views.push_back({s.p, s.p + s.r, s.p + s.s});
  std::lock_guard lk(mu_);
  strategy_ = std::move(copy);
  sample_views_ = std::move(views);
}

void Published::set(SessionState state, SceneView view) {
  std::lock_guard lk(mu_);
  view.samples = sample_views_;
  view_ = std::move(view);
  state.results = results_;
  state.last_event = event_seq_;
  state_ = std::move(state);
}

}  // namespace pushbench
