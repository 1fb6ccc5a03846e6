#include "render/camera.hpp"

#include <cmath>
#include <limits>

#include "common/check.hpp"
#include "common/rotation.hpp"

namespace snaphover {

namespace {
constexpr int kMaxImageSide = 16384;  // llvmpipe's largest framebuffer
}  // namespace

void Camera::validate_fov(double fov, const char* name) {
  if (!(fov >= kMinFov && fov <= kMaxFov))
    fail(name, " must be in [", kMinFov, ", ", kMaxFov, "] rad (1 to 150 deg, the horizontal field of view), got ",
         fov, " rad (", fov * 180.0 / M_PI, " deg)");
}

Camera::Camera(int width, int height, double fov, const Eigen::Vector3d& mount_offset_body,
               const Eigen::Vector3d& mount_euler)
    : width_(width), height_(height), fov_(fov), mount_offset_body_(mount_offset_body),
      mount_euler_(mount_euler) {
  if (width <= 0 || width > kMaxImageSide) fail("width must be in 1..", kMaxImageSide, ", got ", width);
  if (height <= 0 || height > kMaxImageSide) fail("height must be in 1..", kMaxImageSide, ", got ", height);
  validate_fov(fov, "fov");
  require_finite3(mount_offset_body, "mount_offset");
  require_finite3(mount_euler, "mount_euler");
  focal_px_ = 0.5 * width_ / std::tan(0.5 * fov_);
  camera_to_body_ = body_to_ned(mount_euler_);
}

CameraPose Camera::pose(const Eigen::Vector3d& position_ned, const Eigen::Vector3d& euler) const {
  require_finite3(position_ned, "position");
  require_finite3(euler, "euler");
  const Eigen::Matrix3d body = body_to_ned(euler);
  CameraPose pose;
  pose.centre_ned = position_ned + body * mount_offset_body_;
  pose.camera_to_ned = body * camera_to_body_;
  return pose;
}

Eigen::Vector2d Camera::project(const Eigen::Vector3d& point_ned, const CameraPose& pose) const {
  const Eigen::Vector3d p = pose.camera_to_ned.transpose() * (point_ned - pose.centre_ned);
  if (!(p.z() > 0.0)) return Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  return {cx() + focal_px_ * p.y() / p.z(), cy() - focal_px_ * p.x() / p.z()};
}

Eigen::Matrix<double, Eigen::Dynamic, 2> Camera::project(
    const Eigen::Matrix<double, Eigen::Dynamic, 3>& points_ned, const Eigen::Vector3d& position_ned,
    const Eigen::Vector3d& euler) const {
  const CameraPose camera_pose = pose(position_ned, euler);
  Eigen::Matrix<double, Eigen::Dynamic, 2> out(points_ned.rows(), 2);
  for (Eigen::Index i = 0; i < points_ned.rows(); ++i)
    out.row(i) = project(Eigen::Vector3d(points_ned.row(i).transpose()), camera_pose).transpose();
  return out;
}

}  // namespace snaphover
