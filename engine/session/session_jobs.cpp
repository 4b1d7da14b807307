// The session's jobs: a command accepted runs here on the engine thread, to its end, a stop or
// a failure, each told in the job log with its result.
#include <algorithm>

#include "engine/collect/collect.h"
#include "engine/core/error.h"
#include "engine/deliver/dipole.h"
#include "engine/deliver/planned.h"
#include "engine/session/session.h"
#include "engine/session/text.h"

namespace pushbench {

void Session::run_pending_job() {
  const Command c = *next_job_;
  next_job_.reset();
  job_id_ = next_job_id_value_;
  job_ = command_name(c.kind);
  phase_.clear();
  progress_ = 0;
  job_t0_ = rig_->time();
  rig_->activity().notes.clear();  // the last job's notes were said
  notes_said_ = 0;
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
  auto failed = [&](const std::string& why, bool timed) {
    rig_->command(0.0, 0.0);
    res.outcome = "failed";
    if (timed) res.time = rig_->time() - job_t0_;
    finish_job(res, "job_failed", job_ + " failed" + why);
    if (batch_) end_job_and_rethrow();
  };
  try {
    res = run_command(c);
  } catch (const JobStopped& e) {
    rig_->command(0.0, 0.0);
    res.outcome = "stopped";
    res.time = rig_->time() - job_t0_;
    finish_job(res, "job_stopped", job_ + " stopped: " + e.what());
  } catch (const InputError& e) {
    failed(std::string(": ") + e.what(), false);
  } catch (const PlantFault& e) {
    // The robot link was lost or the robot hit something: the robot has been told to stop.
    failed(std::string(": ") + e.what(), true);
  } catch (const std::exception& e) {
    failed(std::string(" (internal error): ") + e.what(), false);
  }
  regression_.reset();
  job_ = "idle";
  phase_.clear();
  stop_requested_ = false;
  publish(true);
}

JobResult Session::run_command(const Command& c) {
  switch (c.kind) {
    case Command::Kind::kDeliver:
      return job_deliver(c);
    case Command::Kind::kCollect:
      return job_collect(c);
    case Command::Kind::kReset:
    case Command::Kind::kObject:
    case Command::Kind::kScene:
    case Command::Kind::kStrategy:
      return job_setup(c);
    default: {
      JobResult res;
      res.job = job_id_;
      res.kind = job_;
      res.goal = c.goal;
      return res;
    }
  }
}

void Session::end_job_and_rethrow() {
  regression_.reset();
  job_ = "idle";
  batch_ = false;
  throw;
}

/// The jobs that change the table: a reset to a start, another object or scene, a strategy.
JobResult Session::job_setup(const Command& c) {
  JobResult res;
  res.job = job_id_;
  res.kind = job_;
  res.goal = c.goal;
  res.outcome = "done";
  switch (c.kind) {
    case Command::Kind::kReset:
      build_rig(c.name);
      finish_job(res, "job_finished",
                 "reset the table to start '" + (c.name.empty() ? "default" : c.name) + "'");
      break;
    case Command::Kind::kObject:
    case Command::Kind::kScene: {
      const bool object = c.kind == Command::Kind::kObject;
      const std::string file = api_asset(c.name, object);
      Setup next = object ? load_setup(scene_spec_, file) : load_setup(file, object_spec_);
      (object ? object_spec_ : scene_spec_) = file;
      setup_ = std::move(next);
      if (object) {  // the new object's own strategy file
        opt_.strategy.clear();
        opt_.preloaded.reset();
        load_strategy();
        publish_strategy();
      }
      if (opt_.publish) room_ = goal_room(setup_.scene, setup_.object);
      build_rig("");
      finish_job(res, "job_finished",
                 object ? "object '" + setup_.object.name + "' on the table"
                        : "scene '" + setup_.scene.name + "'");
      break;
    }
    case Command::Kind::kStrategy:
      store_.use(*c.strategy, store_.path());
      store_.save();
      publish_strategy();
      res.samples = static_cast<int>(store_.strategy().samples.size());
      finish_job(res, "job_finished",
                 "strategy loaded: " + std::to_string(res.samples) + " samples, saved to " +
                     store_.path());
      break;
    default:
      break;
  }
  return res;
}

DeliveryResult Session::deliver(const Command& c, const DeliveryRequest& request) {
  if (c.method == "dipole") return deliver_dipole(*rig_, request);
  regression_ = std::make_unique<KernelRegression>(
      store_.strategy().samples, SearchBackend::kKdTree, regression_params(request.options));
  query_log_ = QueryLog{};
  regression_->set_log(&query_log_);
  if (c.method == "learned") return deliver_learned(*rig_, *regression_, request);
  PlannedInputs in;
  in.footprint = setup_.object.marker_footprint();
  in.seed = static_cast<uint32_t>(opt_.seed);
  in.admitted_way = next_admission_.way;
  return deliver_planned(*rig_, *regression_, request, in);
}

JobResult Session::job_deliver(const Command& command) {
  // auto: planned among obstacles, else learned, as the CLI's deliver chooses.
  Command c = command;
  if (c.method == "auto") c.method = setup_.scene.obstacles.empty() ? "learned" : "planned";
  JobResult res;
  res.job = job_id_;
  res.kind = "deliver";
  res.goal = c.goal;
  res.goal_heading = c.goal_heading;
  goal_ = c.goal;
  goal_heading_ = c.goal_heading;
  goal_tolerance_asked_ = c.tolerance;
  has_goal_ = true;
  rig_->tracker().set_goal(c.goal);
  deliver_d0_ = std::max(1e-6, norm(c.goal - rig_->state().X_WO.p));
  DeliveryRequest request;
  request.goal = make_goal(c.goal, c.goal_heading, c.tolerance, setup_.object.marker_footprint());
  request.options = delivery_;
  // Among obstacles the time limit follows the way the goal was admitted with, unless the
  // command gives one.
  const bool obstacles = !setup_.scene.obstacles.empty();
  const double way = next_admission_.way_length();  // m
  if (c.time_limit)
    request.options.time_limit = *c.time_limit;
  else if (obstacles)
    request.options.time_limit = way_time_limit(way);
  res.time_limit = request.options.time_limit;
  res.way = way;
  if (obstacles)
    event("info",
          fmt("deliver %s: time limit %.0f s", c.method.c_str(), res.time_limit) +
              (c.time_limit ? " (asked)" : " (480 s per 0.8 m of the way, at least 480 s)") +
              fmt("; the planned way from where the object lies is %.2f m", way));
  request.object_radius = setup_.object.marker_bounding_radius();
  goal_tolerance_ = request.goal.tolerance;
  DeliveryResult r = deliver(c, request);
  regression_.reset();
  r.way_length = way;
  r.time_limit = request.options.time_limit;
  last_delivery_ = r;
  res.outcome = outcome_name(r.outcome);
  res.time = r.time;
  res.pushes = r.pushes;
  res.final_error = r.final_error;
  res.final_heading_error = r.final_heading_error;
  res.final_pose = r.final_pose;
  res.coverage = r.coverage;
  res.best_coverage = r.best_coverage;
  res.time_to_tolerance = r.time_to_tolerance;
  res.tolerance = c.tolerance;
  res.why = r.why;
  res.side_changes = r.side_changes;
  finish_job(
      res, r.success() ? "job_finished" : "job_failed",
      "deliver " + c.method + ": " + res.outcome + " in " +
          fmt("%.1f s, final error %.1f mm", r.time, r.final_error * 1000.0) +
          (c.goal_heading ? fmt(", heading off %.1f deg", rad2deg(r.final_heading_error)) : "") +
          (r.why.empty() ? "" : ": " + r.why));
  return res;
}

CollectParams Session::begin_collection(const Command& c, uint64_t seed) {
  PushStrategy& st = store_.strategy();
  CollectParams cp = collect_params_for(setup_.object);
  const int have = st.initial_count();
  cp.samples = std::max(0, c.samples - have);
  cp.evaluate = c.evaluate;
  cp.active = c.active;
  if (st.meta.empty()) {
    st.meta = strategy_metadata(setup_.scene, setup_.object, cp, seed);
    st.meta["created"] = utc_now();
  } else if (collection_of(st.meta) != (c.active ? "active" : "random")) {
    // Samples of both kinds: the file says so, and experiments will not take it for either.
    st.meta["collection"] = st.samples.empty() ? (c.active ? "active" : "random") : "mixed";
  }
  collect_target_ = c.samples;
  queries_ = in_a_row_ = 0;
  curve_.clear();
  curve_samples_.clear();
  query_ok_.clear();
  event("info", "collect: seed " + std::to_string(seed) + ", " + std::to_string(have) +
                    " initial samples already, " + std::to_string(cp.samples) + " to go" +
                    (cp.evaluate ? ", then evaluation" : "") + (cp.active ? " (active)" : ""));
  return cp;
}

void Session::collection_progress(const CollectProgress& p, const CollectParams& cp) {
  if (p.queries > queries_) {
    // The success curve: the share of the last 10 queries that succeeded, after each query.
    query_ok_.push_back(p.in_a_row > 0);
    const size_t n = std::min<size_t>(10, query_ok_.size());
    int ok = 0;
    for (size_t i = query_ok_.size() - n; i < query_ok_.size(); ++i) ok += query_ok_[i];
    curve_.push_back(static_cast<float>(ok) / n);
    curve_samples_.push_back(static_cast<int>(store_.strategy().samples.size()));
  }
  queries_ = p.queries;
  in_a_row_ = p.in_a_row;
  phase_ = p.queries > 0 || p.initial >= cp.samples ? "evaluation" : "initial";
  progress_ = phase_ == "initial" ? (cp.samples ? double(p.initial) / cp.samples : 1.0)
                                  : double(p.in_a_row) / cp.consecutive;
}

JobResult Session::job_collect(const Command& c) {
  JobResult res;
  res.job = job_id_;
  res.kind = "collect";
  PushStrategy& st = store_.strategy();
  const uint64_t seed = opt_.seed + static_cast<uint64_t>(job_id_);
  const CollectParams cp = begin_collection(c, seed);
  // The file is complete before the first new row: appending continues a valid strategy, and
  // kill -9 loses at most the row in flight.
  store_.save();
  const std::unique_ptr<StrategyWriter> writer =
      StrategyWriter::append_to(store_.path(), opt_.sync);
  KernelRegression reg(st.samples);
  Rng rng(seed);
  CollectResult cr;
  try {
    cr = collect_strategy(
        *rig_, reg, cp, rng,
        [&](const PushSample& s) {
          writer->append(s);
          st.samples.push_back(s);
          store_.set_dirty(true);
        },
        [&](const CollectProgress& p) { collection_progress(p, cp); });
  } catch (const JobStopped&) {
    // Finish the file with what was collected, and say how much that was.
    CollectResult part;
    part.progress.sim_time = rig_->time() - job_t0_;
    part.progress.initial = st.initial_count();
    part.progress.supplemental = static_cast<int>(st.samples.size()) - part.progress.initial;
    add_collection_summary(st.meta, part, st.samples);
    st.meta["stopped"] = "true";
    store_.save();
    publish_strategy();
    throw;
  }
  add_collection_summary(st.meta, cr, st.samples);
  store_.save();
  publish_strategy();
  res.outcome = !cp.evaluate ? "done" : cr.converged ? "converged" : "not_converged";
  res.time = cr.progress.sim_time;
  res.pushes = cr.progress.pushes;
  res.samples = static_cast<int>(st.samples.size());
  finish_job(res, "job_finished",
             "collect: " + std::to_string(st.samples.size()) + " samples (" +
                 std::to_string(cr.progress.supplemental) + " supplemental new), " +
                 std::to_string(cr.progress.queries) + " queries, " + res.outcome + ", saved to " +
                 store_.path());
  return res;
}

}  // namespace pushbench
