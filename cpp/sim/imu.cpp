#include "sim/imu.hpp"

#include "common/check.hpp"

namespace snaphover {

void ImuParams::validate() const {
  require_non_negative(attitude_noise, "imu.attitude_noise");
  require_non_negative(gyro_noise, "imu.gyro_noise");
  require_non_negative(accel_noise, "imu.accel_noise");
  require_finite3(attitude_bias, "imu.attitude_bias");
  require_finite3(gyro_bias, "imu.gyro_bias");
  require_finite3(accel_bias, "imu.accel_bias");
}

ImuModel::ImuModel(const ImuParams& params) : params_(params), rng_(params.seed, 3) {}

ImuSample ImuModel::sample(const Eigen::Vector3d& euler, const Eigen::Vector3d& rates,
                           const Eigen::Vector3d& specific_force) {
  ImuSample s;
  s.euler = euler + params_.attitude_bias;
  s.rates = rates + params_.gyro_bias;
  s.accel = specific_force + params_.accel_bias;
  if (params_.attitude_noise > 0.0)
    for (int i = 0; i < 3; ++i) s.euler[i] += params_.attitude_noise * rng_.normal();
  if (params_.gyro_noise > 0.0)
    for (int i = 0; i < 3; ++i) s.rates[i] += params_.gyro_noise * rng_.normal();
  if (params_.accel_noise > 0.0)
    for (int i = 0; i < 3; ++i) s.accel[i] += params_.accel_noise * rng_.normal();
  return s;
}

}  // namespace snaphover
