// The workbench view: a SceneView (plain data from the engine) drawn as a Canvas. The pieces
// (table, object, robot, goal, tracks) are also used by the figures, so each is drawn once.
#pragma once

#include "draw/canvas.h"
#include "engine/core/scene_view.h"

namespace pushbench::render {

/// Maps the table frame W (m, y up) to canvas pixels (y down).
struct WorldToPx {
  double scale = 500.0;       // px per m
  double cx = 0.0, cy = 0.0;  // pixel of W's origin
  draw::Px operator()(Vec2 p) const { return {cx + p.x * scale, cy - p.y * scale}; }
  std::vector<draw::Px> operator()(const std::vector<Vec2>& ps) const;
  /// Fits the rectangle [lo, hi] (m) into the pixel box [x0, x0+w] x [y0, y0+h], centred.
  static WorldToPx fit(Vec2 lo, Vec2 hi, double x0, double y0, double w, double h);
};

/// Colours shared by the view, the figures and the legend.
namespace palette {
inline constexpr draw::Rgba kInk{30, 30, 30, 255};
inline constexpr draw::Rgba kTable{250, 250, 246, 255};
inline constexpr draw::Rgba kObstacle{150, 150, 150, 255};
inline constexpr draw::Rgba kObject{236, 205, 150, 255};
inline constexpr draw::Rgba kRobot{170, 200, 240, 255};
inline constexpr draw::Rgba kRobotTrack{30, 90, 220, 255};   // the paper's Fig. 8: robot blue
inline constexpr draw::Rgba kObjectTrack{220, 40, 40, 255};  // object red
inline constexpr draw::Rgba kGoal{20, 150, 60, 255};
inline constexpr draw::Rgba kCircle{240, 140, 0, 255};
inline constexpr draw::Rgba kPush{120, 40, 170, 255};
inline constexpr draw::Rgba kPath{0, 150, 170, 255};
inline constexpr draw::Rgba kChosen{200, 30, 160, 255};  // the regression's chosen samples
}  // namespace palette

/// Sizes of the view; `ui` scales line widths and text (1 at 720 px high).
struct ViewStyle {
  int width = 1280;  // px
  int height = 720;  // px
  double ui = 1.0;   // scale of strokes and text
  bool legend = true;
  bool status = true;
  bool scale_bar = true;
  int panel_width = 0;  // px kept free on the right for the ImGui panels (0 = none)
};

/// Where the table lands in a view of this style: the map from W to the view's pixels.
WorldToPx workbench_transform(Vec2 table_size, const ViewStyle& style);

// Pieces, drawn through `m` at UI scale `ui`.
void draw_table(draw::Canvas& c, const WorldToPx& m, Vec2 table_size,
                const std::vector<Polygon>& obstacles, double ui);
void draw_marker(draw::Canvas& c, const WorldToPx& m, const MarkerView& marker, double ui);
void draw_object(draw::Canvas& c, const WorldToPx& m, const Polygon& outline_W,
                 const MarkerView& marker, double ui);
void draw_robot(draw::Canvas& c, const WorldToPx& m, const Pose2& X_WR, double radius,
                const MarkerView& marker, double ui);
void draw_goal(draw::Canvas& c, const WorldToPx& m, Vec2 goal, double success_radius, int marker_id,
               double ui);
void draw_track(draw::Canvas& c, const WorldToPx& m, const std::vector<Vec2>& track,
                draw::Rgba colour, double width);
void draw_dashed_circle(draw::Canvas& c, const WorldToPx& m, Vec2 centre, double radius,
                        draw::Rgba colour, double width);
/// A scale bar of a round length (cm) with its label, its left end at `at`.
void draw_scale_bar(draw::Canvas& c, const WorldToPx& m, draw::Px at, double ui);
/// Legend entries as colour swatches and labels, in a box whose top-right corner is `at`.
/// `dashes` (px, per entry; missing or 0: solid) draws an entry's swatch in dashes.
void draw_legend(draw::Canvas& c, draw::Px top_right,
                 const std::vector<std::pair<draw::Rgba, std::string>>& entries, double ui,
                 const std::vector<double>& dashes = {});

/// The whole view of one frame.
draw::Canvas draw_workbench(const SceneView& view, const ViewStyle& style = {});

}  // namespace pushbench::render
