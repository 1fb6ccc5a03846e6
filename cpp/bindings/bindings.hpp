// One binding function per concern, each in its own bind_<concern>.cpp. Bindings translate
// types only; no physics or algorithm lives in this folder.
#pragma once

#include <pybind11/pybind11.h>

namespace snaphover::bindings {
void bind_model(pybind11::module_& m);
void bind_env(pybind11::module_& m);
void bind_render(pybind11::module_& m);
void bind_vision(pybind11::module_& m);
void bind_control(pybind11::module_& m);
void bind_sim(pybind11::module_& m);
}  // namespace snaphover::bindings
