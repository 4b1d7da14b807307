// Internal to render/. Off-screen OpenGL contexts: OSMesa (default) and EGL surfaceless, behind one
// interface. No display, no window system. GL entry points are loaded per context (never linked),
// so both backends can live in one process: OSMesa and libglvnd would otherwise fight over gl*
// symbols.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "draw/image.h"
#include "render/gl/backend.h"
#include "render/gl/gl_api.h"

namespace pushbench::render {

/// A current GL context with an RGBA framebuffer object of a given size to draw into.
class GlContext {
 public:
  virtual ~GlContext() = default;
  /// Creates a context; throws RenderError when the backend cannot be opened.
  static std::unique_ptr<GlContext> create(GlBackend backend);

  GlBackend backend() const { return backend_; }
  const GlApi& gl() const { return gl_; }
  /// Makes this context current on the calling thread.
  virtual void make_current() = 0;
  /// Binds an offscreen framebuffer of this size (px), reallocating when it changes.
  void bind_target(int width, int height);
  /// Reads the bound target back into `out` (storage reused), top row first, alpha 255.
  void read_pixels(draw::Image& out);
  /// GL_RENDERER string, for logs and benchmarks.
  std::string renderer() const;

 protected:
  explicit GlContext(GlBackend b) : backend_(b) {}
  GlBackend backend_;
  GlApi gl_;
  unsigned fbo_ = 0, colour_rb_ = 0;  // GL names
  int width_ = 0, height_ = 0;        // px, of the bound target
  int alloc_w_ = 0, alloc_h_ = 0;     // px, of the renderbuffer storage
  std::vector<uint8_t> rows_;         // bottom-up read-back, kept to avoid page faults per frame
};

}  // namespace pushbench::render
