// EGL surfaceless backend (EGL_MESA_platform_surfaceless): desktop GL, compatibility profile,
// no surface at all; drawing goes to the context's framebuffer object. It outlives OSMesa,
// which Mesa removed in 25.1.
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstring>

#include "render/gl/gl_context.h"

namespace pushbench::render {

namespace {

void* egl_proc(const char* name) { return reinterpret_cast<void*>(eglGetProcAddress(name)); }

std::string egl_error(const char* what) {
  char buf[64];
  std::snprintf(buf, sizeof buf, " (EGL error 0x%04x)", eglGetError());
  return std::string("egl: ") + what + buf;
}

class EglContext final : public GlContext {
 public:
  EglContext() : GlContext(GlBackend::kEgl) {
    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!client || !std::strstr(client, "EGL_MESA_platform_surfaceless"))
      throw draw::RenderError("egl: EGL_MESA_platform_surfaceless is not available");
    auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!get_display) throw draw::RenderError("egl: eglGetPlatformDisplayEXT is not available");
    dpy_ = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major = 0, minor = 0;
    if (dpy_ == EGL_NO_DISPLAY || !eglInitialize(dpy_, &major, &minor))
      throw draw::RenderError(egl_error("eglInitialize failed"));
    if (!eglBindAPI(EGL_OPENGL_API))
      throw draw::RenderError(egl_error("desktop OpenGL is not available"));
    const EGLint config_attribs[] = {EGL_SURFACE_TYPE,
                                     EGL_PBUFFER_BIT,
                                     EGL_RENDERABLE_TYPE,
                                     EGL_OPENGL_BIT,
                                     EGL_RED_SIZE,
                                     8,
                                     EGL_GREEN_SIZE,
                                     8,
                                     EGL_BLUE_SIZE,
                                     8,
                                     EGL_NONE};
    EGLConfig config = nullptr;
    EGLint n = 0;
    if (!eglChooseConfig(dpy_, config_attribs, &config, 1, &n) || n < 1)
      throw draw::RenderError(egl_error("no RGB8 OpenGL config"));
    const EGLint ctx_attribs[] = {EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                  EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT, EGL_NONE};
    ctx_ = eglCreateContext(dpy_, config, EGL_NO_CONTEXT, ctx_attribs);
    if (ctx_ == EGL_NO_CONTEXT) throw draw::RenderError(egl_error("eglCreateContext failed"));
    make_current();
    if (const char* missing = gl_.load(&egl_proc))
      throw draw::RenderError(std::string("egl: GL entry point missing: ") + missing);
  }
  ~EglContext() override {
    eglMakeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (ctx_ != EGL_NO_CONTEXT) eglDestroyContext(dpy_, ctx_);
    // The display is shared by the process; eglTerminate would pull it from other contexts.
  }

  void make_current() override {
    if (!eglMakeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx_))
      throw draw::RenderError(egl_error("eglMakeCurrent failed"));
  }

 private:
  EGLDisplay dpy_ = EGL_NO_DISPLAY;
  EGLContext ctx_ = EGL_NO_CONTEXT;
};

}  // namespace

std::unique_ptr<GlContext> make_egl_context() { return std::make_unique<EglContext>(); }

}  // namespace pushbench::render
