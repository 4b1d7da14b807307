// libFuzzer target, check-then-simulate: whatever `pushbench check` accepts must simulate. The
// first byte picks what the rest is (even: an object, simulated on the default scene; odd: a
// scene, with the box on it). When the reader accepts it, the robot drives into the object for
// two simulated seconds; every pose must stay finite, and Box2D must not abort.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "engine/control/rig.h"
#include "engine/scene/assets.h"
#include "engine/scene/object_def.h"
#include "engine/scene/scene_def.h"
#include "fuzz_outcome.h"

namespace {
bool finite(const pushbench::Pose2& X) {
  return std::isfinite(X.p.x) && std::isfinite(X.p.y) && std::isfinite(X.theta);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace pushbench;
  static const SceneDef kScene = load_scene(resolve_asset("default", "scenes"));
  static const ObjectDef kBox = load_object(resolve_asset("box", "objects"));
  if (size < 1) return fuzz::report("empty"), 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    const bool object = data[0] % 2 == 0;
    const SceneDef scene = object ? kScene : parse_scene(text, "fuzz.json");
    const ObjectDef obj = object ? parse_object(text, "fuzz.json") : kBox;
    // The robot starts clear of the object, facing it (a start that overlaps is refused).
    StartPose start;
    start.object = {{0.0, 0.0}, 0.0};
    start.robot = {-(obj.marker_bounding_radius() + scene.robot.radius + 0.02), 0.0};
    if (!scene.on_table(start.robot)) return fuzz::report("no room for the robot"), 0;
    Rig rig(scene, obj, start, 1);
    rig.command(scene.robot.max_speed, 0.0);
    const long ticks = std::lround(2.0 / rig.period());
    for (long i = 0; i < ticks; ++i) {
      rig.tick();
      if (!finite(rig.world().robot_pose()) || !finite(rig.world().object_body_pose()))
        std::abort();
    }
    fuzz::report("simulated");
  } catch (const InputError&) {
    fuzz::report("rejected");
  }
  return 0;
}
