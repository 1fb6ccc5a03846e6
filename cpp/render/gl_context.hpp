// The one place that knows how an offscreen OpenGL context is created. The drawing code in
// renderer.cpp only issues GL calls, through the context's function table gl(), between
// make_current() and finish_frame(). Two backends implement it:
//   osmesa   Mesa's off-screen renderer (llvmpipe draws straight into our buffer); Mesa 25.1
//            removed it, Debian 12 still ships it (libosmesa6).
//   egl      EGL with a framebuffer object, no window: the device platform's software device
//            (Mesa's llvmpipe) or, without one, the surfaceless platform (libEGL through glvnd
//            plus a vendor library: Mesa's libegl-mesa0).
//   egl-gpu  EGL on the first hardware device (a GPU with its EGL vendor library).
// "auto" is egl where a context can be made, else osmesa. Both backends can live in one
// process: neither links a libGL; each resolves its GL entry points through its own loader.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "render/gl_functions.hpp"

namespace snaphover {

// What a context reports about itself: the backend name and the GL strings.
struct GlInfo {
  std::string backend;   // "osmesa" | "egl" | "egl-gpu"
  std::string vendor;    // GL_VENDOR
  std::string renderer;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  std::string version;   // GL_VERSION
};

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

// The environment variable that chooses the backend when none is given.
constexpr const char* kGlBackendVariable = "SNAPHOVER_GL";
// The backend when neither the caller nor SNAPHOVER_GL chooses one.
constexpr const char* kDefaultGlBackend = "auto";

// Every name create_gl_context accepts: auto, osmesa, egl, egl-gpu.
std::vector<std::string> gl_backend_choices();
// The backends compiled into this build ("osmesa", "egl"; egl-gpu comes with egl).
std::vector<std::string> gl_backends_built();
// The backend a request names: "" = $SNAPHOVER_GL, else kDefaultGlBackend. Throws
// std::invalid_argument for a name that is not a choice (saying where it came from).
std::string resolve_gl_backend(const std::string& requested);

// A width x height context of the requested backend (see resolve_gl_backend). Throws
// std::invalid_argument for an unknown name, std::runtime_error naming the library to install
// when the backend cannot start (auto: when neither can, with both reasons).
std::unique_ptr<GlContext> create_gl_context(int width, int height, const std::string& backend = "");

// The backend, vendor, renderer and version a context of that request gets (one 16 x 16
// context, made and destroyed).
GlInfo gl_info(const std::string& backend = "");

}  // namespace snaphover
