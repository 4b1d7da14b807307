// What the session publishes: its state and the view, at most every publish period (on its
// clock) and at once when a command or a job changes them; the job log; the strategy.
#include <algorithm>

#include "engine/core/overlap.h"
#include "engine/session/session.h"

namespace pushbench {

void Session::publish(bool force) {
  const double now = clock_.now();
  if (!force && now - last_publish_ < opt_.publish_period) return;
  last_publish_ = now;
  if (store_.dirty()) publish_strategy();
  if (job_ == "deliver")
    progress_ = std::clamp(1.0 - norm(goal_ - rig_->state().X_WO.p) / deliver_d0_, 0.0, 1.0);
  published_.set(current_state(), current_view());
}

SceneView Session::current_view() const {
  SceneView v = make_scene_view(*rig_);
  v.robot_track = robot_track_;
  v.object_track = object_track_;
  if (regression_ && query_log_.queries > 0) {
    const auto& samples = regression_->samples();
    for (size_t i = 0; i < query_log_.indices.size(); ++i) {
      const PushSample& s = samples[query_log_.indices[i]];
      v.chosen.push_back({{s.p, s.p + s.r, s.p + s.s}, query_log_.weights[i]});
    }
  }
  if (has_goal_ && goal_heading_)
    v.goal_outline = transformed(setup_.object.marker_footprint(), {goal_, *goal_heading_});
  JobActivity& a = v.activity;
  if (has_goal_ && !a.has_goal) {  // the last goal, shown until the table changes
    a.has_goal = true;
    a.goal = goal_;
    a.goal_heading = goal_heading_;
    a.success_radius = goal_tolerance_;
  }
  if (job_ == "idle") {
    a.job.clear();
    a.phase.clear();
    a.has_push = a.has_circle = false;
  }
  a.samples = static_cast<int>(store_.strategy().samples.size());
  return v;
}

SessionState Session::current_state() const {
  const Rig& rig = *rig_;
  const TrackedState& ts = rig.state();
  const PushStrategy& st = store_.strategy();
  SessionState s;
  s.scene = setup_.scene.name;
  s.object = setup_.object.name;
  s.start = start_.empty() ? "default" : start_;
  for (const auto& [name, pose] : setup_.scene.starts) s.starts.push_back(name);
  s.tracker = opt_.tracker_label;
  s.table_size = setup_.scene.table_size;
  s.sim_time = rig.time();
  s.ticks = rig.ticks();
  s.speed = speed_;
  s.period = rig.period();
  s.job = job_;
  s.job_id = job_ == "idle" ? 0 : job_id_.load();
  s.phase = job_ == "idle" ? "" : !phase_.empty() ? phase_ : rig.activity().phase;
  s.progress = job_ == "idle" ? 0.0 : progress_;
  s.robot = ts.X_WR;
  s.object_pose = ts.X_WO;
  s.has_goal = has_goal_;
  s.goal = goal_;
  s.goal_heading = goal_heading_;
  s.goal_tolerance = goal_tolerance_asked_;
  if (has_goal_ && goal_heading_)
    s.coverage = coverage(setup_.object.marker_footprint(), ts.X_WO, {goal_, *goal_heading_});
  s.default_goal = setup_.scene.goal;
  s.room_step = room_.step;
  s.room_columns = room_.columns;
  s.room_rows = room_.rows;
  s.room_cells = room_.cells;
  s.tracking.robot_fresh = ts.robot_fresh;
  s.tracking.object_fresh = ts.object_fresh;
  s.tracking.robot_age = rig.time() - robot_seen_;
  s.tracking.object_age = rig.time() - object_seen_;
  s.tracking.deadman_stops = rig.deadman_stops();
  s.tracking.deadman_time = rig.deadman_time();
  s.tracking.lost = rig.tracking_lost();
  s.tracking.rejections = rig_->tracker().rejections();
  s.strategy_path = store_.path();
  s.collection = collection_of(st.meta);
  s.samples = static_cast<int>(st.samples.size());
  s.initial = st.initial_count();
  s.supplemental = s.samples - s.initial;
  s.collect_target = collect_target_;
  s.queries = queries_;
  s.in_a_row = in_a_row_;
  s.success_curve = curve_;
  s.curve_samples = curve_samples_;
  s.k = delivery_.k;
  s.kw = delivery_.kw;
  s.offset = delivery_.offset;
  s.deadline_misses = pacer_.misses();
  s.max_lateness = pacer_.max_lateness();
  return s;
}

void Session::publish_strategy() {
  published_.set_strategy(store_.strategy());
  store_.set_dirty(false);
}

void Session::event(const std::string& kind, const std::string& text) {
  published_.event(kind, text, job_id_);
  if (opt_.on_event) opt_.on_event({0, rig_ ? rig_->time() : 0.0, kind, text, job_id_});
}

void Session::finish_job(const JobResult& r, const std::string& kind, const std::string& text) {
  published_.add_result(r);
  event(kind, text);
}

}  // namespace pushbench
