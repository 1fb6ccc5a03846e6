#include "vision/geometry.hpp"

#include <cmath>

namespace snaphover {

double height_ratio(double s) { return 1.0 / (1.0 + s); }

Eigen::Vector2d attitude_shift_px(const Eigen::Vector3d& euler, const Eigen::Vector3d& euler_ref,
                                  double focal_px) {
  const double dpsi = euler[2] - euler_ref[2];
  const double c = std::cos(dpsi), s = std::sin(dpsi);
  const Eigen::Vector2d now = focal_px * Eigen::Vector2d(euler[0], euler[1]);
  const Eigen::Vector2d then = focal_px * Eigen::Vector2d(euler_ref[0], euler_ref[1]);
  return now - Eigen::Vector2d(c * then[0] + s * then[1], -s * then[0] + c * then[1]);
}

Eigen::Vector2d image_to_body(const Eigen::Vector2d& px, double focal_px, double height) {
  return {px[1] * height / focal_px, -px[0] * height / focal_px};
}

Eigen::Vector2d image_to_ned(const Eigen::Vector2d& px, double focal_px, double height, double yaw) {
  const Eigen::Vector2d b = image_to_body(px, focal_px, height);
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {c * b[0] - s * b[1], s * b[0] + c * b[1]};
}

DisplacementArray image_to_body(const DisplacementArray& px, double focal_px, double height) {
  DisplacementArray out(px.rows(), 2);
  for (Eigen::Index i = 0; i < px.rows(); ++i)
    out.row(i) = image_to_body(Eigen::Vector2d(px.row(i).transpose()), focal_px, height).transpose();
  return out;
}

DisplacementArray image_to_ned(const DisplacementArray& px, double focal_px, double height, double yaw) {
  DisplacementArray out(px.rows(), 2);
  for (Eigen::Index i = 0; i < px.rows(); ++i)
    out.row(i) = image_to_ned(Eigen::Vector2d(px.row(i).transpose()), focal_px, height, yaw).transpose();
  return out;
}

}  // namespace snaphover
