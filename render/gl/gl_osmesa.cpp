// OSMesa backend (Mesa 22.3, llvmpipe): a compatibility-profile context; drawing goes to the
// context's framebuffer object, so the OSMesa buffer itself stays 1x1.
#include <GL/osmesa.h>

#include "render/gl/gl_context.h"

namespace pushbench::render {

namespace {

void* osmesa_proc(const char* name) { return reinterpret_cast<void*>(OSMesaGetProcAddress(name)); }

class OsMesaContext final : public GlContext {
 public:
  OsMesaContext() : GlContext(GlBackend::kOsMesa) {
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           0,
                           OSMESA_STENCIL_BITS,
                           0,
                           OSMESA_PROFILE,
                           OSMESA_COMPAT_PROFILE,
                           0};
    ctx_ = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!ctx_) throw draw::RenderError("osmesa: OSMesaCreateContextAttribs failed");
    make_current();
    if (const char* missing = gl_.load(&osmesa_proc))
      throw draw::RenderError(std::string("osmesa: GL entry point missing: ") + missing);
  }
  ~OsMesaContext() override { OSMesaDestroyContext(ctx_); }

  void make_current() override {
    if (!OSMesaMakeCurrent(ctx_, &dummy_, GL_UNSIGNED_BYTE, 1, 1))
      throw draw::RenderError("osmesa: OSMesaMakeCurrent failed");
  }

 private:
  OSMesaContext ctx_ = nullptr;
  uint32_t dummy_ = 0;  // the 1x1 OSMesa colour buffer
};

}  // namespace

std::unique_ptr<GlContext> make_osmesa_context() { return std::make_unique<OsMesaContext>(); }

}  // namespace pushbench::render
