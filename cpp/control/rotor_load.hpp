// Rotor-load observer: what the accelerometer and the rotor-speed (ESC governor) reading say
// about the main rotor's thrust and torque, for gust feedforward (an option beyond the paper).
//
// Why: the fixed-pitch rotor's thrust and torque follow the air's vertical speed through the disc.
// A vertical gust of 1 m/s changes the torque enough to yaw the 100 g helicopter at ~3.4 rad/s^2,
// and its thrust enough to move it ~10 cm; the yaw and height loops, 40 ms of delay plus servo and
// motor lags behind, cannot reject that by feedback alone. The thrust is measured, though: the
// body-z specific force is -T cos(a) cos(b) / m (no fuselage drag in the model; the flapping
// cosines are within 1e-5 of 1 and ignored), and with the rotor speed it gives C_T.
// Blade-element/momentum theory of docs/model.md § Rotor thrust and inflow (uniform inflow, hover,
// mu = 0) then ties C_T to the net inflow v = lambda - mu_z and the torque:
//   C_T = c0 - c1 v,  c0 = a sigma theta0 / 6,  c1 = a sigma / 4   =>  v = (c0 - C_T) / c1
//   C_Q = C_T v + sigma Cd0 / 8
// and, for a known axial speed mu_z (the vehicle's own climb, no gust), momentum theory
// lambda = C_T / (2 v) closes it: 2 v^2 + (2 mu_z + c1) v - c0 = 0.
// So the observer reports, per IMU sample,
//   gust torque   Q(C_T measured) - Q(C_T reference), at the measured rotor speed (N m), and
//   gust thrust   T measured - T expected for the vehicle's own climb rate (N),
// both zero at the reference: the calm hover, or (set_reference) the trim the controller flies
// about, so that a steady wind, which loads the rotor differently at its trim, is no gust.
// which the cascaded controller turns into tail-thrust and rotor-speed corrections.
#pragma once

#include "model/params.hpp"

namespace snaphover {

/// The hover rotor relations above, with the constants of one helicopter.
class RotorLoadModel {
 public:
  explicit RotorLoadModel(const HelicopterParams& params = HelicopterParams{});

  /// C_T from the body-z specific force (m/s^2, -T/m in hover) and the rotor speed (rad/s).
  double thrust_coefficient(double specific_force_z, double rotor_speed) const;
  /// C_Q at the thrust coefficient C_T in hover (mu = 0), any axial flow.
  double torque_coefficient(double thrust_coefficient) const;
  /// C_T at the axial inflow ratio mu_z = w_air / (Omega R) (positive descending), mu = 0.
  double axial_thrust_coefficient(double mu_z) const;

  /// Torque (N m) and thrust (N) for a coefficient at a rotor speed.
  double torque(double torque_coefficient, double rotor_speed) const;
  double thrust(double thrust_coefficient, double rotor_speed) const;

  double mass() const { return mass_; }
  double gravity() const { return gravity_; }
  double rotor_radius() const { return radius_; }
  double tail_arm() const { return tail_arm_; }

 private:
  double mass_, gravity_, radius_, tail_arm_, thrust_scale_, c0_, c1_, profile_torque_;
};

/// Gust feedforward from the rotor-load observer (ControllerConfig::gust). Off by default; the
/// scenarios turn it on. Each correction passes the lead-lag (1 + lead s)/(1 + lag s): the lead
/// makes up for its actuator's lags (it reaches the rotor through the same delay, servo and
/// motor lag as every command), the lag keeps the lead's high-frequency gain lead/lag bounded
/// (the accelerometer also sees flapping and every small gust).
struct GustFeedforward {
  bool yaw = false;      ///< tail thrust += gust torque / l_tr
  bool height = false;   ///< rotor speed -= gust thrust / (dT/dOmega)
  double yaw_lead = 0.05;     ///< s, lead of the tail correction
  double yaw_lag = 0.01;      ///< s, lag of the tail correction (> 0)
  double height_lead = 0.1;   ///< s, lead of the rotor-speed correction
  double height_lag = 0.03;   ///< s, lag of the rotor-speed correction (> 0)
  void validate() const;

  /// f(name, member) for every field, in order (two switches, then four times).
  template <typename F>
  static void for_each_field(F&& f) {
    f("yaw", &GustFeedforward::yaw);
    f("height", &GustFeedforward::height);
    f("yaw_lead", &GustFeedforward::yaw_lead);
    f("yaw_lag", &GustFeedforward::yaw_lag);
    f("height_lead", &GustFeedforward::height_lead);
    f("height_lag", &GustFeedforward::height_lag);
  }
};

/// The filtered, led corrections of GustFeedforward, updated at the IMU rate.
class GustObserver {
 public:
  GustObserver() = default;
  GustObserver(const GustFeedforward& config, const RotorLoadModel& model)
      : config_(config), model_(model),
        reference_torque_coefficient_(model.torque_coefficient(model.axial_thrust_coefficient(0.0))) {}

  /// One IMU sample: body-z specific force (m/s^2), measured rotor speed (rad/s), the vehicle's
  /// climb rate (m/s, up; the height loop's), and the step dt (s).
  void update(double specific_force_z, double rotor_speed, double climb_rate, double dt);
  void reset();
  /// The operating point that counts as no gust: the body-z specific force (m/s^2) and rotor
  /// speed (rad/s) of the trim (default: the calm hover, whatever the rotor speed).
  void set_reference(double specific_force_z, double rotor_speed);

  /// Tail-thrust correction (N) and rotor-speed correction (rad/s), 0 where not enabled.
  double tail_thrust() const { return config_.yaw ? tail_thrust_ : 0.0; }
  double rotor_speed() const { return config_.height ? rotor_speed_ : 0.0; }
  /// The unfiltered observations of the last update: gust torque (N m) and gust thrust (N).
  double gust_torque() const { return gust_torque_; }
  double gust_thrust() const { return gust_thrust_; }

 private:
  GustFeedforward config_;
  RotorLoadModel model_;
  double reference_torque_coefficient_ = 0.0;  // C_Q of the reference (calm hover: any rotor speed)
  double reference_thrust_offset_ = 0.0;  // C_T of the reference minus that of the calm hover
  double filtered_torque_ = 0.0, filtered_thrust_ = 0.0;  // low-passed observations
  double tail_thrust_ = 0.0, rotor_speed_ = 0.0;
  double gust_torque_ = 0.0, gust_thrust_ = 0.0;
  bool started_ = false;
};

}  // namespace snaphover
