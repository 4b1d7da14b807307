// One push sample (docs/DESIGN.md section 5), all in the object frame O at the start of the push.
#pragma once

#include "engine/core/geometry.h"

namespace pushbench {

/// Where a sample came from: the random initial collection, or a push made while solving a query.
enum class SampleSource { kInitial, kSupplemental };

struct PushSample {
  Vec2 p;             // robot centre before the push, in O (m)
  Vec2 r;             // robot displacement, in O (m)
  Vec2 s;             // object (marker) displacement, in O (m)
  double dtheta = 0;  // object rotation (rad)
  SampleSource source = SampleSource::kInitial;

  bool operator==(const PushSample&) const = default;
};

/// The sample of a push from tracked poses before (0) and after (1) it.
PushSample make_sample(const Pose2& X_WR0, const Pose2& X_WO0, const Pose2& X_WR1,
                       const Pose2& X_WO1);

}  // namespace pushbench
