// The one place that knows how an offscreen OpenGL context is created. The drawing code in
// renderer.cpp only issues GL calls between make_current() and finish_frame(); a new backend
// (EGL surfaceless with llvmpipe or a GPU, once Mesa drops OSMesa in 25.1) implements this
// interface (rendering into an FBO and reading it back in finish_frame) and is returned by
// create_gl_context(), without touching the drawing code.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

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
  virtual std::string backend() const = 0;
  virtual int width() const = 0;
  virtual int height() const = 0;
};

// The backend of this build (OSMesa). Throws std::runtime_error naming the library to install
// when no context can be created.
std::unique_ptr<GlContext> create_gl_context(int width, int height);

}  // namespace snaphover
