#include "engine/session/pacer.h"

#include <algorithm>

namespace pushbench {

double Pacer::next_due(double period, double speed) {
  const double step = period / speed;
  const double now = clock_.now();
  if (!anchored_) {
    due_ = now;
    anchored_ = true;
  }
  due_ += step;
  // The tick about to run was due at `due_`; more than a step behind it is a missed deadline.
  const double late = now - due_;
  if (late > 0) {
    max_late_ = std::max(max_late_, late);
    if (late > step) {
      ++misses_;
      due_ = now;  // catch up from here
    }
  }
  return due_;
}

}  // namespace pushbench
