#include "bindings/bindings.hpp"
#include "common/version.hpp"

PYBIND11_MODULE(_core, m) {
  m.doc() = "snaphover C++ core: helicopter dynamics, turbulence, the camera and its renderers (CPU, EGL, OSMesa), I2A vision, control, the closed loop";
  m.attr("__version__") = snaphover::version();
  // Order matters where one concern's types appear in another's signatures.
  snaphover::bindings::bind_model(m);
  snaphover::bindings::bind_env(m);
  snaphover::bindings::bind_render(m);
  snaphover::bindings::bind_vision(m);
  snaphover::bindings::bind_control(m);
  snaphover::bindings::bind_sim(m);
  snaphover::bindings::bind_stages(m);
}
