// The object the link plants' tests hand their plants: a 5 cm disk of 16 vertices (its marker
// ID 1), built here so that the link's tests need no asset files.
#pragma once

#include <cmath>

#include "engine/scene/object_def.h"

namespace pushbench::link {

inline ObjectDef test_disk() {
  ObjectDef o;
  o.name = "test-disk";
  for (int i = 0; i < 16; ++i)
    o.outline.push_back({0.05 * std::cos(i * M_PI / 8), 0.05 * std::sin(i * M_PI / 8)});
  o.marker.id = 1;
  return o;
}

}  // namespace pushbench::link
