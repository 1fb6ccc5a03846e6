#pragma once

namespace snaphover {
const char* version();
}  // namespace snaphover
