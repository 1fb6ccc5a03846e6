// What the GL backends share: their libraries, llvmpipe's threads, context creation by name.
#include "render/gl_context.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <stdexcept>

#include "render/gl_backends.hpp"

namespace snaphover {

namespace gl_detail {

const char* const kForkHint =
    "llvmpipe was started with rasteriser threads in the parent process before this process was forked, "
    "and they do not exist here: create renderers only in the worker processes (or use the "
    "multiprocessing 'spawn' / 'forkserver' start method, or LP_NUM_THREADS=0)";

Library::Library(const std::vector<std::string>& names) {
  for (const std::string& name : names) {
    ::dlerror();
    handle_ = ::dlopen(name.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle_ != nullptr) {
      name_ = name;
      return;
    }
    const char* error = ::dlerror();
    why_ += (why_.empty() ? "" : "; ") + std::string(error ? error : name + ": not found");
  }
}

void* Library::symbol(const char* symbol) const { return handle_ ? ::dlsym(handle_, symbol) : nullptr; }

void default_rasteriser_threads() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (std::getenv("LP_NUM_THREADS") != nullptr) return;
    const long cpus = ::sysconf(_SC_NPROCESSORS_ONLN);
    if (cpus < 2) return;  // one CPU: llvmpipe's default
    const std::string threads = std::to_string(std::min(2 * cpus, 16L));  // llvmpipe's maximum
    ::setenv("LP_NUM_THREADS", threads.c_str(), /*overwrite=*/0);
  });
}

void DriverProcess::note_first_context() {
  if (pid_.load() != 0) return;
  const char* driver = std::getenv("GALLIUM_DRIVER");
  const char* threads = std::getenv("LP_NUM_THREADS");
  const bool llvmpipe = driver == nullptr || *driver == '\0' || std::strcmp(driver, "llvmpipe") == 0;
  threaded_ = llvmpipe && !(threads != nullptr && std::strtol(threads, nullptr, 10) == 0);
  pid_ = long(::getpid());
}

bool DriverProcess::usable_here() const {
  const long pid = pid_.load();
  return pid == 0 || pid == long(::getpid()) || !threaded_.load();
}

#ifndef SNAPHOVER_HAVE_OSMESA
std::unique_ptr<GlContext> create_osmesa_context(int, int) {
  throw BackendUnavailable(
      "the osmesa backend is not in this build: CMake did not find OSMesa (GL/osmesa.h and libOSMesa) or "
      "SNAPHOVER_OSMESA was OFF; install libosmesa6-dev (Debian/Ubuntu) and rebuild, or use the egl backend");
}
#endif

#ifndef SNAPHOVER_HAVE_EGL
std::unique_ptr<GlContext> create_egl_context(int, int, bool) {
  throw BackendUnavailable(
      "the egl backend is not in this build: CMake did not find EGL (EGL/egl.h and libEGL) or SNAPHOVER_EGL "
      "was OFF; install libegl-dev (Debian/Ubuntu) and rebuild, or use the osmesa backend");
}
#endif

}  // namespace gl_detail

namespace render_detail {

std::vector<std::string> gl_backends_compiled() {
  std::vector<std::string> built;
#ifdef SNAPHOVER_HAVE_OSMESA
  built.push_back("osmesa");
#endif
#ifdef SNAPHOVER_HAVE_EGL
  built.push_back("egl");
#endif
  return built;
}

RenderInfo gl_context_info(const std::string& backend) { return create_gl_context(16, 16, backend)->info(); }

}  // namespace render_detail

std::unique_ptr<GlContext> create_gl_context(int width, int height, const std::string& backend) {
  if (backend == "osmesa") return gl_detail::create_osmesa_context(width, height);
  if (backend == "egl") return gl_detail::create_egl_context(width, height, /*hardware=*/false);
  if (backend == "egl-gpu") return gl_detail::create_egl_context(width, height, /*hardware=*/true);
  throw std::invalid_argument("not an OpenGL backend: '" + backend + "' (expected 'osmesa', 'egl' or 'egl-gpu')");
}

}  // namespace snaphover
