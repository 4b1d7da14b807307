// libFuzzer target: the calibration and board readers on any bytes. The first byte picks the
// reader (even: calibration, odd: board). Accepted files must hold finite, bounded values the
// camera model can use; otherwise InputError, never a crash or undefined behaviour.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "engine/tracking/calibrate.h"
#include "engine/tracking/camera_model.h"
#include "fuzz_outcome.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace pushbench;
  if (size < 1) return fuzz::report("empty"), 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    if (data[0] % 2 == 0) {
      const CameraModel m = parse_calibration(text, "fuzz.json");
      if (m.width <= 0 || m.height <= 0) std::abort();
      for (double v : m.H)
        if (!std::isfinite(v)) std::abort();
      // What the tracker does with a calibration: from pixels to the table and back. A
      // homography may send a point to infinity; that is a value, not a crash.
      const Vec2 c{0.5 * m.width, 0.5 * m.height};
      (void)m.project(m.unproject(c));
      fuzz::report("accepted calibration");
    } else {
      for (const KnownMarker& k : parse_board(text, "fuzz.json"))
        if (!(std::isfinite(k.at.x) && std::isfinite(k.at.y) && k.size > 0.0)) std::abort();
      fuzz::report("accepted board");
    }
  } catch (const InputError&) {
    fuzz::report("rejected");
  }
  return 0;
}
