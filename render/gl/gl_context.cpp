#include "render/gl/gl_context.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>

#include "engine/core/error.h"

namespace pushbench::render {

const char* GlApi::load(void* (*get_proc)(const char*)) {
#define PUSHBENCH_GL_LOAD(ret, fn, params)                          \
  fn = reinterpret_cast<ret(APIENTRY*) params>(get_proc("gl" #fn)); \
  if (!fn) return "gl" #fn;
  PUSHBENCH_GL_FUNCTIONS(PUSHBENCH_GL_LOAD)
#undef PUSHBENCH_GL_LOAD
  return nullptr;
}

GlBackend parse_backend(const std::string& name, const std::string& what) {
  if (name == "osmesa") return GlBackend::kOsMesa;
  if (name == "egl") return GlBackend::kEgl;
  throw InputError(what + ": GL backend must be 'osmesa' or 'egl', got '" + name + "'");
}

const char* backend_name(GlBackend b) { return b == GlBackend::kEgl ? "egl" : "osmesa"; }

GlBackend default_backend() {
  const char* env = std::getenv("PUSHBENCH_GL");
  if (!env || !*env) return GlBackend::kOsMesa;
  return parse_backend(env, "$PUSHBENCH_GL");
}

std::unique_ptr<GlContext> make_osmesa_context();  // gl_osmesa.cpp
std::unique_ptr<GlContext> make_egl_context();     // gl_egl.cpp

std::unique_ptr<GlContext> GlContext::create(GlBackend backend) {
  return backend == GlBackend::kEgl ? make_egl_context() : make_osmesa_context();
}

void GlContext::bind_target(int width, int height) {
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384)
    throw draw::RenderError("render target " + std::to_string(width) + "x" +
                            std::to_string(height) + " px: size must be within 1..16384");
  make_current();
  if (!fbo_) {
    gl_.GenFramebuffers(1, &fbo_);
    gl_.GenRenderbuffers(1, &colour_rb_);
  }
  gl_.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
  // The storage only grows: small targets of changing size (camera regions) reuse it and draw
  // into its lower-left corner.
  if (width > alloc_w_ || height > alloc_h_) {
    alloc_w_ = std::max(alloc_w_, width);
    alloc_h_ = std::max(alloc_h_, height);
    gl_.BindRenderbuffer(GL_RENDERBUFFER, colour_rb_);
    gl_.RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, alloc_w_, alloc_h_);
    gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_rb_);
    const GLenum status = gl_.CheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE)
      throw draw::RenderError(std::string(backend_name(backend_)) +
                              ": framebuffer incomplete (status " + std::to_string(status) + ")");
  }
  width_ = width;
  height_ = height;
  gl_.Viewport(0, 0, width, height);
}

void GlContext::read_pixels(draw::Image& img) {
  const size_t bytes = static_cast<size_t>(width_) * height_ * 4;
  img.width = width_;
  img.height = height_;
  img.rgba.resize(bytes);
  rows_.resize(bytes);
  std::vector<uint8_t>& rows = rows_;
  gl_.PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl_.ReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
  // GL's rows run bottom-up.
  const size_t stride = static_cast<size_t>(width_) * 4;
  for (int y = 0; y < height_; ++y)
    std::memcpy(&img.rgba[y * stride], &rows[(height_ - 1 - y) * stride], stride);
  for (size_t i = 3; i < img.rgba.size(); i += 4) img.rgba[i] = 255;
}

std::string GlContext::renderer() const {
  const GLubyte* s = gl_.GetString(GL_RENDERER);
  return s ? reinterpret_cast<const char*>(s) : "?";
}

}  // namespace pushbench::render
