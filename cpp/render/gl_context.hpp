// The one place that knows how an offscreen OpenGL context is created. The drawing code in
// renderer.cpp only issues GL calls, through the context's function table gl(), between
// make_current() and finish_frame(). Two backends implement it:
//   osmesa   Mesa's off-screen renderer (llvmpipe draws straight into our buffer); Mesa 25.1
//            removed it, Debian 12 still ships it (libosmesa6).
//   egl      EGL with a framebuffer object, no window: the device platform's software device
//            (Mesa's llvmpipe) or, without one, the surfaceless platform (libEGL through glvnd
//            plus a vendor library: Mesa's libegl-mesa0).
//   egl-gpu  EGL on the first hardware device (a GPU with its EGL vendor library).
// Both can live in one process: neither links a libGL; each resolves its GL entry points
// through its own loader. (Which backend "auto" picks: backend.hpp.)
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "render/backend.hpp"
#include "render/gl_functions.hpp"

namespace snaphover {

class GlContext {
 public:
  virtual ~GlContext() = default;
  // Binds the context and its width x height RGBA8 colour buffer to the calling thread.
  virtual void make_current() = 0;
  // Completes all drawing and returns the colour buffer: RGBA8, GL row order (bottom row of
  // the framebuffer first), 4 * width bytes per row. Valid until the next make_current().
  virtual const std::uint8_t* finish_frame() = 0;
  // Unbinds the context from the calling thread (so another thread may bind it next).
  virtual void release() = 0;
  // False in a process forked after the GL driver started worker threads (llvmpipe's
  // rasteriser threads stay in the parent; using the context would wait for them forever).
  virtual bool usable_in_this_process() const = 0;
  virtual int width() const = 0;
  virtual int height() const = 0;
  // True when the colour buffer is a framebuffer object (EGL): Mesa rasterises those without
  // the y inversion it applies to a window-system buffer (OSMesa's), so the renderer draws
  // with clip y negated back and finish_frame() returns the rows reversed. Both backends then
  // rasterise the same window coordinates and give the same buffer.
  virtual bool flips_rows() const { return false; }

  // The GL entry points of this context (valid while it is current).
  const GlFunctions& gl() const { return gl_; }
  const GlInfo& info() const { return info_; }
  const std::string& backend() const { return info_.backend; }

 protected:
  // Called by a backend's constructor with the context current: fills gl() and info().
  template <typename GetProc>
  void load_gl(GetProc get_proc, const std::string& backend) {
    gl_.load(get_proc, backend);
    info_.backend = backend;
    auto text = [this](GLenum name) {
      const GLubyte* s = gl_.GetString(name);
      return s ? std::string(reinterpret_cast<const char*>(s)) : std::string();
    };
    info_.vendor = text(GL_VENDOR);
    info_.renderer = text(GL_RENDERER);
    info_.version = text(GL_VERSION);
  }

 private:
  GlFunctions gl_;
  GlInfo info_;
};

// A width x height context of a GL backend: "osmesa", "egl" or "egl-gpu" (names resolved by
// resolve_gl_backend, backend.hpp). Throws render_detail::BackendUnavailable naming the
// library to install when the backend is not built or cannot start here.
std::unique_ptr<GlContext> create_gl_context(int width, int height, const std::string& backend);

}  // namespace snaphover
