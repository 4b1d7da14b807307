// Helpers shared by the test suites: shipped asset names and quick loaders.
#pragma once

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/scene/assets.h"
#include "engine/scene/object_def.h"
#include "engine/scene/scene_def.h"

namespace pushbench::test {

inline std::vector<std::string> asset_names(const std::string& kind) {
  std::vector<std::string> names;
  for (const auto& e :
       std::filesystem::directory_iterator(std::filesystem::path(asset_dir()) / kind))
    if (e.path().extension() == ".json") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

inline ObjectDef object(const std::string& name) {
  return load_object(resolve_asset(name, "objects"));
}
inline SceneDef scene(const std::string& name = "default") {
  return load_scene(resolve_asset(name, "scenes"));
}

/// A default scene without tracking or actuation noise, for exact physics checks.
inline SceneDef quiet_scene() {
  SceneDef s = scene();
  s.tracking.position_noise = 0.0;
  s.tracking.heading_noise = 0.0;
  s.robot.actuation_noise = 0.0;
  return s;
}

/// A fresh empty directory under the system's temp dir, unique to this process and `name`.
inline std::filesystem::path fresh_temp_dir(const std::string& name) {
  const std::filesystem::path d = std::filesystem::temp_directory_path() /
                                  ("pushbench-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

inline std::string data_file(const std::string& rel) {
  return std::string(PUSHBENCH_TEST_DATA) + "/" + rel;
}

}  // namespace pushbench::test
