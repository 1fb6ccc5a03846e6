// One binding function per concern, each in its own bind_<concern>.cpp. Bindings translate
// types only; no physics or algorithm lives in this folder.
#pragma once

#include <pybind11/pybind11.h>

#include <string>

#include "render/ground.hpp"

namespace snaphover::bindings {
void bind_model(pybind11::module_& m);
void bind_env(pybind11::module_& m);
void bind_render(pybind11::module_& m);
void bind_vision(pybind11::module_& m);
void bind_control(pybind11::module_& m);
void bind_sim(pybind11::module_& m);
void bind_stages(pybind11::module_& m);  // the submodule _core.stages

// The one NumPy -> Texture converter (Ground.from_image, Ground.from_tiles, the closed loop's
// texture): a uint8 (H, W), (H, W, 1) or (H, W, 3) array; anything else raises ValueError
// naming `name`.
Texture texture_from_array(const pybind11::handle& object, const char* name);

// A renamed public name keeps working for one release: this warns (DeprecationWarning, at the
// caller's line) that `old_name` is now `new_name`.
inline void warn_renamed(const char* old_name, const char* new_name) {
  const std::string message = std::string(old_name) + " is deprecated: use " + new_name;
  if (PyErr_WarnEx(PyExc_DeprecationWarning, message.c_str(), 1) != 0) throw pybind11::error_already_set();
}
}  // namespace snaphover::bindings
