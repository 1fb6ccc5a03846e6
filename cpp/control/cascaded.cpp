#include "control/cascaded.hpp"

#include <cmath>

#include "common/check.hpp"

namespace snaphover {

namespace {
PidGains make_gains(double kp, double ki, double kd, double tau_d, double integral_limit,
                    double output_limit) {
  PidGains g;
  g.kp = kp;
  g.ki = ki;
  g.kd = kd;
  g.tau_d = tau_d;
  g.integral_limit = integral_limit;
  g.output_limit = output_limit;
  return g;
}
}  // namespace

double wrap_angle(double angle) {
  constexpr double two_pi = 2.0 * M_PI;
  double wrapped = std::fmod(angle + M_PI, two_pi);
  if (wrapped < 0.0) wrapped += two_pi;
  return wrapped - M_PI;
}

void ControllerTrim::validate() const {
  require_finite(roll, "ControllerConfig.trim.roll");
  require_finite(pitch, "ControllerConfig.trim.pitch");
  require_finite(d_lon, "ControllerConfig.trim.d_lon");
  require_finite(d_lat, "ControllerConfig.trim.d_lat");
  require_positive(rotor_speed, "ControllerConfig.trim.rotor_speed");
  require_non_negative(tail_thrust, "ControllerConfig.trim.tail_thrust");
}

// Package defaults. The attitude and position gains are the ITAE-tuned values written by
// scripts/tune_gains.py to python/snaphover/data/controller_gains.json (a test keeps the two
// equal); the height and yaw gains likewise.
ControllerConfig::ControllerConfig()
    : roll(make_gains(0.17220528131666848, 0.08574356259561, 0.006126481040185626, 0.0, 0.05, 0.2)),
      pitch(make_gains(0.17802523815707672, 0.3273835622595521, 0.013745006752974437, 0.0, 0.05, 0.2)),
      x(make_gains(1.2374306389828829, 0.010000000000000004, 0.4187328174043015, 0.0, 0.05, 0.35)),
      y(make_gains(3.022865782405307, 0.010193721613824105, 0.7800546295389901, 0.0, 0.05, 0.35)),
      height(make_gains(60.0, 10.0, 30.0, 0.0, 20.0, 80.0)),
      yaw(make_gains(0.01, 0.002, 0.002, 0.0, 0.02, 0.06)) {}

void ControllerConfig::validate() const {
  roll.validate("ControllerConfig.roll");
  pitch.validate("ControllerConfig.pitch");
  x.validate("ControllerConfig.x");
  y.validate("ControllerConfig.y");
  height.validate("ControllerConfig.height");
  yaw.validate("ControllerConfig.yaw");
  trim.validate();
}

CascadedController::CascadedController(const ControllerConfig& config)
    : config_(config),
      roll_((config.validate(), config.roll)),
      pitch_(config.pitch),
      x_(config.x),
      y_(config.y),
      height_(config.height),
      yaw_(config.yaw) {
  command_ = {config_.trim.roll, config_.trim.pitch};
}

void CascadedController::reset() {
  roll_.reset();
  pitch_.reset();
  x_.reset();
  y_.reset();
  height_.reset();
  yaw_.reset();
  command_ = {config_.trim.roll, config_.trim.pitch};
}

void CascadedController::set_position_feedback(bool on) {
  if (on && !position_feedback_) {
    // Keep the velocity filter state, restart the integral from zero.
    x_.reset_integral();
    y_.reset_integral();
  }
  position_feedback_ = on;
}

AttitudeCommand CascadedController::update_outer(const Eigen::Vector2d& position_error_ne,
                                                 const Eigen::Vector2d& velocity_ne, double yaw,
                                                 double dt) {
  require_positive(dt, "update_outer: dt");
  require_finite(yaw, "update_outer: yaw");
  for (int i = 0; i < 2; ++i) {
    require_finite(position_error_ne[i], "update_outer: position_error_ne");
    require_finite(velocity_ne[i], "update_outer: velocity_ne");
  }
  // NED (north, east) -> heading axes (forward, right): rotate by -yaw.
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double e_forward = c * position_error_ne[0] + s * position_error_ne[1];
  const double e_right = -s * position_error_ne[0] + c * position_error_ne[1];
  const double v_forward = c * velocity_ne[0] + s * velocity_ne[1];
  const double v_right = -s * velocity_ne[0] + c * velocity_ne[1];
  const double gate = position_feedback_ ? 1.0 : 0.0;
  // The error's rate is -velocity for a fixed reference: velocity feedback as the D term.
  const double forward_accel_cmd = x_.update(gate * e_forward, -v_forward, dt);
  const double right_accel_cmd = y_.update(gate * e_right, -v_right, dt);
  command_.pitch = config_.trim.pitch - forward_accel_cmd;  // nose down to go forward
  command_.roll = config_.trim.roll + right_accel_cmd;
  return command_;
}

Controls CascadedController::update_inner(const Eigen::Vector3d& euler,
                                          const Eigen::Vector3d& rates, double height_error,
                                          double climb_rate, double yaw_error, double dt) {
  require_positive(dt, "update_inner: dt");
  for (int i = 0; i < 3; ++i) {
    require_finite(euler[i], "update_inner: euler");
    require_finite(rates[i], "update_inner: rates");
  }
  require_finite(height_error, "update_inner: height_error");
  require_finite(climb_rate, "update_inner: climb_rate");
  require_finite(yaw_error, "update_inner: yaw_error");
  Controls out;
  out.d_lat = config_.trim.d_lat + roll_.update(command_.roll - euler[0], -rates[0], dt);
  out.d_lon = config_.trim.d_lon + pitch_.update(command_.pitch - euler[1], -rates[1], dt);
  out.rotor_speed = config_.trim.rotor_speed + height_.update(height_error, -climb_rate, dt);
  out.tail_thrust = config_.trim.tail_thrust - yaw_.update(wrap_angle(yaw_error), -rates[2], dt);
  return out;
}

}  // namespace snaphover
