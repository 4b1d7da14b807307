// The GL 1.x/3.0 entry points the renderers use, loaded through the context's
// get-proc-address (OSMesaGetProcAddress / eglGetProcAddress) instead of linked.
#pragma once

#include <GL/gl.h>
#include <GL/glext.h>

namespace pushbench::render {

// X(return type, name, parameter list)
#define PUSHBENCH_GL_FUNCTIONS(X)                                                 \
  X(void, Viewport, (GLint, GLint, GLsizei, GLsizei))                             \
  X(void, ClearColor, (GLfloat, GLfloat, GLfloat, GLfloat))                       \
  X(void, Clear, (GLbitfield))                                                    \
  X(void, Enable, (GLenum))                                                       \
  X(void, Disable, (GLenum))                                                      \
  X(void, BlendFunc, (GLenum, GLenum))                                            \
  X(void, Scissor, (GLint, GLint, GLsizei, GLsizei))                              \
  X(void, MatrixMode, (GLenum))                                                   \
  X(void, LoadIdentity, ())                                                       \
  X(void, Ortho, (GLdouble, GLdouble, GLdouble, GLdouble, GLdouble, GLdouble))    \
  X(void, EnableClientState, (GLenum))                                            \
  X(void, DisableClientState, (GLenum))                                           \
  X(void, VertexPointer, (GLint, GLenum, GLsizei, const void*))                   \
  X(void, TexCoordPointer, (GLint, GLenum, GLsizei, const void*))                 \
  X(void, ColorPointer, (GLint, GLenum, GLsizei, const void*))                    \
  X(void, DrawElements, (GLenum, GLsizei, GLenum, const void*))                   \
  X(void, GenTextures, (GLsizei, GLuint*))                                        \
  X(void, DeleteTextures, (GLsizei, const GLuint*))                               \
  X(void, BindTexture, (GLenum, GLuint))                                          \
  X(void, TexParameteri, (GLenum, GLenum, GLint))                                 \
  X(void, TexEnvi, (GLenum, GLenum, GLint))                                       \
  X(void, TexImage2D,                                                             \
    (GLenum, GLint, GLint, GLsizei, GLsizei, GLint, GLenum, GLenum, const void*)) \
  X(void, PixelStorei, (GLenum, GLint))                                           \
  X(void, ReadPixels, (GLint, GLint, GLsizei, GLsizei, GLenum, GLenum, void*))    \
  X(const GLubyte*, GetString, (GLenum))                                          \
  X(GLenum, GetError, ())                                                         \
  X(void, Finish, ())                                                             \
  X(void, ShadeModel, (GLenum))                                                   \
  X(void, GenFramebuffers, (GLsizei, GLuint*))                                    \
  X(void, DeleteFramebuffers, (GLsizei, const GLuint*))                           \
  X(void, BindFramebuffer, (GLenum, GLuint))                                      \
  X(void, GenRenderbuffers, (GLsizei, GLuint*))                                   \
  X(void, DeleteRenderbuffers, (GLsizei, const GLuint*))                          \
  X(void, BindRenderbuffer, (GLenum, GLuint))                                     \
  X(void, RenderbufferStorage, (GLenum, GLenum, GLsizei, GLsizei))                \
  X(void, FramebufferRenderbuffer, (GLenum, GLenum, GLenum, GLuint))              \
  X(GLenum, CheckFramebufferStatus, (GLenum))

struct GlApi {
#define PUSHBENCH_GL_MEMBER(ret, name, params) ret(APIENTRY* name) params = nullptr;
  PUSHBENCH_GL_FUNCTIONS(PUSHBENCH_GL_MEMBER)
#undef PUSHBENCH_GL_MEMBER

  /// Loads every entry point; returns the name of the first one missing, or nullptr.
  const char* load(void* (*get_proc)(const char* name));
};

}  // namespace pushbench::render
