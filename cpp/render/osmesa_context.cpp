// OSMesa backend of GlContext: Mesa's llvmpipe rasterises straight into a buffer we own, so a
// frame needs no glReadPixels (OSMesa fills the buffer bottom row first during glFinish).
#include <GL/osmesa.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>
#include <stdexcept>
#include <vector>

#include "render/gl_context.hpp"

namespace snaphover {

namespace {

// Context creation and destruction touch Mesa's global screen; keep them one at a time.
std::mutex& osmesa_global_mutex() {
  static std::mutex m;
  return m;
}

const char* kInstallHint =
    " (libOSMesa, Mesa's off-screen renderer: install it with `apt-get install libosmesa6` on "
    "Debian/Ubuntu; Mesa 25.1 and later no longer ship OSMesa)";

// Debian's libOSMesa carries these gallium software drivers. Mesa 22.3 dereferences a null
// screen (a segfault) when GALLIUM_DRIVER names anything else, so refuse it first.
void check_gallium_driver() {
  const char* driver = std::getenv("GALLIUM_DRIVER");
  if (driver == nullptr || *driver == '\0') return;
  for (const char* known : {"llvmpipe", "softpipe"})
    if (std::strcmp(driver, known) == 0) return;
  throw std::runtime_error(std::string("could not create an OSMesa context: GALLIUM_DRIVER='") + driver +
                           "' is not a software driver OSMesa provides (use llvmpipe or softpipe, or unset it)" +
                           kInstallHint);
}

// Mesa creates one llvmpipe screen per process, with its rasteriser threads, at the first
// context; a child forked afterwards inherits the screen but not the threads.
struct DriverProcess {
  long pid = 0;           // the process that created the first context; 0 before that
  bool threaded = false;  // llvmpipe with LP_NUM_THREADS != 0
};

DriverProcess& driver_process() {
  static DriverProcess process;
  return process;
}

bool driver_usable_here() {
  const DriverProcess& p = driver_process();
  return p.pid == 0 || p.pid == long(::getpid()) || !p.threaded;
}

void note_driver_process() {
  DriverProcess& p = driver_process();
  if (p.pid != 0) return;
  const char* driver = std::getenv("GALLIUM_DRIVER");
  const char* threads = std::getenv("LP_NUM_THREADS");
  const bool llvmpipe = driver == nullptr || *driver == '\0' || std::strcmp(driver, "llvmpipe") == 0;
  p.threaded = llvmpipe && !(threads != nullptr && std::strtol(threads, nullptr, 10) == 0);
  p.pid = long(::getpid());
}

// llvmpipe starts one rasteriser thread per CPU by default. The closed loop renders on a
// worker thread while its own thread runs the vision, so with as many rasteriser threads as
// CPUs one of them shares a CPU with the vision and the frame waits for its last tiles; with
// two threads per CPU the tiles spread at a finer grain (on 2 vCPUs the overlapped 2D run
// measured 5-12 % faster with 4 threads than with 2; standalone renders the same within the
// noise). Only a default: an LP_NUM_THREADS set by the user is kept. Called before the first
// context, under osmesa_global_mutex (llvmpipe reads the variable when it creates its screen).
void default_rasteriser_threads() {
  if (driver_process().pid != 0 || std::getenv("LP_NUM_THREADS") != nullptr) return;
  const long cpus = ::sysconf(_SC_NPROCESSORS_ONLN);
  if (cpus < 2) return;  // one CPU: llvmpipe's default
  const std::string threads = std::to_string(std::min(2 * cpus, 16L));  // llvmpipe's maximum
  ::setenv("LP_NUM_THREADS", threads.c_str(), /*overwrite=*/0);
}

const char* kForkHint =
    "OSMesa's llvmpipe was started with rasteriser threads in the parent process before this process "
    "was forked, and they do not exist here: create renderers only in the worker processes (or use the "
    "multiprocessing 'spawn' / 'forkserver' start method, or LP_NUM_THREADS=0)";

class OsmesaContext final : public GlContext {
 public:
  OsmesaContext(int width, int height)
      : width_(width), height_(height), pixels_(std::size_t(width) * height * 4) {
    std::lock_guard<std::mutex> lock(osmesa_global_mutex());
    check_gallium_driver();
    if (!driver_usable_here()) throw std::runtime_error(std::string("could not create an OSMesa context: ") + kForkHint);
    default_rasteriser_threads();
    note_driver_process();
    context_ = OSMesaCreateContextExt(OSMESA_RGBA, /*depthBits=*/0, /*stencilBits=*/0,
                                      /*accumBits=*/0, /*sharelist=*/nullptr);
    if (context_ == nullptr)
      throw std::runtime_error(std::string("could not create an OSMesa context") + kInstallHint);
  }

  ~OsmesaContext() override {
    // In a forked child, tearing the context down would wait for the parent's threads: leak it.
    if (!driver_usable_here()) return;
    std::lock_guard<std::mutex> lock(osmesa_global_mutex());
    if (OSMesaGetCurrentContext() == context_) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
    OSMesaDestroyContext(context_);
  }

  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;

  void make_current() override {
    if (!OSMesaMakeCurrent(context_, pixels_.data(), GL_UNSIGNED_BYTE, width_, height_))
      throw std::runtime_error(std::string("OSMesaMakeCurrent failed for a ") + std::to_string(width_) +
                               " x " + std::to_string(height_) + " buffer" + kInstallHint);
  }

  const std::uint8_t* finish_frame() override {
    glFinish();
    return pixels_.data();
  }

  void release() override { OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0); }

  bool usable_in_this_process() const override { return driver_usable_here(); }
  std::string backend() const override { return "osmesa"; }
  int width() const override { return width_; }
  int height() const override { return height_; }

 private:
  int width_;
  int height_;
  std::vector<std::uint8_t> pixels_;
  OSMesaContext context_ = nullptr;
};

}  // namespace

std::unique_ptr<GlContext> create_gl_context(int width, int height) {
  return std::make_unique<OsmesaContext>(width, height);
}

}  // namespace snaphover
