// Backend names and their resolution (SNAPHOVER_GL, auto). Compiled in every build, with or
// without OpenGL.
#include "render/backend.hpp"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

#include "render/rasteriser.hpp"

namespace snaphover {

std::vector<std::string> gl_backend_choices() { return {"auto", "cpu", "osmesa", "egl", "egl-gpu"}; }

std::vector<std::string> gl_backends_built() {
  std::vector<std::string> built = {"cpu"};
  for (const std::string& name : render_detail::gl_backends_compiled()) built.push_back(name);
  return built;
}

std::string resolve_gl_backend(const std::string& requested) {
  std::string name = requested;
  std::string source = "backend";
  if (name.empty()) {
    const char* variable = std::getenv(kRenderBackendVariable);
    if (variable != nullptr && *variable != '\0') {
      name = variable;
      source = kRenderBackendVariable;
    } else {
      name = kDefaultRenderBackend;
    }
  }
  const std::vector<std::string> choices = gl_backend_choices();
  if (std::find(choices.begin(), choices.end(), name) == choices.end()) {
    std::string list;
    for (const std::string& c : choices) list += (list.empty() ? "'" : ", '") + c + "'";
    throw std::invalid_argument(source + " must be one of " + list + ", got '" + name + "'");
  }
  return name;
}

RenderInfo gl_info(const std::string& backend) {
  const std::string name = resolve_gl_backend(backend);
  if (name == "cpu") return render_detail::make_cpu_rasteriser(Camera(16, 16), Ground(Texture{1, 1, 1, {0}}), 1)->info();
  if (name != "auto") return render_detail::gl_context_info(name);
  try {
    return render_detail::gl_context_info("egl-gpu");
  } catch (const render_detail::BackendUnavailable&) {
    return gl_info("cpu");
  }
}

#ifndef SNAPHOVER_HAVE_GL
namespace render_detail {

namespace {
[[noreturn]] void no_gl(const std::string& backend) {
  throw BackendUnavailable("the " + backend +
                           " backend is not in this build: it was configured without OpenGL (none found, or "
                           "SNAPHOVER_EGL and SNAPHOVER_OSMESA off; Debian: libegl-dev for egl and egl-gpu, "
                           "libosmesa6-dev for osmesa); rebuild with them, or use the cpu backend");
}
}  // namespace

std::unique_ptr<GroundRasteriser> make_gl_rasteriser(const Camera&, const Ground&, const std::string& backend) {
  no_gl(backend);
}
std::vector<std::string> gl_backends_compiled() { return {}; }
RenderInfo gl_context_info(const std::string& backend) { no_gl(backend); }

}  // namespace render_detail
#endif

}  // namespace snaphover
