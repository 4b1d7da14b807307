// Golden-image comparison for snapshot tests: exact hash first, then a tolerance (at most
// `max_fraction` of pixels differ by more than `threshold` grey levels, as Filament's renderdiff).
#pragma once

#include <string>

#include "draw/image.h"

namespace pushbench::render {

struct SnapshotCheck {
  bool ok = false;
  bool exact = false;   // same hash
  std::string message;  // why it failed, naming the images written
};

/// Compares `actual` with GOLDEN_DIR/NAME.png. On a mismatch writes NAME.actual.png,
/// NAME.expected.png and NAME.diff.png into `out_dir` and names them in the message.
/// With `update`, writes the golden instead and reports ok.
SnapshotCheck check_snapshot(const std::string& name, const draw::Image& actual,
                             const std::string& golden_dir, const std::string& out_dir, bool update,
                             int threshold = 5, double max_fraction = 0.001);

}  // namespace pushbench::render
