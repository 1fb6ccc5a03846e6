#include "env/vibration.hpp"

#include <cmath>

#include "common/check.hpp"

namespace snaphover {
namespace {
constexpr double kPi = 3.14159265358979323846;
}

void VibrationParams::validate() const {
  require_non_negative(horizontal_accel, "VibrationParams.horizontal_accel");
  require_non_negative(vertical_accel, "VibrationParams.vertical_accel");
  require_non_negative(frequency_hz, "VibrationParams.frequency_hz");
  require_finite(horizontal_phase, "VibrationParams.horizontal_phase");
  require_finite(vertical_phase, "VibrationParams.vertical_phase");
}

Vibration::Vibration(const VibrationParams& params, double rotor_speed) : params_(params) {
  params_.validate();
  if (params_.frequency_hz > 0.0) {
    frequency_hz_ = params_.frequency_hz;
  } else {
    require_positive(rotor_speed, "rotor_speed");
    frequency_hz_ = rotor_speed / (2.0 * kPi);
  }
  omega_ = 2.0 * kPi * frequency_hz_;
}

Eigen::Vector3d Vibration::amplitude() const {
  const double w2 = omega_ * omega_;
  return Eigen::Vector3d(params_.horizontal_accel, params_.horizontal_accel, params_.vertical_accel) / w2;
}

Eigen::Vector3d Vibration::acceleration_body(double t) const {
  const double h = omega_ * t + params_.horizontal_phase;
  const double v = omega_ * t + params_.vertical_phase;
  return Eigen::Vector3d(params_.horizontal_accel * std::cos(h), -params_.horizontal_accel * std::sin(h),
                         params_.vertical_accel * std::cos(v));
}

Eigen::Vector3d Vibration::offset_body(double t) const {
  return -acceleration_body(t) / (omega_ * omega_);
}

Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> Vibration::offset_body(const Eigen::VectorXd& t) const {
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> out(t.size(), 3);
  for (Eigen::Index i = 0; i < t.size(); ++i) out.row(i) = offset_body(t[i]).transpose();
  return out;
}

Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> Vibration::acceleration_body(const Eigen::VectorXd& t) const {
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> out(t.size(), 3);
  for (Eigen::Index i = 0; i < t.size(); ++i) out.row(i) = acceleration_body(t[i]).transpose();
  return out;
}

}  // namespace snaphover
