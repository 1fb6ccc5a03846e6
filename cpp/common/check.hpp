// Validation helpers shared by the core. Every check throws std::invalid_argument, which
// pybind11 turns into Python's ValueError; the message names the offending field and value.
#pragma once

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace snaphover {

template <typename... Parts>
[[noreturn]] void fail(const Parts&... parts) {
  std::ostringstream message;
  (message << ... << parts);
  throw std::invalid_argument(message.str());
}

inline void require_finite(double value, const char* name) {
  if (!std::isfinite(value)) fail(name, " must be finite, got ", value);
}

inline void require_positive(double value, const char* name) {
  if (!std::isfinite(value) || value <= 0.0) fail(name, " must be positive and finite, got ", value);
}

inline void require_non_negative(double value, const char* name) {
  if (!std::isfinite(value) || value < 0.0) fail(name, " must be non-negative and finite, got ", value);
}

// A 3-vector (anything with x(), y(), z() and allFinite(), e.g. Eigen::Vector3d) of finite values.
template <typename Vector3>
void require_finite3(const Vector3& v, const char* name) {
  if (!v.allFinite()) fail(name, " must be finite, got (", v.x(), ", ", v.y(), ", ", v.z(), ")");
}

}  // namespace snaphover
