#include "common/version.hpp"

namespace snaphover {
// SNAPHOVER_VERSION comes from pyproject.toml (CMakeLists.txt).
const char* version() { return SNAPHOVER_VERSION; }
}  // namespace snaphover
