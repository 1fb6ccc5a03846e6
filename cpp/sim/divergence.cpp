#include "sim/divergence.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace snaphover {

namespace {
std::string format_time(double t) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.3f", t);
  return buffer;
}
constexpr double kDegrees = 57.29577951308232;
}  // namespace

std::string divergence(const ContinuousState& y, bool finite, const ClosedLoopConfig& c, double t_end) {
  if (!finite) return "non-finite state at t = " + format_time(t_end) + " s";
  const bool grounded = -y[kZ] < c.min_height;
  const bool tilted = std::abs(y[kPhi]) > c.max_attitude || std::abs(y[kTheta]) > c.max_attitude;
  const double dx = y[kX] - c.initial_position_ne[0], dy = y[kY] - c.initial_position_ne[1];
  const bool away = dx * dx + dy * dy > c.max_distance * c.max_distance;
  if (!(grounded || tilted || away)) return {};  // the common case: no message to build
  std::ostringstream why;
  if (grounded) {
    why << "ground contact at t = " << format_time(t_end) << " s (height " << -y[kZ] << " m)";
  } else if (tilted) {
    why << "attitude limit exceeded at t = " << format_time(t_end) << " s (roll " << y[kPhi] * kDegrees
        << " deg, pitch " << y[kTheta] * kDegrees << " deg, limit " << c.max_attitude * kDegrees << " deg)";
  } else {
    why << "fly-away at t = " << format_time(t_end) << " s (more than " << c.max_distance << " m from the start)";
  }
  return why.str();
}

}  // namespace snaphover
