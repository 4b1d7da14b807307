// The session's engine thread: its loop (idle ticks, jobs), the pace between ticks, and what it
// answers each command. The jobs are in session_jobs.cpp, what it publishes in
// session_publish.cpp.
#include "engine/session/session.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "engine/core/error.h"
#include "engine/deliver/admission.h"
#include "engine/scene/assets.h"
#include "engine/session/text.h"

namespace pushbench {

namespace fs = std::filesystem;

Session::Session(SessionOptions options)
    : opt_(std::move(options)), clock_(opt_.clock ? *opt_.clock : steady_clock()), pacer_(clock_) {
  if (!(opt_.speed >= 0.0) || !std::isfinite(opt_.speed))
    throw InputError("speed: must be >= 0 (0 = unpaced)");
  scene_spec_ = opt_.scene;
  object_spec_ = opt_.object;
  setup_ = opt_.setup ? *opt_.setup : load_setup(scene_spec_, object_spec_);
  start_scene_name_ = setup_.scene.name;
  start_object_name_ = setup_.object.name;
  speed_ = opt_.speed;
  delivery_ = opt_.delivery;
  load_strategy();
  build_rig(opt_.start);
  if (opt_.publish) room_ = goal_room(setup_.scene, setup_.object);
  publish_strategy();
  publish(true);
}

Session::~Session() = default;

std::string Session::api_asset(const std::string& name, bool object) const {
  // Names from a client are asset names, never paths; the files given at the start, by their
  // spec or their own name, may be chosen again.
  const std::string& spec = object ? opt_.object : opt_.scene;
  const std::string& started = object ? start_object_name_ : start_scene_name_;
  if (!spec.empty() && (name == spec || name == started)) return spec;
  return resolve_asset_name(name, object ? "objects" : "scenes");
}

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
  pacer_.restart();
}

/// The object's strategy: the one given, or the file (the one named, or DIR/OBJECT.csv).
void Session::load_strategy() {
  const std::string path =
      opt_.strategy.empty() ? (fs::path(opt_.strategy_dir) / (setup_.object.name + ".csv")).string()
                            : opt_.strategy;
  if (opt_.preloaded) {
    store_.use(*opt_.preloaded, path);
    return;
  }
  store_.load(path, setup_.object.name, [this](const std::string& text) { event("info", text); });
}

// ---------------------------------------------------------------------------------------------
// The engine thread.

bool Session::stop_robot() noexcept {
  for (int attempt = 0; attempt < 2; ++attempt) {
    try {
      rig_->command(0.0, 0.0);
      return true;
    } catch (...) {
    }
  }
  return false;
}

void Session::run() {
  while (!queue_.shutting_down()) {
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
      queue_.wait_until(clock_, clock_.now() + 0.1);
      handle_commands();
      continue;
    }
    idle_failed_ = false;
  }
  rig_->command(0.0, 0.0);
  queue_.refuse_all();  // answer what is still queued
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
  constexpr size_t kMaxTrack = 20000;  // points per track kept for the view
  auto push_capped = [](std::vector<Vec2>& track, Vec2 p) {
    if (track.size() >= kMaxTrack) track.erase(track.begin(), track.begin() + kMaxTrack / 2);
    track.push_back(p);
  };
  if (opt_.on_tick) opt_.on_tick(rig);
  // What the job says as it goes, each note once.
  const std::vector<std::string>& notes = rig.activity().notes;
  if (notes.size() < notes_said_) notes_said_ = 0;  // a job's activity started afresh
  for (; notes_said_ < notes.size(); ++notes_said_) event("info", notes[notes_said_]);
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

/// Between two ticks: the commands that came, and (paced) the wait until the next is due.
void Session::pace() {
  if (speed_ <= 0.0) {  // batch: never waits
    handle_commands();
    return;
  }
  const double due = pacer_.next_due(rig_->period(), speed_);
  while (true) {
    handle_commands();  // may throw JobStopped
    if (queue_.wait_until(clock_, due) != CommandQueue::Woken::kCommands) break;
  }
  handle_commands();
}

void Session::handle_commands() {
  std::deque<CommandQueue::Pending> batch = queue_.take();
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
  if (busy && (stop_requested_ || queue_.shutting_down())) {
    rig_->command(0.0, 0.0);
    throw JobStopped(stop_requested_ ? "stopped by the operator" : "the server is shutting down");
  }
}

Reply Session::accept_stop(const Command& c, bool busy) {
  if (busy) {
    stop_requested_ = true;
    rig_->command(0.0, 0.0);  // the robot halts at the next physics step
    event("info",
          "stop (" + c.source + "): stopping " + job_ + " (job " + std::to_string(job_id_) + ")");
    return {Reply::Code::kOk, "", "", job_id_};
  }
  if (next_job_) {
    event("info",
          std::string("stop (") + c.source + "): cancelled " + command_name(next_job_->kind));
    next_job_.reset();
  }
  rig_->command(0.0, 0.0);
  return {};
}

/// What a job's command needs of the table as it is: the goal on it, a strategy to deliver
/// with, the start in the scene, the asset there, a strategy of this object.
Reply Session::check_job(const Command& c) const {
  using K = Command::Kind;
  using C = Reply::Code;
  switch (c.kind) {
    case K::kDeliver:
      if (c.method != "dipole" && store_.strategy().samples.empty())
        return {C::kConflict, "no strategy for '" + setup_.object.name + "' yet: collect one first",
                "strategy", 0};
      return {};
    case K::kReset:
      if (!c.name.empty() && c.name != "default" && !setup_.scene.starts.count(c.name)) {
        std::string known;
        for (const auto& [n, s] : setup_.scene.starts) known += (known.empty() ? "" : ", ") + n;
        return {C::kUnprocessable,
                "start '" + c.name + "' is not in scene '" + setup_.scene.name +
                    "' (known: " + (known.empty() ? "default" : "default, " + known) + ")",
                "start", 0};
      }
      return {};
    case K::kObject:
    case K::kScene:
      try {
        api_asset(c.name, c.kind == K::kObject);
      } catch (const InputError& e) {
        return {C::kUnprocessable, e.what(), "name", 0};
      }
      return {};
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
      return {};
    }
    default:
      return {};
  }
}

Reply Session::admit_goal(const Command& c) {
  next_admission_ = Admission{};
  if (c.kind != Command::Kind::kDeliver) return {};
  if (!std::isfinite(c.goal.x) || !std::isfinite(c.goal.y))
    return {Reply::Code::kBadInput, "goal: not a finite point", "goal", 0};
  Goal g;
  g.position = c.goal;
  g.heading = c.goal_heading;
  next_admission_ = admit(setup_.scene, setup_.object, rig_->state().X_WO, g,
                          {kAdmitIterations, static_cast<uint32_t>(opt_.seed)});
  if (next_admission_.admitted()) return {};
  return {Reply::Code::kUnprocessable, next_admission_.why, "goal", 0};
}

Reply Session::accept(const Command& c, bool busy) {
  using K = Command::Kind;
  if (c.kind == K::kStop) return accept_stop(c, busy);
  if (Reply r = validate(c); !r.ok()) return r;
  if (c.kind == K::kParams) {
    if (c.k) delivery_.k = *c.k;
    if (c.kw) delivery_.kw = *c.kw;
    if (c.offset) delivery_.offset = *c.offset;
    if (c.speed && speed_ > 0.0) {
      speed_ = *c.speed;
      pacer_.restart();  // re-anchor the schedule at the new rate
    }
    return {};
  }
  if (busy || next_job_) {
    const std::string running = busy ? job_ + " (job " + std::to_string(job_id_) + ")"
                                     : std::string(command_name(next_job_->kind)) + " (starting)";
    return {Reply::Code::kConflict, "busy: " + running + " is running; stop it first", "",
            busy ? job_id_.load() : 0};
  }
  if (Reply r = admit_goal(c); !r.ok()) return r;
  if (Reply r = check_job(c); !r.ok()) return r;
  next_job_ = c;
  next_job_id_value_ = next_job_id_++;
  return {Reply::Code::kOk, "", "", next_job_id_value_};
}

}  // namespace pushbench
