#include "engine/control/scenario.h"

#include <cmath>

#include "engine/scene/assets.h"

namespace pushbench {

Setup load_setup(const std::string& scene, const std::string& object) {
  return {load_scene(resolve_asset(scene, "scenes")),
          load_object(resolve_asset(object, "objects"))};
}

void random_pushes(Rig& rig, int n, Rng& rng,
                   const std::function<void(const PushResult&)>& on_push) {
  bool moved = true;
  for (int i = 0; i < n; ++i) {
    if (!moved) approach_object(rig);
    const SettledPoses& s = rig.settle();
    const Vec2 to = s.X_WO.p - s.X_WR.p;
    const double aim = wrap_angle(std::atan2(to.y, to.x) - s.X_WR.theta);
    const PushResult r =
        execute_push(rig, aim + deg2rad(rng.uniform(-60.0, 60.0)), rng.uniform(0.02, 0.08));
    moved = r.object_moved;
    if (on_push) on_push(r);
  }
}

}  // namespace pushbench
