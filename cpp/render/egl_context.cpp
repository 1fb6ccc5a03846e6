// EGL backend of GlContext: a context without any window or surface (EGL_KHR_surfaceless_context)
// draws into a framebuffer object with a colour renderbuffer of the camera's size, read back
// with glReadPixels. The display is, for "egl", the device platform's software device (Mesa's
// llvmpipe, EGL_MESA_device_software) or else the surfaceless platform; for "egl-gpu", the
// first device that is not software. libEGL (glvnd's dispatcher, which picks the vendor library
// such as Mesa's libEGL_mesa) is opened at run time, and every GL entry point comes from
// eglGetProcAddress, so no libGL/libOpenGL is linked and OSMesa's gl* symbols cannot shadow it.
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstring>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/gl_backends.hpp"

namespace snaphover::gl_detail {

namespace {

const char* kLibraryHint =
    " (glvnd's libEGL: install it with `apt-get install libegl1` on Debian/Ubuntu, or use the osmesa backend)";
const char* kVendorHint =
    " (an EGL vendor library that can draw without a window: Mesa's, `apt-get install libegl-mesa0 "
    "libgl1-mesa-dri` on Debian/Ubuntu, which gives llvmpipe; or use the osmesa backend)";
const char* kGpuHint =
    " (egl-gpu needs a GPU with its EGL vendor library: NVIDIA's driver, or Mesa's libegl-mesa0 with a "
    "/dev/dri/renderD* node; use backend 'egl' for llvmpipe)";

bool has_extension(const char* list, const char* name) {
  if (list == nullptr) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

std::string egl_error_name(EGLint error) {
  switch (error) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
    default: return "EGL error " + std::to_string(error);
  }
}

// The EGL entry points, from the library opened once per process.
struct EglApi {
  decltype(&::eglGetProcAddress) GetProcAddress = nullptr;
  decltype(&::eglGetError) GetError = nullptr;
  decltype(&::eglInitialize) Initialize = nullptr;
  decltype(&::eglQueryString) QueryString = nullptr;
  decltype(&::eglChooseConfig) ChooseConfig = nullptr;
  decltype(&::eglBindAPI) BindAPI = nullptr;
  decltype(&::eglCreateContext) CreateContext = nullptr;
  decltype(&::eglDestroyContext) DestroyContext = nullptr;
  decltype(&::eglMakeCurrent) MakeCurrent = nullptr;
  decltype(&::eglGetCurrentContext) GetCurrentContext = nullptr;
  // Extensions (client): platform displays and device enumeration.
  PFNEGLGETPLATFORMDISPLAYEXTPROC GetPlatformDisplayEXT = nullptr;
  PFNEGLQUERYDEVICESEXTPROC QueryDevicesEXT = nullptr;
  PFNEGLQUERYDEVICESTRINGEXTPROC QueryDeviceStringEXT = nullptr;
  std::string client_extensions;
  std::string error;  // why the library cannot be used; empty when it can
};

const EglApi& egl_api() {
  static const EglApi api = [] {
    EglApi a;
    static const Library library({"libEGL.so.1", "libEGL.so"});
    if (!library.loaded()) {
      a.error = "could not load libEGL: " + library.why() + kLibraryHint;
      return a;
    }
    auto get = [&](auto& fn, const char* name) {
      fn = reinterpret_cast<std::remove_reference_t<decltype(fn)>>(library.symbol(name));
      if (fn == nullptr && a.error.empty()) a.error = library.name() + " has no " + name + kLibraryHint;
    };
    get(a.GetProcAddress, "eglGetProcAddress");
    get(a.GetError, "eglGetError");
    get(a.Initialize, "eglInitialize");
    get(a.QueryString, "eglQueryString");
    get(a.ChooseConfig, "eglChooseConfig");
    get(a.BindAPI, "eglBindAPI");
    get(a.CreateContext, "eglCreateContext");
    get(a.DestroyContext, "eglDestroyContext");
    get(a.MakeCurrent, "eglMakeCurrent");
    get(a.GetCurrentContext, "eglGetCurrentContext");
    if (!a.error.empty()) return a;
    const char* client = a.QueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);  // EGL_EXT_client_extensions
    a.client_extensions = client ? client : "";
    a.GetPlatformDisplayEXT =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(a.GetProcAddress("eglGetPlatformDisplayEXT"));
    a.QueryDevicesEXT = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(a.GetProcAddress("eglQueryDevicesEXT"));
    a.QueryDeviceStringEXT =
        reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(a.GetProcAddress("eglQueryDeviceStringEXT"));
    if (a.GetPlatformDisplayEXT == nullptr || !has_extension(client, "EGL_EXT_platform_base"))
      a.error = library.name() + " offers no platform displays (EGL_EXT_platform_base)" + kVendorHint;
    return a;
  }();
  return api;
}

// An initialised display (never terminated: eglTerminate would end it for every context of
// the process; displays are few and live as long as the process).
struct Display {
  EGLDisplay display = EGL_NO_DISPLAY;
  std::string error;  // why none could be made
};

Display initialise(const EglApi& api, EGLenum platform, void* native, const char* what, std::string& tried) {
  Display d;
  EGLDisplay display = api.GetPlatformDisplayEXT(platform, native, nullptr);
  EGLint major = 0, minor = 0;
  if (display == EGL_NO_DISPLAY) {
    tried += std::string(tried.empty() ? "" : "; ") + what + ": no display (" + egl_error_name(api.GetError()) + ")";
  } else if (!api.Initialize(display, &major, &minor)) {
    tried += std::string(tried.empty() ? "" : "; ") + what + ": eglInitialize failed (" +
             egl_error_name(api.GetError()) + ")";
  } else if (!has_extension(api.QueryString(display, EGL_EXTENSIONS), "EGL_KHR_surfaceless_context")) {
    tried += std::string(tried.empty() ? "" : "; ") + what + ": no EGL_KHR_surfaceless_context";
  } else {
    d.display = display;
  }
  return d;
}

// The display of a kind (software / hardware), made once; called under egl_global_mutex().
Display find_display(const EglApi& api, bool hardware) {
  std::string tried;
  const char* client = api.client_extensions.c_str();
  if (api.QueryDevicesEXT != nullptr && api.QueryDeviceStringEXT != nullptr &&
      has_extension(client, "EGL_EXT_platform_device")) {
    EGLint count = 0;
    std::vector<EGLDeviceEXT> devices;
    if (api.QueryDevicesEXT(0, nullptr, &count) && count > 0) {
      devices.resize(std::size_t(count));
      if (!api.QueryDevicesEXT(count, devices.data(), &count)) count = 0;
      devices.resize(std::size_t(count));
    }
    int skipped = 0;
    for (std::size_t i = 0; i < devices.size(); ++i) {
      const char* extensions = api.QueryDeviceStringEXT(devices[i], EGL_EXTENSIONS);
      const bool software = has_extension(extensions, "EGL_MESA_device_software");
      if (software == hardware) {
        ++skipped;
        continue;
      }
      const std::string what = "EGL device " + std::to_string(i) + (software ? " (software)" : "");
      Display d = initialise(api, EGL_PLATFORM_DEVICE_EXT, devices[i], what.c_str(), tried);
      if (d.display != EGL_NO_DISPLAY) return d;
    }
    if (devices.empty()) tried = "no EGL devices";
    if (skipped > 0)
      tried += std::string(tried.empty() ? "" : "; ") + std::to_string(skipped) + " of " +
               std::to_string(devices.size()) + " EGL devices are " + (hardware ? "software" : "hardware");
  }
  if (!hardware && has_extension(client, "EGL_MESA_platform_surfaceless")) {
    Display d = initialise(api, EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, "surfaceless platform", tried);
    if (d.display != EGL_NO_DISPLAY) return d;
  }
  Display none;
  none.error = std::string(hardware ? "no hardware EGL device could be used" : "no software EGL display") + " (" +
               (tried.empty() ? "neither the device nor the surfaceless platform is offered" : tried) + ")" +
               (hardware ? kGpuHint : kVendorHint);
  return none;
}

std::mutex& egl_global_mutex() {
  static std::mutex m;
  return m;
}

const Display& display_of(const EglApi& api, bool hardware) {  // under egl_global_mutex()
  static std::map<bool, Display> displays;
  auto found = displays.find(hardware);
  if (found == displays.end()) found = displays.emplace(hardware, find_display(api, hardware)).first;
  return found->second;
}

DriverProcess& egl_driver_process() {
  static DriverProcess process;
  return process;
}

class EglContext final : public GlContext {
 public:
  EglContext(int width, int height, bool hardware)
      : api_(egl_api()),
        width_(width),
        height_(height),
        pixels_(std::size_t(width) * height * 4),
        read_(pixels_.size()) {
    const std::string backend = hardware ? "egl-gpu" : "egl";
    if (!api_.error.empty()) throw BackendUnavailable(api_.error);
    {
      std::lock_guard<std::mutex> lock(egl_global_mutex());
      if (!egl_driver_process().usable_here())
        throw std::runtime_error(std::string("could not create an EGL context: ") + kForkHint);
      default_rasteriser_threads();
      const Display& d = display_of(api_, hardware);
      if (d.display == EGL_NO_DISPLAY) throw BackendUnavailable("could not create an EGL context: " + d.error);
      egl_driver_process().note_first_context();
      display_ = d.display;
      const EGLint config_attributes[] = {EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_ALPHA_SIZE, 8,
                                          EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                          EGL_NONE};
      EGLConfig config = nullptr;
      EGLint configs = 0;
      if (!api_.ChooseConfig(display_, config_attributes, &config, 1, &configs) || configs < 1)
        throw BackendUnavailable("could not create an EGL context: no RGBA8 desktop-OpenGL config (" +
                                 egl_error_name(api_.GetError()) + ")" + kVendorHint);
      // The renderer draws with the fixed-function pipeline: a compatibility profile.
      const EGLint context_attributes[] = {EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                           EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT, EGL_NONE};
      if (!api_.BindAPI(EGL_OPENGL_API))
        throw BackendUnavailable("could not create an EGL context: this EGL has no desktop OpenGL" + std::string(kVendorHint));
      context_ = api_.CreateContext(display_, config, EGL_NO_CONTEXT, context_attributes);
      if (context_ == EGL_NO_CONTEXT)
        throw BackendUnavailable("could not create an EGL OpenGL compatibility context (" +
                                 egl_error_name(api_.GetError()) + ")" + kVendorHint);
    }
    try {
      make_current_unbound();
      load_gl([this](const char* name) { return reinterpret_cast<void*>(api_.GetProcAddress(name)); }, backend);
      const GlFunctions& gl = this->gl();
      gl.GenFramebuffers(1, &framebuffer_);
      gl.BindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
      gl.GenRenderbuffers(1, &renderbuffer_);
      gl.BindRenderbuffer(GL_RENDERBUFFER, renderbuffer_);
      gl.RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width_, height_);
      gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, renderbuffer_);
      const GLenum status = gl.CheckFramebufferStatus(GL_FRAMEBUFFER);
      if (status != GL_FRAMEBUFFER_COMPLETE)
        throw std::runtime_error("the " + backend + " framebuffer of " + std::to_string(width_) + " x " +
                                 std::to_string(height_) + " px is incomplete (status 0x" + std::to_string(status) +
                                 "; " + info().renderer + ")");
      gl.PixelStorei(GL_PACK_ALIGNMENT, 4);  // rows of 4 * width bytes, as finish_frame() promises
      release();
    } catch (...) {
      destroy();
      throw;
    }
  }

  ~EglContext() override { destroy(); }

  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  void make_current() override { make_current_unbound(); }

  const std::uint8_t* finish_frame() override {
    gl().ReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, read_.data());
    const std::size_t row = std::size_t(width_) * 4;
    for (int k = 0; k < height_; ++k)
      std::memcpy(pixels_.data() + row * std::size_t(k), read_.data() + row * std::size_t(height_ - 1 - k), row);
    return pixels_.data();
  }

  bool flips_rows() const override { return true; }

  void release() override {
    // The bound API is per thread, and releasing acts on the thread's API's context.
    api_.BindAPI(EGL_OPENGL_API);
    api_.MakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  }

  bool usable_in_this_process() const override { return egl_driver_process().usable_here(); }
  int width() const override { return width_; }
  int height() const override { return height_; }

 private:
  void make_current_unbound() {
    api_.BindAPI(EGL_OPENGL_API);
    if (!api_.MakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
      throw std::runtime_error("eglMakeCurrent failed (" + egl_error_name(api_.GetError()) + ")");
  }

  void destroy() {
    // In a forked child, tearing the context down would wait for the parent's threads: leak it.
    if (context_ == EGL_NO_CONTEXT || !usable_in_this_process()) return;
    std::lock_guard<std::mutex> lock(egl_global_mutex());
    if (framebuffer_ != 0 || renderbuffer_ != 0) {
      api_.BindAPI(EGL_OPENGL_API);
      if (api_.MakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
        if (framebuffer_ != 0) gl().DeleteFramebuffers(1, &framebuffer_);
        if (renderbuffer_ != 0) gl().DeleteRenderbuffers(1, &renderbuffer_);
      }
    }
    release();
    api_.DestroyContext(display_, context_);
    context_ = EGL_NO_CONTEXT;
  }

  const EglApi& api_;
  int width_;
  int height_;
  std::vector<std::uint8_t> pixels_;  // finish_frame()'s rows
  std::vector<std::uint8_t> read_;    // glReadPixels' rows (reversed)
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  GLuint framebuffer_ = 0;
  GLuint renderbuffer_ = 0;
};

}  // namespace

std::unique_ptr<GlContext> create_egl_context(int width, int height, bool hardware) {
  return std::make_unique<EglContext>(width, height, hardware);
}

}  // namespace snaphover::gl_detail
