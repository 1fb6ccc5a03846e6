// The render backends: their names, how a request is resolved, and what a backend reports
// about itself. Nothing here needs OpenGL: the CPU backend is always built, the GL ones
// (gl_context.hpp) only where CMake found their headers.
//   cpu      the ground sampled on the CPU (cpu_ground.hpp): always built, no GL.
//   osmesa   Mesa's off-screen renderer (llvmpipe draws straight into our buffer).
//   egl      EGL with a framebuffer object, no window: llvmpipe through the device platform's
//            software device or the surfaceless platform.
//   egl-gpu  EGL on the first hardware device (a GPU with its EGL vendor library).
//   auto     egl-gpu where there is a hardware EGL device, else cpu.
#pragma once

#include <string>
#include <vector>

namespace snaphover {

// What a renderer reports about itself: the backend name and, for GL, the GL strings.
struct RenderInfo {
  std::string backend;   // "cpu" | "osmesa" | "egl" | "egl-gpu"
  std::string vendor;    // GL_VENDOR ("snaphover" for cpu)
  std::string renderer;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"; cpu: "cpu (avx2, 1 thread)"
  std::string version;   // GL_VERSION; cpu: the sampler's description
};
using GlInfo = RenderInfo;  // the name the GL backends' callers know

// The environment variable that chooses the backend when none is given.
constexpr const char* kRenderBackendVariable = "SNAPHOVER_GL";
constexpr const char* kGlBackendVariable = kRenderBackendVariable;
// The backend when neither the caller nor SNAPHOVER_GL chooses one.
constexpr const char* kDefaultRenderBackend = "auto";

// Every name a renderer accepts: auto, cpu, osmesa, egl, egl-gpu.
std::vector<std::string> gl_backend_choices();
// The backends compiled into this build: "cpu" always, then "osmesa", "egl" where found
// (egl-gpu comes with egl).
std::vector<std::string> gl_backends_built();
// The backend a request names: "" = $SNAPHOVER_GL, else kDefaultRenderBackend. Throws
// std::invalid_argument for a name that is not a choice (saying where it came from).
std::string resolve_gl_backend(const std::string& requested);

// The backend, vendor, renderer and version a renderer of that request gets (for GL one
// 16 x 16 context, made and destroyed).
RenderInfo gl_info(const std::string& backend = "");

}  // namespace snaphover
