// The inertial sensors of the closed loop: attitude, gyro and accelerometer readings sampled
// at the dynamics rate from the true state, with a constant bias and white noise.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "common/random.hpp"

namespace snaphover {

// Inertial sensors: truth plus white noise (std per sample) and a constant bias. Noise is
// drawn only when a std is positive, from its own seeded stream.
struct ImuParams {
  double attitude_noise = 0.0;                                 // rad
  double gyro_noise = 0.0;                                     // rad/s
  double accel_noise = 0.0;                                    // m/s^2
  Eigen::Vector3d attitude_bias = Eigen::Vector3d::Zero();     // rad
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();         // rad/s
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();        // m/s^2
  std::uint64_t seed = 0;
  void validate() const;
};

// One IMU sample (body axes; attitude as 3-2-1 Euler angles).
struct ImuSample {
  Eigen::Vector3d euler = Eigen::Vector3d::Zero();  // rad
  Eigen::Vector3d rates = Eigen::Vector3d::Zero();  // rad/s
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();  // specific force, m/s^2
};

class ImuModel {
 public:
  explicit ImuModel(const ImuParams& params);
  // The reading of the true attitude, body rates and specific force: truth plus bias plus
  // noise. Draws three normals per noisy sensor per call, in the order attitude, gyro, accel.
  ImuSample sample(const Eigen::Vector3d& euler, const Eigen::Vector3d& rates,
                   const Eigen::Vector3d& specific_force);

 private:
  ImuParams params_;
  Rng rng_;
};

}  // namespace snaphover
