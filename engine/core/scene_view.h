// What the engine publishes to be drawn: a plain-data snapshot of the table and of the job that
// runs on it. The renderer reads only this; the engine never includes anything of render/.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "engine/core/polygon.h"

namespace pushbench {

/// What the running job is doing, as it publishes it for whoever shows it (the view, the
/// session's state): the job writes it as it goes and never reads it back.
struct JobActivity {
  std::string job;    // "learned", "dipole", "collect", ... (empty: none)
  std::string phase;  // "general", "re-positioning", "pushing", ...
  bool has_goal = false;
  Vec2 goal;                           // W (m)
  std::optional<double> goal_heading;  // rad, W; none: a position-only goal
  double success_radius = 0.0;         // m
  bool has_circle = false;             // the bound-all circle of a re-positioning
  Vec2 circle_centre;                  // W (m)
  double circle_radius = 0.0;          // m
  bool has_push = false;               // the push being made
  Vec2 push_from, push_to;             // W (m)
  std::vector<Vec2> path;              // a planned path, if any (W, m)
  int pushes = 0;
  int repositions = 0;
  int samples = 0;  // strategy size
  // What the job has to say as it goes (a way that changes sides), oldest first: the session
  // writes each to the job log once.
  std::vector<std::string> notes;
  /// Starts a job's activity afresh.
  void start(const std::string& name) {
    *this = JobActivity{};
    job = name;
  }
};

/// One marker as the camera would see it.
struct MarkerView {
  int id = -1;
  Pose2 X_WM;         // marker centre and orientation in W
  double size = 0.0;  // side (m)
};

/// One strategy sample as drawn over the object: robot start, and the ends of the robot's and
/// the object's displacements, all in the object frame O (m).
struct SampleView {
  Vec2 p, p_plus_r, p_plus_s;
};

/// A sample the regression chose for the current push, with its normalised weight (0..1].
struct ChosenSample {
  SampleView sample;  // O frame (m)
  double weight = 0;  // share of the weighted mean
};

/// Everything drawn in one frame of the workbench view. All in the table frame W (m, rad).
struct SceneView {
  double time = 0.0;               // simulated s
  Vec2 table_size;                 // m (centred on the origin)
  std::vector<Polygon> obstacles;  // W
  std::string object_name;
  Polygon object_outline;  // W, at the true pose
  Polygon goal_outline;    // W: the object's outline at a goal pose (with a heading); empty: none
  MarkerView object_marker;
  Pose2 X_WR;                 // robot, true pose
  double robot_radius = 0.0;  // m
  MarkerView robot_marker;
  int goal_marker_id = -1;
  std::vector<Vec2> robot_track;     // tracked robot positions (m)
  std::vector<Vec2> object_track;    // tracked marker positions (m)
  std::vector<SampleView> samples;   // strategy samples to overlay on the object (O frame)
  std::vector<ChosenSample> chosen;  // the k samples of the current push (O frame), drawn strong
  std::vector<MarkerView> markers;   // further markers on the table (a calibration board)
  JobActivity activity;              // the running job's
};

}  // namespace pushbench
