// Internal to render/: the backends' factories and what they share (loading their library at
// run time, llvmpipe's rasteriser threads and their fork rule). Users go through
// create_gl_context() in gl_context.hpp.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/gl_context.hpp"
#include "render/rasteriser.hpp"

namespace snaphover::gl_detail {

// A backend that cannot start here (rasteriser.hpp): auto moves on to the CPU backend.
using BackendUnavailable = render_detail::BackendUnavailable;

// Each factory throws BackendUnavailable naming the library to install. Defined in
// osmesa_context.cpp / egl_context.cpp when CMake found the backend's library, otherwise in
// gl_context.cpp as "built without".
std::unique_ptr<GlContext> create_osmesa_context(int width, int height);
std::unique_ptr<GlContext> create_egl_context(int width, int height, bool hardware);

// A shared library opened at run time with RTLD_LOCAL, so that its gl* symbols never enter the
// process's global namespace (where they would shadow the other backend's). Tries the names in
// order; on failure, why() says what dlopen reported for each.
class Library {
 public:
  explicit Library(const std::vector<std::string>& names);
  bool loaded() const { return handle_ != nullptr; }
  const std::string& why() const { return why_; }
  const std::string& name() const { return name_; }
  // The address of `symbol`, or nullptr.
  void* symbol(const char* symbol) const;

 private:
  void* handle_ = nullptr;  // never closed: drivers keep threads and atexit handlers in it
  std::string name_;
  std::string why_;
};

// llvmpipe starts one rasteriser thread per CPU by default. The closed loop renders on a
// worker thread while its own thread runs the vision, so with as many rasteriser threads as
// CPUs one of them shares a CPU with the vision and the frame waits for its last tiles; with
// two threads per CPU the tiles spread at a finer grain (on 2 vCPUs the overlapped 2D run
// measured 5-12 % faster with 4 threads than with 2; standalone renders the same within the
// noise). Only a default: an LP_NUM_THREADS set by the user is kept. Call before a backend's
// first context (llvmpipe reads the variable when it creates its screen); every backend's
// llvmpipe gets the same setting.
void default_rasteriser_threads();

// One per backend library: the process that created its first context. Mesa creates one
// llvmpipe screen per process and library, with its rasteriser threads, at the first context;
// a child forked afterwards inherits the screen but not the threads.
class DriverProcess {
 public:
  // Notes the first context of this library (call under the backend's creation lock).
  void note_first_context();
  // False in a forked child of the process whose driver started threads.
  bool usable_here() const;

 private:
  std::atomic<long> pid_{0};           // 0 before the first context
  std::atomic<bool> threaded_{false};  // llvmpipe with LP_NUM_THREADS != 0
};

extern const char* const kForkHint;

}  // namespace snaphover::gl_detail
