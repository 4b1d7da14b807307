// The Canvas as SVG 1.1: the vector twin of the rasterizer, from the same drawing description.
#pragma once

#include <string>

#include "draw/canvas.h"

namespace pushbench::draw {

/// SVG document text; `dpi` sets the physical size (width in inches = pixels / dpi).
std::string to_svg(const Canvas& canvas, double dpi = 96.0);

}  // namespace pushbench::draw
