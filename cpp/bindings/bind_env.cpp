#include "bindings/bindings.hpp"

namespace snaphover::bindings {
void bind_env(pybind11::module_& /*m*/) {}
}  // namespace snaphover::bindings
