// Loom and scale change from a flow field (paper eq 9, 10;
// docs/model.md § Loom and the height filter), and its mean flow.
#include "vision/loom.hpp"

#include <cmath>
#include <limits>

namespace snaphover {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

double scale_change(const FlowField& field) {
  // Eq 9 over mirror pairs: grid point (r, c) on the right with (r, cols - 1 - c) on the left,
  // both valid. Pairs share their row, so a rotation (u = -theta y) cancels exactly even when
  // invalid patches make the valid set asymmetric; with every point valid this is eq 9 itself.
  double ur = 0, ul = 0, xr = 0, xl = 0;
  int n = 0;
  for (int r = 0; r < field.grid_rows; ++r)
    for (int c = 0; c < field.grid_cols / 2; ++c) {
      const std::size_t left = static_cast<std::size_t>(r) * field.grid_cols + c;
      const std::size_t right = static_cast<std::size_t>(r) * field.grid_cols + (field.grid_cols - 1 - c);
      if (!field.valid[left] || !field.valid[right]) continue;
      if (!(field.x[right] > field.centre_x && field.x[left] < field.centre_x)) continue;
      ur += field.u[right];
      xr += field.x[right];
      ul += field.u[left];
      xl += field.x[left];
      ++n;
    }
  if (n == 0) return kNaN;
  return (ur - ul) / (xr - xl);  // (mean u_R - mean u_L) / (2 d)
}

double loom(const FlowField& field) { return -scale_change(field); }

Eigen::Vector2d mean_flow(const FlowField& field) {
  double su = 0.0, sv = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < field.u.size(); ++i) {
    if (!field.valid[i]) continue;
    su += field.u[i];
    sv += field.v[i];
    ++n;
  }
  if (n == 0) return Eigen::Vector2d::Constant(kNaN);
  return {su / n, sv / n};
}

}  // namespace snaphover
