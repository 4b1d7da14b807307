// The Canvas as SVG 1.1: the vector twin of the rasterizer, from the same drawing description.
#pragma once

#include <string>

#include "render/canvas.h"

namespace pushbench::render {

/// SVG document text; `dpi` sets the physical size (width in inches = pixels / dpi).
std::string to_svg(const Canvas& canvas, double dpi = 96.0);

}  // namespace pushbench::render
