#include "engine/strategy/sample.h"

namespace pushbench {

PushSample make_sample(const Pose2& X_WR0, const Pose2& X_WO0, const Pose2& X_WR1,
                       const Pose2& X_WO1) {
  PushSample s;
  s.p = X_WO0.inverse_transform(X_WR0.p);
  s.r = rotate(X_WR1.p - X_WR0.p, -X_WO0.theta);
  s.s = rotate(X_WO1.p - X_WO0.p, -X_WO0.theta);
  s.dtheta = wrap_angle(X_WO1.theta - X_WO0.theta);
  return s;
}

}  // namespace pushbench
