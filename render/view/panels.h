// The workbench's ImGui panels, drawn into the streamed frames: job controls, the regression's
// parameters, speed, object and scene pickers, tracking health, collection progress and the
// success-rate curve. Plain data in (what to show), plain actions out (what the operator
// clicked); the caller turns actions into the same commands the page's buttons send.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace pushbench::render {

/// What the panels show.
struct PanelModel {
  std::string job = "idle";  // running job
  long job_id = 0;
  std::string phase;
  double progress = 0;  // 0..1 of the running job
  std::string object, scene, tracker;
  std::vector<std::string> objects, scenes;  // pickers
  int k = 5;
  double kw = 0.018;  // m
  double offset = 0;  // m (0 = the 90th percentile of |s|)
  double speed = 1;   // simulated s per wall s
  int samples = 0, initial = 0, collect_target = 0, queries = 0, in_a_row = 0;
  std::vector<float> curve;  // success rate per evaluation query (0..1)
  bool robot_fresh = false, object_fresh = false;
  double robot_age = 0, object_age = 0;  // s since the last fresh pose
  long rejections = 0, deadman_stops = 0;
  double sim_time = 0;  // s
  long deadline_misses = 0;
  bool has_goal = false;
  double goal_x = 0, goal_y = 0;  // m
  bool has_goal_heading = false;
  double goal_heading = 0;  // deg
};

/// One thing the operator did on a panel.
struct PanelAction {
  PanelAction(std::string c = "", std::string n = "") : command(std::move(c)), name(std::move(n)) {}
  std::string command;  // collect | evaluate | deliver | stop | reset | params | object | scene
  std::string name;     // object or scene name
  int k = 0;            // params: 0 = unchanged
  double kw = 0, offset = -1,
         speed = 0;  // params: kw (m), offset (m), speed; <= 0 / < 0 = unchanged
};

/// A widget's place in the frame (px), so that a page or a test can find it.
struct PanelRect {
  std::string id;  // "panel" (the whole window), "stop", "collect", ...
  float x = 0, y = 0, w = 0, h = 0;
};

class Panels {
 public:
  /// Width of the panel column at UI scale 1 (px).
  static constexpr int kWidth = 300;
  /// Builds the widgets for a frame of `width` x `height` px; call inside Rasterizer::draw's
  /// widget callback. Returns what was clicked; `rects` gets where the widgets are.
  std::vector<PanelAction> build(const PanelModel& model, int width, int height, double ui,
                                 std::vector<PanelRect>* rects);

 private:
  // Values being edited: kept while a slider is held, refreshed from the model otherwise.
  int k_ = 5;
  float kw_cm_ = 1.8f, offset_cm_ = 0.0f, speed_ = 1.0f;
  bool editing_ = false;
};

}  // namespace pushbench::render
