// OSMesa backend of GlContext: Mesa's llvmpipe rasterises straight into a buffer we own, so a
// frame needs no glReadPixels (OSMesa fills the buffer bottom row first during glFinish).
// libOSMesa is opened at run time (gl_backends.hpp: Library), so that its gl* symbols stay out
// of the global namespace and a build with OSMesa still imports where the library is absent.
#include <GL/osmesa.h>

#include <cstdlib>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/gl_backends.hpp"

namespace snaphover::gl_detail {

namespace {

const char* kInstallHint =
    " (libOSMesa, Mesa's off-screen renderer: install it with `apt-get install libosmesa6` on "
    "Debian/Ubuntu; Mesa 25.1 and later no longer ship OSMesa: use the egl backend there)";

// The OSMesa entry points, from the library opened once per process.
struct OsmesaApi {
  decltype(&::OSMesaCreateContextExt) CreateContextExt = nullptr;
  decltype(&::OSMesaMakeCurrent) MakeCurrent = nullptr;
  decltype(&::OSMesaGetCurrentContext) GetCurrentContext = nullptr;
  decltype(&::OSMesaDestroyContext) DestroyContext = nullptr;
  decltype(&::OSMesaGetProcAddress) GetProcAddress = nullptr;
  std::string error;  // why the library cannot be used; empty when it can
};

const OsmesaApi& osmesa_api() {
  static const OsmesaApi api = [] {
    OsmesaApi a;
    static const Library library({"libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so"});
    if (!library.loaded()) {
      a.error = "could not load libOSMesa: " + library.why() + kInstallHint;
      return a;
    }
    auto get = [&](auto& fn, const char* name) {
      fn = reinterpret_cast<std::remove_reference_t<decltype(fn)>>(library.symbol(name));
      if (fn == nullptr && a.error.empty()) a.error = library.name() + " has no " + name + kInstallHint;
    };
    get(a.CreateContextExt, "OSMesaCreateContextExt");
    get(a.MakeCurrent, "OSMesaMakeCurrent");
    get(a.GetCurrentContext, "OSMesaGetCurrentContext");
    get(a.DestroyContext, "OSMesaDestroyContext");
    get(a.GetProcAddress, "OSMesaGetProcAddress");
    return a;
  }();
  return api;
}

// Context creation and destruction touch Mesa's global screen; keep them one at a time.
std::mutex& osmesa_global_mutex() {
  static std::mutex m;
  return m;
}

DriverProcess& osmesa_driver_process() {
  static DriverProcess process;
  return process;
}

// Debian's libOSMesa carries these gallium software drivers. Mesa 22.3 dereferences a null
// screen (a segfault) when GALLIUM_DRIVER names anything else, so refuse it first.
void check_gallium_driver() {
  const char* driver = std::getenv("GALLIUM_DRIVER");
  if (driver == nullptr || *driver == '\0') return;
  for (const char* known : {"llvmpipe", "softpipe"})
    if (std::strcmp(driver, known) == 0) return;
  throw BackendUnavailable(std::string("could not create an OSMesa context: GALLIUM_DRIVER='") + driver +
                           "' is not a software driver OSMesa provides (use llvmpipe or softpipe, or unset it)" +
                           kInstallHint);
}

class OsmesaContext final : public GlContext {
 public:
  OsmesaContext(int width, int height)
      : api_(osmesa_api()), width_(width), height_(height), pixels_(std::size_t(width) * height * 4) {
    if (!api_.error.empty()) throw BackendUnavailable(api_.error);
    {
      std::lock_guard<std::mutex> lock(osmesa_global_mutex());
      check_gallium_driver();
      if (!osmesa_driver_process().usable_here())
        throw std::runtime_error(std::string("could not create an OSMesa context: ") + kForkHint);
      default_rasteriser_threads();
      osmesa_driver_process().note_first_context();
      context_ = api_.CreateContextExt(OSMESA_RGBA, /*depthBits=*/0, /*stencilBits=*/0,
                                       /*accumBits=*/0, /*sharelist=*/nullptr);
      if (context_ == nullptr)
        throw BackendUnavailable(std::string("could not create an OSMesa context") + kInstallHint);
    }
    try {
      make_current();
      load_gl([this](const char* name) { return reinterpret_cast<void*>(api_.GetProcAddress(name)); }, "osmesa");
      release();
    } catch (...) {
      destroy();
      throw;
    }
  }

  ~OsmesaContext() override { destroy(); }

  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;

  void make_current() override {
    if (!api_.MakeCurrent(context_, pixels_.data(), GL_UNSIGNED_BYTE, width_, height_))
      throw std::runtime_error(std::string("OSMesaMakeCurrent failed for a ") + std::to_string(width_) +
                               " x " + std::to_string(height_) + " buffer" + kInstallHint);
  }

  const std::uint8_t* finish_frame() override {
    gl().Finish();
    return pixels_.data();
  }

  void release() override { api_.MakeCurrent(nullptr, nullptr, 0, 0, 0); }

  bool usable_in_this_process() const override { return osmesa_driver_process().usable_here(); }
  int width() const override { return width_; }
  int height() const override { return height_; }

 private:
  void destroy() {
    // In a forked child, tearing the context down would wait for the parent's threads: leak it.
    if (context_ == nullptr || !usable_in_this_process()) return;
    std::lock_guard<std::mutex> lock(osmesa_global_mutex());
    if (api_.GetCurrentContext() == context_) api_.MakeCurrent(nullptr, nullptr, 0, 0, 0);
    api_.DestroyContext(context_);
    context_ = nullptr;
  }

  const OsmesaApi& api_;
  int width_;
  int height_;
  std::vector<std::uint8_t> pixels_;
  OSMesaContext context_ = nullptr;
};

}  // namespace

std::unique_ptr<GlContext> create_osmesa_context(int width, int height) {
  return std::make_unique<OsmesaContext>(width, height);
}

}  // namespace snaphover::gl_detail
