// Rotor vibration of the camera (docs/model.md § Rotor vibration): sinusoidal accelerations of 2 g
// horizontal and 3 g vertical at the rotor frequency (once per revolution), applied only to the
// pose the camera is rendered from, never to the dynamics.
//
// Model: a once-per-rev rotating imbalance. The horizontal acceleration is a vector of constant
// magnitude A_h turning with the rotor (counter-clockwise seen from above, i.e. negative about
// body z down: docs/model.md § Frames and signs): body x and y sinusoids of amplitude A_h in
// quadrature,
//   a_x = A_h cos(w t + phi_h),  a_y = -A_h sin(w t + phi_h),  a_z = A_v cos(w t + phi_v),
// w = 2 pi f. The displacement is the periodic solution, offset = -a / w^2, with amplitude
// A / (2 pi f)^2 on each axis (2 g at 48 Hz: 0.21 mm; 3 g: 0.32 mm).
#pragma once

#include <Eigen/Core>

#include "common/constants.hpp"

namespace snaphover {

struct VibrationParams {
  double horizontal_accel = 2.0 * kStandardGravity;  // amplitude on body x and on body y, m/s^2
  double vertical_accel = 3.0 * kStandardGravity;  // amplitude on body z, m/s^2
  double frequency_hz = 0.0;             // > 0: this frequency; 0: rotor speed / (2 pi)
  double horizontal_phase = 0.0;         // rad
  double vertical_phase = 0.0;           // rad

  void validate() const;  // throws std::invalid_argument naming the field

  /// f(name, member) for every field, in order: the one list of them (bindings, Python).
  template <typename F>
  static void for_each_field(F&& f) {
    f("horizontal_accel", &VibrationParams::horizontal_accel);
    f("vertical_accel", &VibrationParams::vertical_accel);
    f("frequency_hz", &VibrationParams::frequency_hz);
    f("horizontal_phase", &VibrationParams::horizontal_phase);
    f("vertical_phase", &VibrationParams::vertical_phase);
  }
};

class Vibration {
 public:
  // rotor_speed (rad/s) sets the frequency when params.frequency_hz == 0: the vehicle's trimmed
  // rotor speed (the closed loop passes its trim's; there is no default, so that no second
  // copy of the trim exists).
  Vibration(const VibrationParams& params, double rotor_speed);

  double frequency_hz() const { return frequency_hz_; }
  // Displacement amplitudes (x, y, z), m: A / (2 pi f)^2.
  Eigen::Vector3d amplitude() const;
  // Camera position offset in body axes at time t (s), m.
  Eigen::Vector3d offset_body(double t) const;
  // At every time of t: one row each.
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> offset_body(const Eigen::VectorXd& t) const;
  // Its second time derivative, m/s^2.
  Eigen::Vector3d acceleration_body(double t) const;
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> acceleration_body(const Eigen::VectorXd& t) const;
  const VibrationParams& params() const { return params_; }

 private:
  VibrationParams params_;
  double frequency_hz_;
  double omega_;
};

}  // namespace snaphover
