#include "common/version.hpp"

namespace snaphover {
const char* version() { return "0.1.0"; }
}  // namespace snaphover
