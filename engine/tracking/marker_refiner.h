// Following a known marker from one frame to the next without detecting it anew: each edge of
// the square where the marker is expected is found to a fraction of a pixel along its normal,
// the corners are where the fitted lines cross, and the marker's code, read through those
// corners, confirms it is the marker expected. A fraction of a detection's cost (which segments
// and fits every blob of the code's cells); when it fails the tracker detects in the region.
#pragma once

#include <array>
#include <optional>

#include "engine/core/geometry.h"
#include "engine/tracking/frame.h"
#include "engine/tracking/tag_detector.h"

namespace pushbench {

struct MarkerRefinerOptions {
  // How far (px) either side of each expected edge it is looked for. A frame's motion the
  // prediction misses is well under a pixel; the black border and the white ring around it are
  // each about 3 px wide at 5 cm and 2.2 mm per pixel, and no other dark-to-bright step outwards
  // lies within them.
  double search = 2.5;
  int samples = 32;         // points found along each edge (at most 64)
  int max_fits = 4;         // edge fits, each from the last one's corners
  double settled = 0.05;    // px: the last fit moved no corner further than this
  double outlier = 0.1;     // px off an edge's first line (and 3 median offsets) to be left out
  double min_step = 30.0;   // grey levels: the smallest black-to-white step taken for an edge
  int max_wrong_cells = 1;  // cells read against the code (as the detector's max_hamming)
};

/// The marker `id` with cells `pattern` near `expected` (its corners in the detector's order,
/// px, as a TagDetection has them), or nullopt when its edges or its code are not found there.
/// The detection's margin is the mean distance (grey levels) of its data cells from the
/// black/white threshold, as the detector's decision margin is.
std::optional<TagDetection> refine_marker(const GrayImage& image,
                                          const std::array<Vec2, 4>& expected,
                                          const TagPattern& pattern, int id,
                                          const MarkerRefinerOptions& options = {});

}  // namespace pushbench
