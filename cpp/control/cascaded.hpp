// Cascaded PID hover controller (paper section 3.5; docs/model.md § The control cascade).
//
//   outer loop, camera rate:  position error and velocity (NED) --rotate by yaw-->
//                             heading axes (forward, right) --x, y PIDs--> pitch, roll commands
//   inner loop, dynamics rate: attitude error, gyro rates --roll, pitch PIDs--> d_lat, d_lon;
//                             height error, climb rate --height PID--> rotor-speed command;
//                             heading error, yaw rate --yaw PID--> tail-rotor thrust command.
// Every PID takes the measured rate as its derivative input (gyro p, q, r; velocity; climb
// rate), so reference steps cause no derivative kick. Each output is an offset about the
// hover trim in ControllerTrim.
//
// Sign conventions (checked against the linear models of paper eq 7/8 in the tests):
//   +forward error (target ahead)  -> pitch command < 0 (nose down: u' = -g theta - g a)
//   +right error (target to the right) -> roll command > 0 (v' = +g phi + g b)
//   +roll error -> d_lat > 0 (b' ~ +Blat d_lat, p' = L_b b); +pitch error -> d_lon > 0
//   +height error (target above)   -> rotor speed above trim (more thrust)
//   +heading error (target to starboard) -> tail thrust below trim (N = Q_mr - l_tr Y_tr)
//   tail thrust also gets tail_per_rotor_speed * (rotor-speed command - trim), shaped by the
//   lead-lag (1 + tail_feedforward_lead s)/(1 + tail_feedforward_tau s): more rotor speed, more
//   main-rotor torque, more tail thrust to balance it, arriving with it
#pragma once

#include <Eigen/Core>

#include "control/pid.hpp"
#include "control/rotor_load.hpp"

#include "model/helicopter.hpp"  // Controls

namespace snaphover {

/// The hover operating point the controller's outputs are offsets about: from the model's trim
/// solver (ControllerTrim::from_model), or the default model's in ControllerConfig() (written by
/// scripts/tune_gains.py; its rotor speed is default_controller_trim()'s). A ControllerTrim of its own holds no vehicle's numbers: zeros, which
/// fail validate() until a trim is set.
struct ControllerTrim {
  double roll = 0.0;            ///< hover roll angle, rad
  double pitch = 0.0;           ///< hover pitch angle, rad
  double d_lon = 0.0;           ///< hover longitudinal cyclic, rad
  double d_lat = 0.0;           ///< hover lateral cyclic, rad
  double rotor_speed = 0.0;     ///< hover rotor speed, rad/s
  double tail_thrust = 0.0;     ///< hover tail-rotor thrust, N
  /// Yaw-torque feedforward ("revo mixing"): tail thrust added per rad/s of rotor-speed command
  /// above trim, N/(rad/s), so that a height correction does not yaw the helicopter. From the
  /// linearisation: -(dr'/dOmega)/(dr'/dY_tr).
  double tail_per_rotor_speed = 0.0;
  /// Shaping of that feedforward, the lead-lag (1 + lead s)/(1 + tau s): the rotor speed follows
  /// its command with the rotor-speed lag, the tail thrust its own with the tail-motor lag (both
  /// behind the same delay and servo), so with tau = rotor_speed_tau (0.1 s) and lead =
  /// tail_rotor_tau (0.05 s) the tail thrust arrives exactly with the main-rotor torque it
  /// balances: (1 + lead s)/(1 + tau s) * 1/(1 + lead s) = 1/(1 + tau s). A plain low-pass
  /// of tau - lead (the earlier form, lead = 0) leaves a residual ~ tau lead s^2 that the height
  /// loop's rotor-speed activity in turbulence turns into ~0.6 rad/s^2 rms of yaw acceleration.
  /// The feedforward is the torque-balancing thrust of the modelled rotor-speed offset W,
  /// k W (1 + W/(2 rotor_speed)) (main-rotor torque ~ Omega^2), plus lead times its rate; linearised,
  /// exactly the lead-lag above. tau = 0: no shaping (lead must be 0 too).
  double tail_feedforward_tau = 0.0;   ///< s (from_model: the vehicle's rotor_speed_tau)
  double tail_feedforward_lead = 0.0;  ///< s (from_model: the vehicle's tail_rotor_tau)
  /// The drivetrain's reaction to spinning the rotor up (docs/model.md § Drivetrain, dc_motor):
  /// the fuselage feels Q_m = Q_mr + I_r (Omega' - r'), so holding the heading takes
  /// l_tr Y_tr = Q_mr + I_r Omega'. Tail thrust per rad/s^2 of modelled rotor acceleration,
  /// I_r / l_tr (N s^2/rad; 0 for the ideal drivetrain). Added as J dW/dt, led by
  /// tail_feedforward_lead like the rest.
  double tail_feedforward_inertia = 0.0;
  /// The rotor speed itself at the trim, rad/s (0: the command rotor_speed). With the dc_motor
  /// drivetrain in a steady wind it differs from the command: the gust observer's zero point.
  double measured_rotor_speed = 0.0;
  void validate() const;

  /// The operating point of the model's hover trim and the feedforward that fits its
  /// drivetrain: attitude, cyclic, rotor speed and tail thrust of `trim`;
  /// tail_per_rotor_speed = the steady tail thrust per rad/s of rotor-speed command,
  /// -(dr'/dOmega + dr'/dOmega_c)/(dr'/dY_tr) from `linearization` (about `trim`);
  /// tail_feedforward_tau = rotor_speed_tau, tail_feedforward_lead = tail_rotor_tau and, for the
  /// dc_motor drivetrain, tail_feedforward_inertia = rotor_inertia / tail_arm. The one mapping
  /// from model to controller: the closed loop and Python's ControllerTrim.from_trim use it.
  static ControllerTrim from_model(const HelicopterParams& params, const Trim& trim,
                                   const Linearization& linearization);

  /// f(name, member) for every field, in order: the one list of them (bindings, JSON).
  template <typename F>
  static void for_each_field(F&& f) {
    f("roll", &ControllerTrim::roll);
    f("pitch", &ControllerTrim::pitch);
    f("d_lon", &ControllerTrim::d_lon);
    f("d_lat", &ControllerTrim::d_lat);
    f("rotor_speed", &ControllerTrim::rotor_speed);
    f("tail_thrust", &ControllerTrim::tail_thrust);
    f("tail_per_rotor_speed", &ControllerTrim::tail_per_rotor_speed);
    f("tail_feedforward_tau", &ControllerTrim::tail_feedforward_tau);
    f("tail_feedforward_lead", &ControllerTrim::tail_feedforward_lead);
    f("tail_feedforward_inertia", &ControllerTrim::tail_feedforward_inertia);
    f("measured_rotor_speed", &ControllerTrim::measured_rotor_speed);
  }
};

/// The model's hover trim of the default vehicle (HelicopterParams()) at kHoverHeight, yaw 0, in
/// calm air: the operating point of the default ControllerConfig. Trimmed once, on first use.
const Trim& default_controller_trim();

/// All gains and limits of the cascaded controller. Units of each PID: output units per unit
/// of error (see the per-field comments); the limits are the PIDs' output_limit.
struct ControllerConfig {
  PidGains roll;    ///< roll error (rad) -> d_lat (rad); D input -p
  PidGains pitch;   ///< pitch error (rad) -> d_lon (rad); D input -q
  PidGains x;       ///< forward error (m) -> -pitch command (rad); D input -forward velocity
  PidGains y;       ///< right error (m) -> roll command (rad); D input -right velocity
  PidGains height;  ///< height error (m) -> rotor-speed offset (rad/s); D input -climb rate
  PidGains yaw;     ///< heading error (rad) -> -tail-thrust offset (N); D input -r
  ControllerTrim trim;
  GustFeedforward gust;  ///< rotor-load gust feedforward (off here; on in the scenarios)
  /// f(name, member) for each of the six PIDs, in order.
  template <typename F>
  static void for_each_pid(F&& f) {
    f("roll", &ControllerConfig::roll);
    f("pitch", &ControllerConfig::pitch);
    f("x", &ControllerConfig::x);
    f("y", &ControllerConfig::y);
    f("height", &ControllerConfig::height);
    f("yaw", &ControllerConfig::yaw);
  }
  /// First-order lag on the rotor-speed command, s (0: none). With the dc_motor drivetrain the
  /// fuselage feels the motor's reaction at once when the voltage changes, but the tail thrust
  /// that balances it arrives only through the tail-motor lag, so the yaw feedforward has to lead
  /// by that lag: on the spin-up term J dW/dt a second derivative of the command, which the tail
  /// servo's limits clip. Giving the rotor-speed command the tail's lag instead (lag =
  /// tail_feedforward_lead) lets the two arrive together with the feedforward's lead reduced by
  /// it (to zero): the feedforward stays the lead-lag of the raw command,
  /// (k + J s)(1 + (lead - lag) s)/(1 + tau s), and the rotor sees the command through 1/(1 + lag s).
  /// Must not exceed trim.tail_feedforward_lead.
  double rotor_command_lag = 0.0;

  ControllerConfig();  ///< the package defaults (tuned; equal to data/controller_gains.json)
  void validate() const;  ///< throws std::invalid_argument naming the field
};

struct AttitudeCommand {
  double roll = 0.0;   ///< rad
  double pitch = 0.0;  ///< rad
};

class CascadedController {
 public:
  /// rotor: the helicopter whose rotor relations the gust feedforward uses (only read when
  /// config.gust enables it).
  explicit CascadedController(const ControllerConfig& config = ControllerConfig{},
                              const RotorLoadModel& rotor = RotorLoadModel{});

  /// Outer loop (camera rate). position_error_ne = reference - estimate (north, east; m),
  /// velocity_ne = velocity estimate (north, east; m/s), yaw = heading used to rotate both
  /// into heading axes. With position feedback off only the velocity (D) terms act.
  /// Stores and returns the attitude command used by update_inner.
  AttitudeCommand update_outer(const Eigen::Vector2d& position_error_ne,
                               const Eigen::Vector2d& velocity_ne, double yaw, double dt);

  /// Inner loop (dynamics rate). euler = IMU (roll, pitch, yaw), rates = gyro (p, q, r);
  /// height_error = h_ref - h (m, height up), climb_rate = dh/dt (m/s, = -NED w);
  /// yaw_error = psi_ref - psi (rad; wrapped to [-pi, pi) here). Returns servo commands.
  Controls update_inner(const Eigen::Vector3d& euler, const Eigen::Vector3d& rates,
                        double height_error, double climb_rate, double yaw_error, double dt);

  /// Rotor-load observation for the gust feedforward (dynamics rate, before update_inner):
  /// body-z specific force (accelerometer, m/s^2), measured rotor speed (rad/s), climb rate
  /// (m/s, up). A no-op unless config.gust enables a correction.
  void observe_rotor_load(double specific_force_z, double rotor_speed, double climb_rate, double dt) {
    gust_.update(specific_force_z, rotor_speed, climb_rate, dt);
  }
  const GustObserver& gust_observer() const { return gust_; }

  /// Position feedback on (default) or off (velocity-only damping, paper 2D for t < 3 s).
  /// Switching it on clears the x and y integrators.
  void set_position_feedback(bool on);
  bool position_feedback() const { return position_feedback_; }

  /// Overrides the attitude command (e.g. to hold an attitude without the outer loop).
  void set_attitude_command(const AttitudeCommand& command) { command_ = command; }
  const AttitudeCommand& attitude_command() const { return command_; }

  /// Clears all PID states and returns the attitude command to trim.
  void reset();

  const ControllerConfig& config() const { return config_; }
  const Pid& roll_pid() const { return roll_; }
  const Pid& pitch_pid() const { return pitch_; }
  const Pid& x_pid() const { return x_; }
  const Pid& y_pid() const { return y_; }
  const Pid& height_pid() const { return height_; }
  const Pid& yaw_pid() const { return yaw_; }

 private:
  ControllerConfig config_;
  Pid roll_, pitch_, x_, y_, height_, yaw_;
  AttitudeCommand command_;
  GustObserver gust_;
  double feedforward_ = 0.0;  // low-passed rotor-speed offset (the lag part of the lead-lag)
  double feedforward_rate_ = 0.0;  // its rate at the previous step (for the inertia term's lead)
  double rotor_command_ = 0.0;     // the rotor-speed offset through rotor_command_lag
  bool position_feedback_ = true;
};

/// Wraps an angle to [-pi, pi).
double wrap_angle(double angle);

}  // namespace snaphover
