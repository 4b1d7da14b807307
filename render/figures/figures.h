// The paper's figures as Canvases (PNG through the rasterizer, SVG through the writer):
// Fig. 7 strategy, Fig. 8 trajectories, Fig. 9 learning curves, Fig. 10 layout, Fig. 11 table.
// Inputs are plain data; the app reads the files.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "draw/canvas.h"
#include "engine/scene/object_def.h"
#include "engine/scene/scene_def.h"
#include "engine/strategy/coverage.h"
#include "engine/strategy/sample.h"

namespace pushbench::render {

/// Physical size: pixels = inches x dpi; strokes and text scale with dpi (1 at 100 dpi).
struct FigureStyle {
  double width_in = 6.0;   // in
  double height_in = 4.5;  // in
  double dpi = 200.0;
  int width_px() const { return static_cast<int>(width_in * dpi + 0.5); }
  int height_px() const { return static_cast<int>(height_in * dpi + 0.5); }
  double ui() const { return dpi / 100.0; }
};

/// Fig. 7: the object outline in its marker frame; per sample an arrow of the robot's
/// displacement and one of the object's, both from the robot's start, one colour per sample.
draw::Canvas figure_strategy(const std::vector<PushSample>& samples, const ObjectDef& object,
                             const FigureStyle& style);

/// One delivery of Fig. 8.
struct TrajectoryPanel {
  std::string title;
  std::vector<Vec2> robot_track;   // W (m)
  std::vector<Vec2> object_track;  // W (m)
  Vec2 goal;                       // W (m)
  bool success = false;
  std::vector<Vec2> planned_path;  // the planner's first way for the marker, if any (W, m)
};
/// Fig. 8: robot (blue) and object (red) paths of several deliveries, one panel each, on the
/// table with its obstacles; a planned way (teal) beside the object's track where there is one.
draw::Canvas figure_trajectories(const std::vector<TrajectoryPanel>& panels, Vec2 table_size,
                                 const std::vector<Polygon>& obstacles, double success_radius,
                                 const FigureStyle& style);

/// Fig. 9: success rate (%) against the number of samples, one line per object.
struct Series {
  std::string name;
  std::vector<std::pair<double, double>> points;  // (samples, success %)
  int colour = -1;  // colour index (series that belong together share one); -1: its position
};
draw::Canvas figure_learning(const std::vector<Series>& series, const FigureStyle& style);

/// Fig. 9 for two collections side by side on one y scale: left the random collection (the
/// paper's), right the active one; an object keeps its colour (Series::colour) in both.
draw::Canvas figure_learning_pair(const std::vector<Series>& random,
                                  const std::vector<Series>& active, const FigureStyle& style);

/// A line chart's axes: x from 0 to the data's largest x, y from 0 to `y_max`.
struct LineChart {
  std::string x_label, y_label;
  double y_max = 100.0;
  double y_step = 20.0;         // grid and tick spacing of y
  bool markers = true;          // a dot at every point (off for dense series)
  double threshold = -1.0;      // a dashed horizontal line at this y (< 0: none)
  std::string threshold_label;  // its label, right-aligned above it
};
draw::Canvas figure_lines(const std::vector<Series>& series, const LineChart& chart,
                          const FigureStyle& style);

/// What a strategy covers, one row per strategy: left, the object in its marker
/// frame inside a ring of stance bins, each cut into push-direction bins (inner: pushing to the
/// robot's right of the marker ... outer: to its left), shaded by sample count, empty bins
/// hatched red; right, stance bin against the direction the object moved, shaded the same way.
struct CoveragePanel {
  std::string title;
  Coverage coverage;
  std::vector<Vec2> stances;  // each sample's p (m, O)
};
draw::Canvas figure_coverage(const std::vector<CoveragePanel>& panels, const ObjectDef& object,
                             const FigureStyle& style);

/// One simulator's run of a canonical push: the object's body poses (the outline's
/// frame, m, rad) and the pusher's centre (m), from first contact to the end of the run.
struct PushPathTrack {
  std::string label;  // the legend's name, e.g. "pushbench" or "MuJoCo, meshes"
  std::vector<Pose2> object_path;
  std::vector<Vec2> pusher_path;
  int colour = -1;  // index into the line palette; -1: the track's position
};
struct PushPathPanel {
  std::string title;            // the push, e.g. "box y=+2cm 15deg"
  Polygon outline;              // the object's outline in its body frame (m)
  double pusher_radius = 0.05;  // m
  std::vector<PushPathTrack> tracks;
};
/// The canonical pushes side by side: per panel the object at its start (shaded), and per
/// simulator its outline where the run ended, its centroid's path and the pusher's path and
/// final disk, in that simulator's colour; a legend of the simulators below.
draw::Canvas figure_push_paths(const std::vector<PushPathPanel>& panels, const FigureStyle& style);

/// One placement's end: the object's outline (marker frame, m) at its goal pose, shaded, and
/// where it ended, outlined, with `title` above.
struct PlacementPanel {
  std::string title;
  Polygon footprint;  // marker frame (m)
  Pose2 goal, end;    // marker poses (m, rad; W)
};
/// Placements side by side, each panel zoomed to its two outlines.
draw::Canvas figure_placements(const std::vector<PlacementPanel>& panels, const FigureStyle& st);

/// A goal of a sweep drawn on its layout: delivered, not, or refused by the one rule and why.
struct LayoutGoal {
  enum class Kind { kDelivered, kFailed, kOffTable, kNoRoom, kObjectBlocked, kNoWay };
  Vec2 at;                        // W (m)
  std::optional<double> heading;  // rad, W
  Kind kind = Kind::kDelivered;
};

/// Fig. 10: the table, the start poses with their letters, and the goal; with `goals`, each of
/// them instead of the scene's, marked by what became of it, and a legend that counts them.
draw::Canvas figure_layout(const SceneDef& scene, const ObjectDef& object, const FigureStyle& style,
                           const std::vector<LayoutGoal>& goals = {});

/// Fig. 11 as an image: a header row and body rows of text cells; cells holding a number
/// are tinted from red (0) to green (100); a '\n' in a cell breaks it into lines.
draw::Canvas figure_table(const std::vector<std::string>& header,
                          const std::vector<std::vector<std::string>>& rows,
                          const std::string& caption, const FigureStyle& style);

}  // namespace pushbench::render
