// The OpenGL entry points snaphover calls, resolved per context through the backend's own
// loader (OSMesaGetProcAddress, eglGetProcAddress) instead of linking a libGL.
//
// Why a table: OSMesa's libOSMesa and glvnd's libOpenGL both export glDrawArrays & co. A
// process linked against both resolves every gl* call to whichever comes first, and glvnd's
// stubs silently do nothing when an OSMesa context is current (and the reverse). Calling
// through the pointers a backend hands out keeps both backends usable in one process.
#pragma once

#include <GL/gl.h>

#include <stdexcept>
#include <string>

namespace snaphover {

// GL 3.0 framebuffer-object types and enums (core since 3.0; the EGL backend draws into one).
// Declared here so that only <GL/gl.h> (GL 1.x) is needed.
#ifndef GL_FRAMEBUFFER
#define GL_FRAMEBUFFER 0x8D40
#define GL_RENDERBUFFER 0x8D41
#define GL_COLOR_ATTACHMENT0 0x8CE0
#define GL_FRAMEBUFFER_COMPLETE 0x8CD5
#endif
#ifndef GL_MIRRORED_REPEAT
#define GL_MIRRORED_REPEAT 0x8370
#endif

// X(return type, name without the gl prefix, parameter list)
#define SNAPHOVER_GL_FUNCTIONS(X)                                                                              \
  X(void, BindTexture, (GLenum target, GLuint texture))                                                       \
  X(void, Clear, (GLbitfield mask))                                                                           \
  X(void, ClearColor, (GLfloat red, GLfloat green, GLfloat blue, GLfloat alpha))                              \
  X(void, DeleteTextures, (GLsizei n, const GLuint* textures))                                                \
  X(void, Disable, (GLenum cap))                                                                              \
  X(void, DrawArrays, (GLenum mode, GLint first, GLsizei count))                                              \
  X(void, Enable, (GLenum cap))                                                                               \
  X(void, EnableClientState, (GLenum array))                                                                  \
  X(void, Finish, (void))                                                                                     \
  X(void, GenTextures, (GLsizei n, GLuint * textures))                                                        \
  X(void, GenerateMipmap, (GLenum target))                                                                    \
  X(GLenum, GetError, (void))                                                                                 \
  X(void, GetIntegerv, (GLenum pname, GLint * data))                                                          \
  X(const GLubyte*, GetString, (GLenum name))                                                                 \
  X(void, GetTexImage, (GLenum target, GLint level, GLenum format, GLenum type, void* pixels))                \
  X(void, GetTexLevelParameteriv, (GLenum target, GLint level, GLenum pname, GLint * params))                 \
  X(void, LoadIdentity, (void))                                                                               \
  X(void, LoadMatrixd, (const GLdouble* m))                                                                   \
  X(void, MatrixMode, (GLenum mode))                                                                          \
  X(void, PixelStorei, (GLenum pname, GLint param))                                                           \
  X(void, ReadPixels, (GLint x, GLint y, GLsizei width, GLsizei height, GLenum format, GLenum type, void* data)) \
  X(void, TexCoordPointer, (GLint size, GLenum type, GLsizei stride, const void* pointer))                    \
  X(void, TexEnvi, (GLenum target, GLenum pname, GLint param))                                                \
  X(void, TexImage2D, (GLenum target, GLint level, GLint internalformat, GLsizei width, GLsizei height,       \
                       GLint border, GLenum format, GLenum type, const void* pixels))                         \
  X(void, TexParameteri, (GLenum target, GLenum pname, GLint param))                                          \
  X(void, VertexPointer, (GLint size, GLenum type, GLsizei stride, const void* pointer))                      \
  X(void, Viewport, (GLint x, GLint y, GLsizei width, GLsizei height))                                        \
  X(void, GenFramebuffers, (GLsizei n, GLuint * framebuffers))                                                \
  X(void, BindFramebuffer, (GLenum target, GLuint framebuffer))                                               \
  X(void, DeleteFramebuffers, (GLsizei n, const GLuint* framebuffers))                                        \
  X(void, GenRenderbuffers, (GLsizei n, GLuint * renderbuffers))                                              \
  X(void, BindRenderbuffer, (GLenum target, GLuint renderbuffer))                                             \
  X(void, DeleteRenderbuffers, (GLsizei n, const GLuint* renderbuffers))                                      \
  X(void, RenderbufferStorage, (GLenum target, GLenum internalformat, GLsizei width, GLsizei height))         \
  X(void, FramebufferRenderbuffer, (GLenum target, GLenum attachment, GLenum renderbuffertarget,              \
                                    GLuint renderbuffer))                                                     \
  X(GLenum, CheckFramebufferStatus, (GLenum target))

struct GlFunctions {
#define SNAPHOVER_GL_POINTER(ret, name, params) ret(APIENTRY* name) params = nullptr;
  SNAPHOVER_GL_FUNCTIONS(SNAPHOVER_GL_POINTER)
#undef SNAPHOVER_GL_POINTER

  // Fills every entry from get_proc("glName"); throws std::runtime_error naming the first one
  // the backend does not provide.
  template <typename GetProc>
  void load(GetProc get_proc, const std::string& backend) {
#define SNAPHOVER_GL_LOAD(ret, name, params)                                                          \
  name = reinterpret_cast<ret(APIENTRY*) params>(get_proc("gl" #name));                             \
  if (name == nullptr)                                                                               \
    throw std::runtime_error("the " + backend + " OpenGL context does not provide gl" #name         \
                             " (OpenGL 3.0 with the compatibility profile is needed)");
    SNAPHOVER_GL_FUNCTIONS(SNAPHOVER_GL_LOAD)
#undef SNAPHOVER_GL_LOAD
  }
};

}  // namespace snaphover
