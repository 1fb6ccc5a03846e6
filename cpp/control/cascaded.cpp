#include "control/cascaded.hpp"

#include <cmath>

#include "common/check.hpp"

namespace snaphover {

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
  require_finite(tail_per_rotor_speed, "ControllerConfig.trim.tail_per_rotor_speed");
  require_non_negative(tail_feedforward_tau, "ControllerConfig.trim.tail_feedforward_tau");
  require_non_negative(tail_feedforward_lead, "ControllerConfig.trim.tail_feedforward_lead");
  require_non_negative(tail_feedforward_inertia, "ControllerConfig.trim.tail_feedforward_inertia");
  require_non_negative(measured_rotor_speed, "ControllerConfig.trim.measured_rotor_speed");
  if (tail_feedforward_tau == 0.0 && tail_feedforward_inertia != 0.0)
    fail("ControllerConfig.trim.tail_feedforward_inertia must be 0 when tail_feedforward_tau is 0 (no "
         "modelled rotor acceleration), got ", tail_feedforward_inertia);
  if (tail_feedforward_tau == 0.0 && tail_feedforward_lead != 0.0)
    fail("ControllerConfig.trim.tail_feedforward_lead must be 0 when tail_feedforward_tau is 0 (a pure "
         "derivative), got ", tail_feedforward_lead);
}

ControllerTrim ControllerTrim::from_model(const HelicopterParams& params, const Trim& trim,
                                          const Linearization& lin) {
  ControllerTrim out;
  out.roll = trim.state.euler[0];
  out.pitch = trim.state.euler[1];
  out.d_lon = trim.controls.d_lon;
  out.d_lat = trim.controls.d_lat;
  out.rotor_speed = trim.controls.rotor_speed;
  out.tail_thrust = trim.controls.tail_thrust;
  // The command moves the steady rotor speed with it (in calm hover Omega = Omega_c), so the
  // steady torque change is that of the state and the input together (the input term is zero
  // for the ideal drivetrain, whose fuselage feels Q_mr(Omega) only).
  const double torque_per_speed = lin.A(kR, kOmega) + lin.B(kR, 2);
  const double torque_per_tail = lin.A(kR, kTail);
  if (!(torque_per_tail < 0.0)) fail("ControllerTrim.from_model: the linearisation has no yaw authority (dr'/dY_tr = ",
                                     torque_per_tail, ")");
  out.tail_per_rotor_speed = -torque_per_speed / torque_per_tail;
  out.tail_feedforward_tau = params.rotor_speed_tau;
  out.tail_feedforward_lead = params.tail_rotor_tau;
  out.tail_feedforward_inertia =
      params.drivetrain == Drivetrain::DcMotor ? params.rotor_inertia / params.tail_arm : 0.0;
  out.measured_rotor_speed = trim.state.rotor_speed;
  out.validate();
  return out;
}

const Trim& default_controller_trim() {
  static const Trim trim = trim_hover(HelicopterParams());
  return trim;
}

// Package defaults: the ITAE-tuned gains and the default model's hover trim, written by
// scripts/tune_gains.py (--write-cpp) together with python/snaphover/data/controller_gains.json;
// tests/test_control.py keeps the two equal. The rotor speed is the trim's own command, from
// the model.
ControllerConfig::ControllerConfig()
    // BEGIN TUNED DEFAULTS (scripts/tune_gains.py)
    : roll(PidGains{0.1702262512201109, 0.13859831662488264, 0.0060500789117287615, 0.0, 0.05, 0.2}),
      pitch(PidGains{0.18000827034503186, 0.5064276174272831, 0.014175867893528893, 0.0, 0.05, 0.2}),
      x(PidGains{1.1703560880437016, 0.010297465590928648, 0.3435115301022712, 0.0, 0.05, 0.35}),
      y(PidGains{2.7267455279268287, 0.010000000000000004, 0.7415490301629228, 0.0, 0.05, 0.35}),
      height(PidGains{149.99999999999997, 3.0000000000000004, 50.637640443740764, 0.0, 20.0, 80.0}),
      yaw(PidGains{0.01744464964023708, 0.034133618597828624, 0.004377619354922702, 0.0, 0.02, 0.06}) {
  trim.roll = -0.07259354700352155;
  trim.pitch = 0.0;
  trim.d_lon = 0.0;
  trim.d_lat = 0.0;
  trim.tail_thrust = 0.07115173832239331;
  trim.tail_per_rotor_speed = 0.0004718537249800318;
  trim.tail_feedforward_tau = 0.1;
  trim.tail_feedforward_lead = 0.05;
  trim.tail_feedforward_inertia = 0.00021882352941176471;
  // END TUNED DEFAULTS
  trim.rotor_speed = default_controller_trim().controls.rotor_speed;
}

void ControllerConfig::validate() const {
  roll.validate("ControllerConfig.roll");
  pitch.validate("ControllerConfig.pitch");
  x.validate("ControllerConfig.x");
  y.validate("ControllerConfig.y");
  height.validate("ControllerConfig.height");
  yaw.validate("ControllerConfig.yaw");
  trim.validate();
  gust.validate();
  require_non_negative(rotor_command_lag, "ControllerConfig.rotor_command_lag");
  if (rotor_command_lag > trim.tail_feedforward_lead)
    fail("ControllerConfig.rotor_command_lag (", rotor_command_lag, " s) must not exceed trim.tail_feedforward_lead (",
         trim.tail_feedforward_lead, " s): the yaw feedforward would have to lag the torque it balances");
}

CascadedController::CascadedController(const ControllerConfig& config, const RotorLoadModel& rotor)
    : config_(config),
      roll_((config.validate(), config.roll)),
      pitch_(config.pitch),
      x_(config.x),
      y_(config.y),
      height_(config.height),
      yaw_(config.yaw),
      gust_(config.gust, rotor) {
  command_ = {config_.trim.roll, config_.trim.pitch};
  // No gust at the trim: there the body-z specific force balances gravity, -g cos(roll) cos(pitch).
  if (config_.gust.yaw || config_.gust.height)
    gust_.set_reference(-rotor.gravity() * std::cos(config_.trim.roll) * std::cos(config_.trim.pitch),
                        config_.trim.measured_rotor_speed > 0.0 ? config_.trim.measured_rotor_speed
                                                                : config_.trim.rotor_speed);
}

void CascadedController::reset() {
  roll_.reset();
  pitch_.reset();
  x_.reset();
  y_.reset();
  height_.reset();
  yaw_.reset();
  gust_.reset();
  feedforward_ = 0.0;
  feedforward_rate_ = 0.0;
  rotor_command_ = 0.0;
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
  // The gust correction joins the height loop's command, so the yaw feedforward below
  // balances the torque of both.
  const double rotor_offset = height_.update(height_error, -climb_rate, dt) + gust_.rotor_speed();
  if (config_.rotor_command_lag > 0.0) {
    rotor_command_ += dt / (config_.rotor_command_lag + dt) * (rotor_offset - rotor_command_);
    out.rotor_speed = config_.trim.rotor_speed + rotor_command_;
  } else {
    out.rotor_speed = config_.trim.rotor_speed + rotor_offset;
  }
  // Yaw-torque feedforward. feedforward_ models the rotor-speed offset the command produces,
  // W = LPF_tau(rotor_offset) (backward Euler), and the tail thrust must equal the torque-balancing
  // thrust q(W) = k W (1 + W / (2 Omega_0)) (Q_mr ~ Omega^2 at hover inflow: k = 2 Y_0/Omega_0 is
  // its slope, k/(2 Omega_0) = Y_0/Omega_0^2 its curvature, which at the ~25 rad/s rms rotor-speed
  // activity in W20 = 5 m/s is worth ~2 rad/s^2 rms of yaw acceleration). Its command leads
  // the tail-motor lag: q + lead dq/dt, dq/dt = k (1 + W/Omega_0) dW/dt, dW/dt = (rotor_offset -
  // W)/tau. Linearised this is the lead-lag k (1 + lead s)/(1 + tau s) of the command.
  const ControllerTrim& trim = config_.trim;
  feedforward_ += dt / (trim.tail_feedforward_tau + dt) * (rotor_offset - feedforward_);
  const double w_hat = trim.tail_feedforward_tau > 0.0 ? feedforward_ : rotor_offset;
  const double w_rate = trim.tail_feedforward_tau > 0.0 ? (rotor_offset - feedforward_) / trim.tail_feedforward_tau : 0.0;
  const double k = trim.tail_per_rotor_speed;
  // The rotor-speed command's own lag already plays part of the tail lag's role.
  const double lead = trim.tail_feedforward_lead - config_.rotor_command_lag;
  double balancing = k * w_hat * (1.0 + 0.5 * w_hat / trim.rotor_speed) +
                     lead * k * (1.0 + w_hat / trim.rotor_speed) * w_rate;
  if (trim.tail_feedforward_inertia != 0.0) {
    // The drivetrain's reaction I_r dW/dt, led like the rest: J (dW/dt + lead d2W/dt2), the
    // second derivative by a backward difference of dW/dt (its input already passes the
    // servo lag before it reaches the rotor).
    const double w_accel = (w_rate - feedforward_rate_) / dt;
    balancing += trim.tail_feedforward_inertia * (w_rate + lead * w_accel);
    feedforward_rate_ = w_rate;
  }
  out.tail_thrust = config_.trim.tail_thrust + balancing + gust_.tail_thrust() -
                    yaw_.update(wrap_angle(yaw_error), -rates[2], dt);
  return out;
}

}  // namespace snaphover
