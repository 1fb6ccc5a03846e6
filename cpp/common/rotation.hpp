// Body-to-NED rotation of 3-2-1 (yaw, pitch, roll) Euler angles, the convention of the whole
// core: v_ned = body_to_ned(euler) * v_body.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace snaphover {

inline Eigen::Matrix3d body_to_ned(const Eigen::Vector3d& euler) {
  const double cphi = std::cos(euler[0]), sphi = std::sin(euler[0]);
  const double cth = std::cos(euler[1]), sth = std::sin(euler[1]);
  const double cpsi = std::cos(euler[2]), spsi = std::sin(euler[2]);
  Eigen::Matrix3d R;
  R << cth * cpsi, sphi * sth * cpsi - cphi * spsi, cphi * sth * cpsi + sphi * spsi,
      cth * spsi, sphi * sth * spsi + cphi * cpsi, cphi * sth * spsi - sphi * cpsi,
      -sth, sphi * cth, cphi * cth;
  return R;
}

}  // namespace snaphover
