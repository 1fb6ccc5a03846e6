// The downward-looking pinhole camera: intrinsics, mounting on the body, and the exact projection
// that the renderer rasterises (docs/model.md § Frames and signs, § Camera and renderer).
//
// Camera frame = body axes rotated by the mounting rotation: optical axis +z (down for the
// default mounting), image up = camera +x (body forward), image right = camera +y (body right).
// A point with camera coordinates (X, Y, Z), Z > 0, lands at the continuous image position
//     col = cx + f Y / Z ,   row = cy - f X / Z ,
// with cx = W/2, cy = H/2, f = (W/2) / tan(fov/2) (fov is horizontal). Pixel (r, c) covers
// [c, c+1) x [r, r+1) and has its centre at (c + 0.5, r + 0.5).
#pragma once

#include <Eigen/Core>

namespace snaphover {

// Camera centre and orientation in the world for one body pose.
struct CameraPose {
  Eigen::Vector3d centre_ned = Eigen::Vector3d::Zero();
  Eigen::Matrix3d camera_to_ned = Eigen::Matrix3d::Identity();  // columns: camera axes in NED
};

class Camera {
 public:
  // fov is the horizontal field of view in radians, in [kMinFov, kMaxFov] (1 to 150 deg). mount_offset_body is the
  // camera centre in body axes (m); mount_euler the camera's (roll, pitch, yaw) relative to
  // the body (3-2-1, rad).
  static constexpr int kDefaultWidth = 400;             // px (docs/model.md § Camera and renderer)
  static constexpr int kDefaultHeight = 400;            // px
  static constexpr double kDefaultFov = 1.0471975511965976;  // rad (60 deg, horizontal)
  // The horizontal field of view a camera may have: 1 to 150 deg, in rad. Narrower, the
  // ground texture is magnified to a blur of one texel; wider, the pinhole's edges stretch
  // (tan(fov/2) grows without bound: 179.99 deg renders black).
  static constexpr double kMinFov = 0.017453292519943295;  // rad (1 deg)
  static constexpr double kMaxFov = 2.6179938779914944;    // rad (150 deg)
  // Throws unless kMinFov <= fov <= kMaxFov (rad); `name` names the setting in the message.
  static void validate_fov(double fov, const char* name);

  Camera(int width = kDefaultWidth, int height = kDefaultHeight, double fov = kDefaultFov,
         const Eigen::Vector3d& mount_offset_body = Eigen::Vector3d::Zero(),
         const Eigen::Vector3d& mount_euler = Eigen::Vector3d::Zero());

  int width() const { return width_; }
  int height() const { return height_; }
  double fov() const { return fov_; }
  double focal_px() const { return focal_px_; }
  double cx() const { return 0.5 * width_; }
  double cy() const { return 0.5 * height_; }
  const Eigen::Vector3d& mount_offset_body() const { return mount_offset_body_; }
  const Eigen::Vector3d& mount_euler() const { return mount_euler_; }

  // Where the camera is for a body pose; throws std::invalid_argument on non-finite input.
  CameraPose pose(const Eigen::Vector3d& position_ned, const Eigen::Vector3d& euler) const;

  // Continuous (col, row) of a world point; NaN for points on or behind the camera plane.
  Eigen::Vector2d project(const Eigen::Vector3d& point_ned, const CameraPose& pose) const;

  // Row i of the result is (col, row) of row i of points_ned (N x 3).
  Eigen::Matrix<double, Eigen::Dynamic, 2> project(
      const Eigen::Matrix<double, Eigen::Dynamic, 3>& points_ned,
      const Eigen::Vector3d& position_ned, const Eigen::Vector3d& euler) const;

 private:
  int width_;
  int height_;
  double fov_;
  double focal_px_;
  Eigen::Vector3d mount_offset_body_;
  Eigen::Vector3d mount_euler_;
  Eigen::Matrix3d camera_to_body_;
};

}  // namespace snaphover
