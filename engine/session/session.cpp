#include "engine/session/session.h"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <filesystem>

#include "engine/collect/collect.h"
#include "engine/core/clock.h"
#include "engine/core/error.h"
#include "engine/deliver/dipole.h"
#include "engine/deliver/planned.h"
#include "engine/scene/assets.h"

namespace pushbench {

namespace fs = std::filesystem;

namespace {
constexpr size_t kMaxEvents = 500;
constexpr size_t kMaxResults = 20;
constexpr size_t kMaxTrack = 20000;  // points per track kept for the view

void push_capped(std::vector<Vec2>& track, Vec2 p) {
  if (track.size() >= kMaxTrack) track.erase(track.begin(), track.begin() + kMaxTrack / 2);
  track.push_back(p);
}

template <typename... A>
std::string fmt(const char* f, A... a) {
  char buf[128];
  std::snprintf(buf, sizeof buf, f, a...);
  return buf;
}
}  // namespace

Session::Session(SessionOptions options) : opt_(std::move(options)) {
  if (!(opt_.speed >= 0.0) || !std::isfinite(opt_.speed))
    throw InputError("speed: must be >= 0 (0 = unpaced)");
  scene_spec_ = opt_.scene;
  object_spec_ = opt_.object;
  setup_ = opt_.setup ? *opt_.setup : load_setup(scene_spec_, object_spec_);
  speed_ = opt_.speed;
  delivery_ = opt_.delivery;
  strategy_path_ = opt_.strategy.empty()
                       ? (fs::path(opt_.strategy_dir) / (setup_.object.name + ".csv")).string()
                       : opt_.strategy;
  load_strategy_file();
  build_rig(opt_.start);
  publish_strategy();
  publish(true);
}

Session::~Session() = default;

void Session::build_rig(const std::string& start_name) {
  const bool first = resets_ == 0 && opt_.start_pose;
  const StartPose& start =
      first ? *opt_.start_pose : setup_.scene.start_named(start_name);  // throws InputError
  const uint64_t seed = opt_.seed + static_cast<uint64_t>(std::max<long>(0, resets_));
  rig_ = opt_.make_rig ? opt_.make_rig(setup_.scene, setup_.object, start, seed)
                       : std::make_unique<Rig>(setup_.scene, setup_.object, start, seed);
  ++resets_;
  start_ = start_name;
  rig_->set_tick_observer([this](const Rig& r) { on_tick(r); });
  robot_track_.clear();
  object_track_.clear();
  has_goal_ = false;
  goal_heading_.reset();
  robot_seen_ = object_seen_ = rig_->time();
  paced_ = false;
}

void Session::load_strategy_file() {
  strategy_ = PushStrategy{};
  if (opt_.preloaded) {
    strategy_ = *opt_.preloaded;
    return;
  }
  if (!fs::exists(strategy_path_)) {
    event("info", strategy_path_ + ": no strategy yet (collect one)");
    return;
  }
  std::string warning;
  strategy_ = load_strategy(strategy_path_, &warning);  // throws InputError naming the line
  if (!warning.empty()) event("info", warning);
  const auto named = strategy_.meta.find("object");
  if (named != strategy_.meta.end() && named->second != setup_.object.name)
    throw InputError(strategy_path_ + ": collected for '" + named->second + "', not '" +
                     setup_.object.name + "'");
  event("info", "strategy " + strategy_path_ + ": " + std::to_string(strategy_.samples.size()) +
                    " samples");
}

// ---------------------------------------------------------------------------------------------
// Any thread.

std::future<Reply> Session::post(Command c) {
  Pending p{std::move(c), {}};
  std::future<Reply> f = p.reply.get_future();
  {
    std::lock_guard lk(q_mu_);
    if (shutdown_) {
      p.reply.set_value({Reply::Code::kShutdown, "the server is shutting down", "", 0});
      return f;
    }
    queue_.push_back(std::move(p));
  }
  q_cv_.notify_all();
  return f;
}

SessionState Session::state() const {
  std::lock_guard lk(pub_mu_);
  return state_;
}

SceneView Session::view() const {
  std::lock_guard lk(pub_mu_);
  return view_;
}

std::vector<SessionEvent> Session::events_since(long seq) const {
  std::lock_guard lk(pub_mu_);
  std::vector<SessionEvent> out;
  for (const auto& e : events_)
    if (e.seq > seq) out.push_back(e);
  return out;
}

std::shared_ptr<const PushStrategy> Session::strategy() const {
  std::lock_guard lk(pub_mu_);
  return strategy_pub_;
}

long Session::ticks() const {
  std::lock_guard lk(pub_mu_);
  return state_.ticks;
}

void Session::note(const std::string& kind, const std::string& text) { event(kind, text); }

void Session::shutdown() {
  {
    std::lock_guard lk(q_mu_);
    shutdown_ = true;
  }
  q_cv_.notify_all();
}

bool Session::shutting_down() const {
  std::lock_guard lk(q_mu_);
  return shutdown_;
}

// ---------------------------------------------------------------------------------------------
// The engine thread.

void Session::run() {
  while (!shutting_down()) {
    if (next_job_) {
      run_pending_job();
      continue;
    }
    // Idle: the table goes on (the camera keeps tracking, the object settles), robot stopped.
    rig_->command(0.0, 0.0);
    try {
      rig_->tick();
    } catch (const JobStopped&) {
    } catch (const std::exception& e) {
      // The engine thread must go on serving (stop, reset) whatever one tick did.
      if (!idle_failed_)
        event("error", std::string("idle tick failed (reset the table): ") + e.what());
      idle_failed_ = true;
      std::unique_lock lk(q_mu_);
      q_cv_.wait_for(lk, std::chrono::milliseconds(100),
                     [&] { return !queue_.empty() || shutdown_; });
      lk.unlock();
      handle_commands();
      continue;
    }
    idle_failed_ = false;
  }
  rig_->command(0.0, 0.0);
  // Answer what is still queued.
  std::deque<Pending> left;
  {
    std::lock_guard lk(q_mu_);
    left.swap(queue_);
  }
  for (auto& p : left)
    p.reply.set_value({Reply::Code::kShutdown, "the server is shutting down", "", 0});
  publish(true);
}

Reply Session::run_job(const Command& c) {
  Reply r = accept(c, false);
  batch_ = true;  // a job that throws rethrows to the caller (exit codes of the batch commands)
  if (r.ok() && next_job_) run_pending_job();
  batch_ = false;
  return r;
}

void Session::on_tick(const Rig& rig) {
  if (opt_.on_tick) opt_.on_tick(rig);
  const TrackedState& s = rig.state();
  if (s.robot_fresh) robot_seen_ = rig.time();
  if (s.object_fresh) object_seen_ = rig.time();
  if (job_ != "idle") {
    push_capped(robot_track_, s.X_WR.p);
    push_capped(object_track_, s.X_WO.p);
  }
  if (opt_.publish) publish(false);
  pace();
}

void Session::pace() {
  if (speed_ <= 0.0) {  // batch: never waits
    handle_commands();
    return;
  }
  const auto step = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(rig_->period() / speed_));
  const Clock::time_point now = Clock::now();
  if (!paced_) {
    due_ = now;
    paced_ = true;
  }
  due_ += step;
  // The tick about to run was due at `due_`; more than a period behind it is a missed deadline.
  const double late = std::chrono::duration<double>(now - due_).count();
  if (late > 0) {
    max_late_ = std::max(max_late_, late);
    if (now - due_ > step) {
      ++misses_;
      due_ = now;  // catch up from here instead of racing through the backlog
    }
  }
  while (true) {
    handle_commands();  // may throw JobStopped
    std::unique_lock lk(q_mu_);
    if (shutdown_) break;
    if (!q_cv_.wait_until(lk, due_, [&] { return !queue_.empty() || shutdown_; })) break;  // due
  }
  handle_commands();
}

void Session::handle_commands() {
  std::deque<Pending> batch;
  {
    std::lock_guard lk(q_mu_);
    batch.swap(queue_);
  }
  const bool busy = job_ != "idle";
  for (auto& p : batch) {
    Reply r;
    try {
      r = accept(p.cmd, busy);
    } catch (const std::exception& e) {
      r = {Reply::Code::kBadInput, e.what(), "", 0};
    }
    r.tick = rig_->ticks();
    p.reply.set_value(r);
  }
  if (!batch.empty()) publish(true);
  if (busy && (stop_requested_ || shutting_down())) {
    rig_->command(0.0, 0.0);
    throw JobStopped(stop_requested_ ? "stopped by the operator" : "the server is shutting down");
  }
}

Reply Session::validate_goal(Vec2 g) const {
  if (!std::isfinite(g.x) || !std::isfinite(g.y))
    return {Reply::Code::kBadInput, "goal: not a finite point", "goal", 0};
  const Vec2 half = setup_.scene.table_size * 0.5;
  if (!setup_.scene.on_table(g))
    return {Reply::Code::kUnprocessable,
            "goal (" + fmt("%.3f, %.3f", g.x, g.y) + ") m is off the table (" +
                fmt("x in [%.2f, %.2f] m", -half.x, half.x) + ", " +
                fmt("y in [%.2f, %.2f] m", -half.y, half.y) + ")",
            "goal", 0};
  for (size_t i = 0; i < setup_.scene.obstacles.size(); ++i)
    if (contains(setup_.scene.obstacles[i], g))
      return {
          Reply::Code::kUnprocessable,
          "goal (" + fmt("%.3f, %.3f", g.x, g.y) + ") m lies inside obstacle " + std::to_string(i),
          "goal", 0};
  return {};
}

Reply Session::accept(const Command& c, bool busy) {
  using K = Command::Kind;
  using C = Reply::Code;
  if (c.kind == K::kStop) {
    if (busy) {
      stop_requested_ = true;
      rig_->command(0.0, 0.0);  // the robot halts at the next physics step
      event("info",
            "stop (" + c.source + "): stopping " + job_ + " (job " + std::to_string(job_id_) + ")");
      return {C::kOk, "", "", job_id_};
    }
    if (next_job_) {
      event("info",
            std::string("stop (") + c.source + "): cancelled " + command_name(next_job_->kind));
      next_job_.reset();
    }
    rig_->command(0.0, 0.0);
    return {};
  }
  if (Reply r = validate(c); !r.ok()) return r;
  if (c.kind == K::kParams) {
    if (c.k) delivery_.k = *c.k;
    if (c.kw) delivery_.kw = *c.kw;
    if (c.offset) delivery_.offset = *c.offset;
    if (c.speed && speed_ > 0.0) {
      speed_ = *c.speed;
      paced_ = false;  // re-anchor the schedule at the new rate
    }
    return {};
  }
  if (busy || next_job_) {
    const std::string running = busy ? job_ + " (job " + std::to_string(job_id_) + ")"
                                     : std::string(command_name(next_job_->kind)) + " (starting)";
    return {C::kConflict, "busy: " + running + " is running; stop it first", "",
            busy ? job_id_ : 0};
  }
  switch (c.kind) {
    case K::kDeliver: {
      if (Reply g = validate_goal(c.goal); !g.ok()) return g;
      if (c.method != "dipole" && strategy_.samples.empty())
        return {C::kConflict, "no strategy for '" + setup_.object.name + "' yet: collect one first",
                "strategy", 0};
      break;
    }
    case K::kCollect:
      break;
    case K::kReset:
      if (!c.name.empty() && c.name != "default" && !setup_.scene.starts.count(c.name)) {
        std::string known;
        for (const auto& [n, s] : setup_.scene.starts) known += (known.empty() ? "" : ", ") + n;
        return {C::kUnprocessable,
                "start '" + c.name + "' is not in scene '" + setup_.scene.name +
                    "' (known: " + (known.empty() ? "default" : "default, " + known) + ")",
                "start", 0};
      }
      break;
    case K::kObject:
    case K::kScene: {
      const char* kind = c.kind == K::kObject ? "objects" : "scenes";
      try {
        resolve_asset(c.name, kind);
      } catch (const InputError& e) {
        return {C::kUnprocessable, e.what(), "name", 0};
      }
      break;
    }
    case K::kStrategy: {
      if (!c.strategy) return {C::kBadInput, "strategy: no strategy given", "strategy", 0};
      const auto named = c.strategy->meta.find("object");
      if (named != c.strategy->meta.end() && named->second != setup_.object.name)
        return {C::kUnprocessable,
                "strategy was collected for '" + named->second + "', the table has '" +
                    setup_.object.name + "'",
                "object", 0};
      if (c.strategy->samples.empty())
        return {C::kUnprocessable, "strategy has no samples", "strategy", 0};
      break;
    }
    default:
      break;
  }
  next_job_ = c;
  next_job_id_value_ = next_job_id_++;
  return {C::kOk, "", "", next_job_id_value_};
}

void Session::run_pending_job() {
  const Command c = *next_job_;
  next_job_.reset();
  job_id_ = next_job_id_value_;
  job_ = command_name(c.kind);
  phase_.clear();
  progress_ = 0;
  job_t0_ = rig_->time();
  stop_requested_ = false;
  rig_->clear_tracking_lost();
  if (c.kind == Command::Kind::kDeliver || c.kind == Command::Kind::kCollect) {
    robot_track_.clear();
    object_track_.clear();
  }
  event("job_started",
        job_ + " (" + c.source + ")" +
            (c.kind == Command::Kind::kDeliver
                 ? " " + c.method + " to (" + fmt("%.3f, %.3f", c.goal.x, c.goal.y) + ") m"
                 : ""));
  publish(true);
  JobResult res;
  res.job = job_id_;
  res.kind = job_;
  res.goal = c.goal;
  try {
    switch (c.kind) {
      case Command::Kind::kDeliver:
        res = job_deliver(c);
        break;
      case Command::Kind::kCollect:
        res = job_collect(c);
        break;
      case Command::Kind::kReset:
        build_rig(c.name);
        res.outcome = "done";
        finish_job(res, "job_finished",
                   "reset the table to start '" + (c.name.empty() ? "default" : c.name) + "'");
        break;
      case Command::Kind::kObject:
      case Command::Kind::kScene: {
        const bool object = c.kind == Command::Kind::kObject;
        Setup next = object ? load_setup(scene_spec_, c.name) : load_setup(c.name, object_spec_);
        (object ? object_spec_ : scene_spec_) = c.name;
        setup_ = std::move(next);
        if (object) {
          strategy_path_ = (fs::path(opt_.strategy_dir) / (setup_.object.name + ".csv")).string();
          opt_.preloaded.reset();
          load_strategy_file();
          publish_strategy();
        }
        build_rig("");
        res.outcome = "done";
        finish_job(res, "job_finished",
                   c.kind == Command::Kind::kObject
                       ? "object '" + setup_.object.name + "' on the table"
                       : "scene '" + setup_.scene.name + "'");
        break;
      }
      case Command::Kind::kStrategy: {
        strategy_ = *c.strategy;
        save_strategy(strategy_, strategy_path_);
        publish_strategy();
        res.outcome = "done";
        res.samples = static_cast<int>(strategy_.samples.size());
        finish_job(res, "job_finished",
                   "strategy loaded: " + std::to_string(strategy_.samples.size()) +
                       " samples, saved to " + strategy_path_);
        break;
      }
      default:
        break;
    }
  } catch (const JobStopped& e) {
    rig_->command(0.0, 0.0);
    res.outcome = "stopped";
    res.time = rig_->time() - job_t0_;
    finish_job(res, "job_stopped", job_ + " stopped: " + e.what());
  } catch (const InputError& e) {
    rig_->command(0.0, 0.0);
    res.outcome = "failed";
    finish_job(res, "job_failed", job_ + " failed: " + e.what());
    if (batch_) end_job_and_rethrow();
  } catch (const PlantFault& e) {
    // The robot link was lost or the robot hit something: the robot has been told to stop.
    rig_->command(0.0, 0.0);
    res.outcome = "failed";
    res.time = rig_->time() - job_t0_;
    finish_job(res, "job_failed", job_ + " failed: " + e.what());
    if (batch_) end_job_and_rethrow();
  } catch (const std::exception& e) {
    rig_->command(0.0, 0.0);
    res.outcome = "failed";
    finish_job(res, "job_failed", job_ + " failed (internal error): " + e.what());
    if (batch_) end_job_and_rethrow();
  }
  regression_.reset();
  job_ = "idle";
  phase_.clear();
  stop_requested_ = false;
  publish(true);
}

void Session::end_job_and_rethrow() {
  regression_.reset();
  job_ = "idle";
  batch_ = false;
  throw;
}

JobResult Session::job_deliver(const Command& c) {
  JobResult res;
  res.job = job_id_;
  res.kind = "deliver";
  res.goal = c.goal;
  res.goal_heading = c.goal_heading;
  goal_ = c.goal;
  goal_heading_ = c.goal_heading;
  has_goal_ = true;
  rig_->tracker().set_goal(c.goal);
  deliver_d0_ = std::max(1e-6, norm(c.goal - rig_->state().X_WO.p));
  DeliveryRequest request;
  request.goal.position = c.goal;
  request.goal.heading = c.goal_heading;
  request.options = delivery_;
  request.object_radius = setup_.object.marker_bounding_radius();
  goal_tolerance_ = request.goal.tolerance;
  DeliveryResult r;
  if (c.method == "learned" || c.method == "planned") {
    regression_ = std::make_unique<KernelRegression>(strategy_.samples, SearchBackend::kKdTree,
                                                     regression_params(request.options));
    query_log_ = QueryLog{};
    regression_->set_log(&query_log_);
    if (c.method == "planned") {
      PlannedInputs in;
      in.footprint = setup_.object.marker_footprint();
      in.seed = static_cast<uint32_t>(opt_.seed);
      r = deliver_planned(*rig_, *regression_, request, in);
    } else {
      r = deliver_learned(*rig_, *regression_, request);
    }
  } else {
    r = deliver_dipole(*rig_, request);
  }
  regression_.reset();
  last_delivery_ = r;
  res.outcome = outcome_name(r.outcome);
  res.time = r.time;
  res.pushes = r.pushes;
  res.final_error = r.final_error;
  res.final_heading_error = r.final_heading_error;
  finish_job(
      res, r.success() ? "job_finished" : "job_failed",
      "deliver " + c.method + ": " + res.outcome + " in " +
          fmt("%.1f s, final error %.1f mm", r.time, r.final_error * 1000.0) +
          (c.goal_heading ? fmt(", heading off %.1f deg", rad2deg(r.final_heading_error)) : ""));
  return res;
}

JobResult Session::job_collect(const Command& c) {
  JobResult res;
  res.job = job_id_;
  res.kind = "collect";
  CollectParams cp = collect_params_for(setup_.object);
  const int have = strategy_.initial_count();
  cp.samples = std::max(0, c.samples - have);
  cp.evaluate = c.evaluate;
  cp.active = c.active;
  const uint64_t seed = opt_.seed + static_cast<uint64_t>(job_id_);
  if (strategy_.meta.empty()) {
    strategy_.meta = strategy_metadata(setup_.scene, setup_.object, cp, seed);
    strategy_.meta["created"] = utc_now();
  } else if (collection_of(strategy_.meta) != (c.active ? "active" : "random")) {
    // Samples of both kinds: the file says so, and experiments will not take it for either.
    strategy_.meta["collection"] =
        strategy_.samples.empty() ? (c.active ? "active" : "random") : "mixed";
  }
  collect_target_ = c.samples;
  queries_ = in_a_row_ = 0;
  curve_.clear();
  curve_samples_.clear();
  query_ok_.clear();
  event("info", "collect: seed " + std::to_string(seed) + ", " + std::to_string(have) +
                    " initial samples already, " + std::to_string(cp.samples) + " to go" +
                    (cp.evaluate ? ", then evaluation" : "") + (cp.active ? " (active)" : ""));
  // The file is complete before the first new row: appending continues a valid strategy, and
  // kill -9 loses at most the row in flight.
  fs::create_directories(fs::path(strategy_path_).parent_path().empty()
                             ? fs::path(".")
                             : fs::path(strategy_path_).parent_path());
  save_strategy(strategy_, strategy_path_);
  const std::unique_ptr<StrategyWriter> writer =
      StrategyWriter::append_to(strategy_path_, opt_.sync);
  KernelRegression reg(strategy_.samples);
  Rng rng(seed);
  CollectResult cr;
  try {
    cr = collect_strategy(
        *rig_, reg, cp, rng,
        [&](const PushSample& s) {
          writer->append(s);
          strategy_.samples.push_back(s);
          strategy_dirty_ = true;
        },
        [&](const CollectProgress& p) {
          if (p.queries > queries_) {
            query_ok_.push_back(p.in_a_row > 0);
            const size_t n = std::min<size_t>(10, query_ok_.size());
            int ok = 0;
            for (size_t i = query_ok_.size() - n; i < query_ok_.size(); ++i) ok += query_ok_[i];
            curve_.push_back(static_cast<float>(ok) / n);
            curve_samples_.push_back(static_cast<int>(strategy_.samples.size()));
          }
          queries_ = p.queries;
          in_a_row_ = p.in_a_row;
          phase_ = p.queries > 0 || p.initial >= cp.samples ? "evaluation" : "initial";
          progress_ = phase_ == "initial" ? (cp.samples ? double(p.initial) / cp.samples : 1.0)
                                          : double(p.in_a_row) / cp.consecutive;
        });
  } catch (const JobStopped&) {
    // Finish the file with what was collected, and say how much that was.
    CollectResult part;
    part.progress.sim_time = rig_->time() - job_t0_;
    part.progress.initial = strategy_.initial_count();
    part.progress.supplemental = static_cast<int>(strategy_.samples.size()) - part.progress.initial;
    add_collection_summary(strategy_.meta, part, strategy_.samples);
    strategy_.meta["stopped"] = "true";
    save_strategy(strategy_, strategy_path_);
    publish_strategy();
    throw;
  }
  add_collection_summary(strategy_.meta, cr, strategy_.samples);
  save_strategy(strategy_, strategy_path_);
  publish_strategy();
  res.outcome = !cp.evaluate ? "done" : cr.converged ? "converged" : "not_converged";
  res.time = cr.progress.sim_time;
  res.pushes = cr.progress.pushes;
  res.samples = static_cast<int>(strategy_.samples.size());
  finish_job(res, "job_finished",
             "collect: " + std::to_string(strategy_.samples.size()) + " samples (" +
                 std::to_string(cr.progress.supplemental) + " supplemental new), " +
                 std::to_string(cr.progress.queries) + " queries, " + res.outcome + ", saved to " +
                 strategy_path_);
  return res;
}

void Session::finish_job(const JobResult& r, const std::string& kind, const std::string& text) {
  {
    std::lock_guard lk(pub_mu_);
    results_.push_back(r);
    if (results_.size() > kMaxResults) results_.erase(results_.begin());
  }
  event(kind, text);
}

void Session::event(const std::string& kind, const std::string& text) {
  std::lock_guard lk(pub_mu_);
  SessionEvent e;
  e.seq = ++event_seq_;
  e.sim_time = state_.sim_time;  // the published time: event() runs on any thread
  e.kind = kind;
  e.text = text;
  e.job = job_id_;
  events_.push_back(std::move(e));
  while (events_.size() > kMaxEvents) events_.pop_front();
}

void Session::publish_strategy() {
  auto copy = std::make_shared<PushStrategy>(strategy_);
  std::vector<SampleView> views;
  views.reserve(strategy_.samples.size());
  for (const auto& s : strategy_.samples) views.push_back({s.p, s.p + s.r, s.p + s.s});
  std::lock_guard lk(pub_mu_);
  strategy_pub_ = std::move(copy);
  sample_views_ = std::move(views);
  strategy_dirty_ = false;
}

void Session::publish(bool force) {
  const Clock::time_point now = Clock::now();
  if (!force && now - last_publish_ < std::chrono::duration<double>(opt_.publish_period)) return;
  last_publish_ = now;
  if (strategy_dirty_) publish_strategy();
  const Rig& rig = *rig_;
  const TrackedState& ts = rig.state();
  SceneView v = make_scene_view(rig);
  v.robot_track = robot_track_;
  v.object_track = object_track_;
  if (regression_ && query_log_.queries > 0) {
    const auto& samples = regression_->samples();
    for (size_t i = 0; i < query_log_.indices.size(); ++i) {
      const PushSample& s = samples[query_log_.indices[i]];
      v.chosen.push_back({{s.p, s.p + s.r, s.p + s.s}, query_log_.weights[i]});
    }
  }
  if (has_goal_ && !v.activity.has_goal) {
    v.activity.has_goal = true;
    v.activity.goal = goal_;
    v.activity.goal_heading = goal_heading_;
    v.activity.success_radius = goal_tolerance_;
  }
  if (job_ == "idle") {
    v.activity.job.clear();
    v.activity.phase.clear();
    v.activity.has_push = v.activity.has_circle = false;
  }
  v.activity.samples = static_cast<int>(strategy_.samples.size());

  std::lock_guard lk(pub_mu_);
  v.samples = sample_views_;
  view_ = std::move(v);
  SessionState& s = state_;
  s.scene = setup_.scene.name;
  s.object = setup_.object.name;
  s.start = start_.empty() ? "default" : start_;
  s.starts.clear();
  for (const auto& [name, pose] : setup_.scene.starts) s.starts.push_back(name);
  s.tracker = opt_.tracker;
  s.table_size = setup_.scene.table_size;
  s.sim_time = rig.time();
  s.ticks = rig.ticks();
  s.speed = speed_;
  s.period = rig.period();
  s.job = job_;
  s.job_id = job_ == "idle" ? 0 : job_id_;
  s.phase = job_ == "idle" ? "" : !phase_.empty() ? phase_ : rig.activity().phase;
  if (job_ == "deliver")
    progress_ = std::clamp(1.0 - norm(goal_ - ts.X_WO.p) / deliver_d0_, 0.0, 1.0);
  s.progress = job_ == "idle" ? 0.0 : progress_;
  s.robot = ts.X_WR;
  s.object = setup_.object.name;
  s.object_pose = ts.X_WO;
  s.has_goal = has_goal_;
  s.goal = goal_;
  s.goal_heading = goal_heading_;
  s.default_goal = setup_.scene.goal;
  s.tracking.robot_fresh = ts.robot_fresh;
  s.tracking.object_fresh = ts.object_fresh;
  s.tracking.robot_age = rig.time() - robot_seen_;
  s.tracking.object_age = rig.time() - object_seen_;
  s.tracking.deadman_stops = rig.deadman_stops();
  s.tracking.deadman_time = rig.deadman_time();
  s.tracking.lost = rig.tracking_lost();
  s.tracking.rejections = rig_->tracker().rejections();
  s.strategy_path = strategy_path_;
  s.collection = collection_of(strategy_.meta);
  s.samples = static_cast<int>(strategy_.samples.size());
  s.initial = strategy_.initial_count();
  s.supplemental = s.samples - s.initial;
  s.collect_target = collect_target_;
  s.queries = queries_;
  s.in_a_row = in_a_row_;
  s.success_curve = curve_;
  s.curve_samples = curve_samples_;
  s.k = delivery_.k;
  s.kw = delivery_.kw;
  s.offset = delivery_.offset;
  s.results = results_;
  s.deadline_misses = misses_;
  s.max_lateness = max_late_;
  s.last_event = event_seq_;
}

}  // namespace pushbench
