// A CPU scanline filler for canvases made only of hard-edged opaque fills: the simulated
// camera's frames (grey world, supersampled). Pixel centres are sampled, as GL does, so the
// result matches the GL rasterizer's up to rounding at edge pixels; it is many times faster on
// small windows, needs no GL context and no lock, so trials on several threads draw at once.
#pragma once

#include <cstdint>
#include <vector>

#include "draw/canvas.h"

namespace pushbench::draw {

/// Draws `c` into `grey` (c.width x c.height, rows top-down, the red channel of each colour).
/// Throws RenderError for a primitive other than a hard-edged (antialias = false) fill.
void draw_hard(const Canvas& c, std::vector<uint8_t>& grey);

}  // namespace pushbench::draw
