// Shared by the render tests: one rasterizer per backend (contexts are slow to open), pixel
// helpers, and the deterministic scenes the snapshot tests and the backend test draw.
#pragma once

#include <gtest/gtest.h>

#include <memory>

#include "engine/control/scenario.h"
#include "engine/core/rng.h"
#include "render/gl/raster.h"
#include "render/view/workbench_view.h"
#include "tests/test_util.h"

namespace pushbench::test {

inline std::unique_ptr<render::Rasterizer>* rasterizer_slots() {
  static std::unique_ptr<render::Rasterizer> r[2];
  return r;
}

inline render::Rasterizer& rasterizer(render::GlBackend b = render::GlBackend::kOsMesa) {
  auto& slot = rasterizer_slots()[b == render::GlBackend::kEgl ? 1 : 0];
  if (!slot) slot = std::make_unique<render::Rasterizer>(b);
  return *slot;
}

/// Closes the shared GL contexts before exit: Mesa's EGL tears itself down in an atexit
/// handler, and a context destroyed after that crashes.
class CloseRasterizers : public testing::Environment {
 public:
  void TearDown() override {
    for (int i = 0; i < 2; ++i) rasterizer_slots()[i].reset();
  }
};

inline bool near_colour(const uint8_t* p, draw::Rgba c, int tol = 8) {
  return std::abs(p[0] - c.r) <= tol && std::abs(p[1] - c.g) <= tol && std::abs(p[2] - c.b) <= tol;
}

/// Pixels of `img` inside [x0,x1) x [y0,y1) that are not the colour `bg`.
inline long ink_pixels(const draw::Image& img, int x0, int y0, int x1, int y1, draw::Rgba bg) {
  long n = 0;
  for (int y = std::max(0, y0); y < std::min(img.height, y1); ++y)
    for (int x = std::max(0, x0); x < std::min(img.width, x1); ++x)
      n += !near_colour(img.pixel(x, y), bg, 3);
  return n;
}

/// The view of a rig after `pushes` seeded random pushes, with the tracked paths.
inline SceneView pushed_view(const std::string& object, int pushes, uint64_t seed) {
  Setup s = load_setup("fig10", object);
  Rig rig(s.scene, s.object, s.scene.start_named("A"), seed);
  std::vector<Vec2> rt, ot;
  rig.set_tick_observer([&](const Rig& r) {
    rt.push_back(r.state().X_WR.p);
    ot.push_back(r.state().X_WO.p);
  });
  Rng rng(seed);
  random_pushes(rig, pushes, rng);
  rig.set_tick_observer(nullptr);
  SceneView v = make_scene_view(rig);
  v.robot_track = rt;
  v.object_track = ot;
  return v;
}

}  // namespace pushbench::test
