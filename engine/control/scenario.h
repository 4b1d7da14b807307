// The one scenario library shared by tests, benchmarks and the app.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "engine/control/push.h"
#include "engine/core/rng.h"
#include "engine/scene/object_def.h"
#include "engine/scene/scene_def.h"

namespace pushbench {

/// A scene and an object, loaded by asset name or path (throws InputError).
struct Setup {
  SceneDef scene;
  ObjectDef object;
};
Setup load_setup(const std::string& scene, const std::string& object);

/// `n` random pushes near the object (spin within +-60 degrees of facing its marker, forward
/// 2-8 cm), re-approaching it whenever a push missed. Calls `on_push` after each push.
void random_pushes(Rig& rig, int n, Rng& rng,
                   const std::function<void(const PushResult&)>& on_push = nullptr);

}  // namespace pushbench
