// What the figure subcommands share: their options, the figure's size from them, and writing a
// canvas as PNG or SVG (figure.cpp); the layout figure is figure_layout.cpp.
#pragma once

#include <string>
#include <vector>

#include "draw/canvas.h"
#include "render/figures/figures.h"

namespace pushbench::app {

struct FigureOptions {
  std::string kind;
  std::string out;
  double width_in = 0.0, height_in = 0.0;  // 0 = the figure's default
  double dpi = 200.0;
  std::string gl;
  std::string strategy, object, trials, results, scene = "fig10";
  std::vector<std::string> strategies;  // coverage
  std::vector<std::string> paths;       // pushes
  std::vector<std::string> select;      // key=value filters for trajectories
  int max_panels = 6;
};

/// The figure's size: the flags', else `w` x `h` inches; throws InputError naming the flag.
render::FigureStyle style_of(const FigureOptions& o, double w, double h);
/// Writes a canvas as .png (rasterized, with its DPI) or .svg, atomically; returns the path.
std::string write_figure(const draw::Canvas& c, const FigureOptions& o,
                         const render::FigureStyle& st);
/// figure layout: Fig. 10, and an obstacle sweep's goals on it.
int run_layout(const FigureOptions& o);

}  // namespace pushbench::app
