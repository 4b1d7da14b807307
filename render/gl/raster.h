// Rasterizes a Canvas with OpenGL on an off-screen context: Dear ImGui's draw lists tessellate
// anti-aliased lines, discs and TrueType text; a small fixed-function renderer draws them.
#pragma once

#include <functional>
#include <memory>

#include "draw/canvas.h"
#include "draw/image.h"
#include "render/gl/backend.h"

namespace pushbench::render {

class GlContext;

/// Path of the TrueType font used everywhere: $PUSHBENCH_FONT, else Debian's DejaVu Sans.
std::string font_path();
/// Advance width of `text` at `size` px in the figure font (DejaVu Sans), for layout: measured
/// by the backend's own font (ImGui's atlas, CPU only), so that canvases need no font code.
double text_width(const std::string& text, double size);

/// Mouse state for one frame of the ImGui panels, in the view's pixels.
struct UiInput {
  float x = -1.0f, y = -1.0f;  // px; negative: the mouse is not over the view
  bool down[3] = {};           // left, right, middle button held
  float wheel = 0.0f;          // notches this frame (+ = away from the user)
};

class Rasterizer {
 public:
  /// Opens its own GL context on `backend`; throws RenderError (no font, no context).
  explicit Rasterizer(GlBackend backend = default_backend());
  ~Rasterizer();
  Rasterizer(const Rasterizer&) = delete;
  Rasterizer& operator=(const Rasterizer&) = delete;

  /// Draws the canvas and reads it back. Thread-safe (ImGui's context is global: one at a time).
  draw::Image draw(const draw::Canvas& canvas);
  /// The same into `out`, reusing its storage (video loops: no allocation per frame).
  void draw(const draw::Canvas& canvas, draw::Image& out);
  /// The same with ImGui widgets on top: `widgets` runs inside the frame (it may call any ImGui
  /// widget) after the canvas was laid down, with `input` as the frame's mouse and text of
  /// `font_size` px (DejaVu Sans).
  void draw(const draw::Canvas& canvas, draw::Image& out, const UiInput& input,
            const std::function<void()>& widgets, double font_size = 15.0);
  GlBackend backend() const;
  /// The GL renderer string (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)").
  std::string renderer() const;

 private:
  struct Impl;
  std::unique_ptr<GlContext> gl_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pushbench::render
