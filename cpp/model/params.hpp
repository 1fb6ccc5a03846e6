// Parameters of the Revolutor H-610 (docs/model.md § The H-610 and its parameters) and the
// constants derived from them.
//
// Model/data split: HelicopterParams is the user-facing, validated description of the vehicle;
// RotorConstants holds what the hot loop needs, computed once from it. The data (controls,
// state) are state.hpp; the mutable state and the delay buffers live in Helicopter
// (helicopter.hpp).
#pragma once

#include <stdexcept>
#include <string>
#include <type_traits>

#include "common/constants.hpp"

namespace snaphover {

/// How the fuselage feels the main rotor (docs/model.md § Drivetrain).
enum class Drivetrain {
  /// A DC motor with rotor inertia and an ESC (the default): the rotor speed is a state of the
  /// shaft balance I_r (Omega' - r') = Q_m - Q_mr and the fuselage feels the motor's reaction
  /// Q_m, not the aerodynamic torque Q_mr; a gust's torque first slows the rotor.
  DcMotor,
  /// The first model: an infinitely stiff motor. The rotor speed follows its command with the
  /// first-order lag rotor_speed_tau and the fuselage feels Q_mr at once (N = Q_mr - l_tr Y_tr).
  Ideal,
};

/// The name of a drivetrain as Python and JSON spell it ("dc_motor", "ideal"), and back
/// (throws std::invalid_argument listing the choices).
const char* drivetrain_name(Drivetrain d);
Drivetrain drivetrain_from_name(const char* name);

namespace params_detail {
// T in a position where a call does not deduce it: HelicopterParams::set takes the field's type
// from the member pointer and converts the value to it (set(&HelicopterParams::mass, 1) works).
template <typename T>
struct FieldValue {
  using type = T;
};
}  // namespace params_detail

struct HelicopterParams {
  // Rigid body (paper Table 1; Izz assumed).
  double mass = 0.1;       // kg
  double ixx = 1.62e-5;    // kg m^2
  double iyy = 8e-5;       // kg m^2
  double izz = 7e-5;       // kg m^2, assumed
  // Main rotor (paper Table 1; blade pitch derived from the hover of eq 7/8, Cd0 assumed).
  double blade_flap_inertia = 1.86e-5;  // Ib, kg m^2
  int blades = 2;
  double rotor_radius = 0.175;          // R, m
  double blade_chord = 0.021;           // c, m
  double lift_slope = 5.0;              // a, 1/rad
  double blade_pitch = 0.10471975511965977;  // theta0 = 6 deg, rad (fixed pitch)
  double profile_drag = 0.01;           // Cd0
  double hub_height = 0.068;            // h_mr, hub above CG, m
  double hub_stiffness = 0.0;           // K_beta, N m/rad (0: eq 7/8 contain only T h_mr)
  double flap_lon_gain = 1.0;           // Alon, rad of TPP per rad of cyclic
  double flap_lat_gain = 1.0;           // Blat
  // Rotor speed: its linearised response time to the (servoed) rotor-speed command about the
  // hover. Ideal drivetrain: the first-order lag itself. DC motor: sets the winding resistance
  // (RotorConstants::motor_resistance) so that I_r / (k^2/R_m + dQ_mr/dOmega) equals it. Assumed.
  double rotor_speed_tau = 0.1;         // s
  // Drivetrain (docs/model.md § Drivetrain): a DC motor on the rotor shaft (values reflected
  // through the gear) driven by an ESC that maps the rotor-speed command to the voltage
  // V = k Omega_c + R_m Q_hover(Omega_c) / k, clamped to [0, battery_voltage].
  Drivetrain drivetrain = Drivetrain::DcMotor;
  double rotor_inertia = 3.72e-5;       // I_r about the shaft, kg m^2 (assumed: b Ib, slender blades, hub neglected)
  double motor_constant = 0.01;         // k, N m/A = V s/rad (assumed)
  double battery_voltage = 4.2;         // V, the ESC's ceiling (one LiPo cell)
  // Tail rotor: thrust along body +y at l_tr behind and h_tr above the CG, first-order motor
  // lag on its (servoed) thrust command. tau_tr is our assumption (a small fixed-pitch tail
  // motor of a 100 g helicopter spins up in tens of milliseconds).
  double tail_arm = 0.17;               // l_tr, m
  double tail_height = 0.0;             // h_tr, m
  double tail_rotor_tau = 0.05;         // s
  // Servo on every channel: exp(-Td s)/(tau_a s + 1) (paper), then rate and position limits.
  double servo_tau = 0.029;             // tau_a, s
  double servo_delay = 0.040;           // Td, s (a whole number of dynamics steps)
  // Whether the rotor-speed and tail-thrust commands pass through Td too (the cyclic always
  // does): the paper states Td for its servos, not for the motor ESCs.
  bool delay_rotor_and_tail = true;
  // Limits on the servo outputs (our defaults; +inf switches a limit off).
  double cyclic_limit = 0.2;            // |d_lon|, |d_lat| <= this, rad at the rotor (11.5 deg)
  double cyclic_rate_limit = 10.0;      // rad/s
  double rotor_speed_min = 0.0;         // rad/s
  double rotor_speed_max = 600.0;       // rad/s (about twice hover)
  double rotor_speed_rate_limit = 5000.0;  // rad/s^2 on the command (the motor lag follows)
  double tail_thrust_limit = 0.5;       // |Y_tr command| <= this, N
  double tail_thrust_rate_limit = 50.0; // N/s
  // Environment.
  double gravity = kStandardGravity;                // m/s^2 (0 allowed: free-body tests)
  double air_density = 1.225;           // kg/m^3
  // false: no rotor forces or moments at all (pure rigid body; for tests of the integrator).
  bool aerodynamics = true;
  // Ground contact (our model; the paper has none): four skid points at (+-skid_half_length,
  // +-skid_half_width, skid_height) in body axes, each a spring-damper normal force (a quarter
  // of the totals below, pushing only) and viscous friction capped by Coulomb's mu N. Resting
  // on level ground the CG (and camera) is skid_height above the ground. The stiffness and
  // damping are chosen so that RK4 at 1 kHz stays well inside its stability region.
  // Off by default: the closed loop treats reaching the ground as a crash (a readable status).
  bool ground_contact = false;
  double skid_height = 0.05;            // m, CG above the skid contact points
  double skid_half_length = 0.05;       // m
  double skid_half_width = 0.04;        // m
  double ground_stiffness = 2000.0;     // N/m, all four points together (22 Hz bounce)
  double ground_damping = 12.0;         // N s/m, all four points together
  double ground_friction = 4.0;         // N s/m viscous friction, all four points together
  double ground_friction_coefficient = 0.5;  // Coulomb cap mu

  // Throws std::invalid_argument naming the first bad field and its value, also for a value
  // outside the field's plausible range (for_each_range).
  void validate() const;

  // Sets one field (a member listed by for_each_field) to `value` only if the whole parameter
  // set stays valid: validates a copy with the new value and commits it only then, so a refused
  // value leaves the parameters unchanged. Throws std::invalid_argument naming the field; when
  // another field's rule refuses it (rotor_speed_max above rotor_speed_min, the hover voltage
  // within battery_voltage, ...), "<field> = <value> refused: " precedes that rule's message.
  // The setter behind the Python properties.
  template <typename T>
  void set(T HelicopterParams::*member, typename params_detail::FieldValue<T>::type value);

  // The name of a field (as for_each_field lists it) from its member pointer; null if unlisted.
  template <typename T>
  static const char* field_name(T HelicopterParams::*member);

  // The plausible range [min, max] of every physical parameter: wide enough for any rotorcraft
  // from a 1 g flapper to a 1 t helicopter on Earth, Mars or Titan, narrow enough that a typo
  // (1e300, a value in the wrong unit by many orders) is refused by name at validation instead
  // of failing later (trim_hover, NaN states). f(name, member pointer, min, max, unit), min and
  // max of the member's type (int for blades, else double). The limits that may be +inf (off)
  // are not listed here.
  static constexpr int kMaxBlades = 8;
  template <typename F>
  static void for_each_range(F&& f) {
    using P = HelicopterParams;
    f("mass", &P::mass, 1e-3, 1e3, "kg");
    f("ixx", &P::ixx, 1e-9, 1e4, "kg m^2");
    f("iyy", &P::iyy, 1e-9, 1e4, "kg m^2");
    f("izz", &P::izz, 1e-9, 1e4, "kg m^2");
    f("blade_flap_inertia", &P::blade_flap_inertia, 1e-10, 1e4, "kg m^2");
    f("blades", &P::blades, 1, kMaxBlades, "");
    f("rotor_radius", &P::rotor_radius, 0.01, 10.0, "m");
    f("blade_chord", &P::blade_chord, 1e-3, 2.0, "m");
    f("lift_slope", &P::lift_slope, 0.1, 10.0, "1/rad (thin airfoil theory: 2 pi)");
    f("profile_drag", &P::profile_drag, 0.0, 0.2, "");
    f("hub_height", &P::hub_height, -5.0, 5.0, "m");
    f("hub_stiffness", &P::hub_stiffness, 0.0, 1e7, "N m/rad");
    f("flap_lon_gain", &P::flap_lon_gain, -10.0, 10.0, "rad/rad");
    f("flap_lat_gain", &P::flap_lat_gain, -10.0, 10.0, "rad/rad");
    f("rotor_speed_tau", &P::rotor_speed_tau, 1e-4, 10.0, "s");
    f("rotor_inertia", &P::rotor_inertia, 1e-10, 1e4, "kg m^2");
    f("motor_constant", &P::motor_constant, 1e-5, 10.0, "N m/A");
    f("battery_voltage", &P::battery_voltage, 0.1, 1000.0, "V");
    f("tail_arm", &P::tail_arm, 1e-3, 20.0, "m");
    f("tail_height", &P::tail_height, -5.0, 5.0, "m");
    f("tail_rotor_tau", &P::tail_rotor_tau, 1e-4, 10.0, "s");
    f("servo_tau", &P::servo_tau, 1e-4, 10.0, "s");
    f("servo_delay", &P::servo_delay, 0.0, 10.0, "s");
    f("gravity", &P::gravity, 0.0, 30.0, "m/s^2 (0: free-body tests; Earth 9.81, Mars 3.7)");
    f("air_density", &P::air_density, 1e-3, 10.0, "kg/m^3 (sea level 1.225, Mars 0.02, Titan 5.4)");
    f("skid_height", &P::skid_height, 0.0, 5.0, "m");
    f("skid_half_length", &P::skid_half_length, 0.0, 5.0, "m");
    f("skid_half_width", &P::skid_half_width, 0.0, 5.0, "m");
    f("ground_stiffness", &P::ground_stiffness, 0.0, 1e9, "N/m");
    f("ground_damping", &P::ground_damping, 0.0, 1e8, "N s/m");
    f("ground_friction", &P::ground_friction, 0.0, 1e8, "N s/m");
    f("ground_friction_coefficient", &P::ground_friction_coefficient, 0.0, 10.0, "");
  }

  // Every field with its name and unit, in order: f(name, member pointer, doc). The one list
  // behind the Python bindings' properties, to_dict, __eq__, pickle and keyword construction.
  template <typename F>
  static void for_each_field(F&& f) {
    f("mass", &HelicopterParams::mass, "kg");
    f("ixx", &HelicopterParams::ixx, "roll inertia, kg m^2");
    f("iyy", &HelicopterParams::iyy, "pitch inertia, kg m^2");
    f("izz", &HelicopterParams::izz, "yaw inertia, kg m^2 (assumed)");
    f("blade_flap_inertia", &HelicopterParams::blade_flap_inertia, "Ib, kg m^2");
    f("blades", &HelicopterParams::blades, "number of main-rotor blades");
    f("rotor_radius", &HelicopterParams::rotor_radius, "R, m");
    f("blade_chord", &HelicopterParams::blade_chord, "c, m");
    f("lift_slope", &HelicopterParams::lift_slope, "a, 1/rad");
    f("blade_pitch", &HelicopterParams::blade_pitch, "fixed collective theta0, rad (6 deg)");
    f("profile_drag", &HelicopterParams::profile_drag, "Cd0 (assumed)");
    f("hub_height", &HelicopterParams::hub_height, "h_mr, hub above CG, m");
    f("hub_stiffness", &HelicopterParams::hub_stiffness, "K_beta, N m/rad");
    f("flap_lon_gain", &HelicopterParams::flap_lon_gain, "Alon, rad/rad");
    f("flap_lat_gain", &HelicopterParams::flap_lat_gain, "Blat, rad/rad");
    f("rotor_speed_tau", &HelicopterParams::rotor_speed_tau, "rotor-speed response, s (assumed)");
    f("drivetrain", &HelicopterParams::drivetrain,
      "'dc_motor' (default: DC motor, rotor inertia and ESC; the fuselage feels the motor's reaction, "
      ":ref:`model-drivetrain`) or 'ideal' (rotor speed a first-order lag of its command, the fuselage "
      "feels Q_mr)");
    f("rotor_inertia", &HelicopterParams::rotor_inertia, "I_r about the shaft, kg m^2 (dc_motor)");
    f("motor_constant", &HelicopterParams::motor_constant, "k, N m/A = V s/rad (dc_motor)");
    f("battery_voltage", &HelicopterParams::battery_voltage, "the ESC's voltage ceiling, V (dc_motor)");
    f("tail_arm", &HelicopterParams::tail_arm, "l_tr, m (assumed)");
    f("tail_height", &HelicopterParams::tail_height, "h_tr, m (assumed)");
    f("tail_rotor_tau", &HelicopterParams::tail_rotor_tau, "tail-thrust lag, s (assumed)");
    f("servo_tau", &HelicopterParams::servo_tau, "servo lag tau_a, s");
    f("servo_delay", &HelicopterParams::servo_delay, "transport delay Td, s (a whole number of dynamics steps)");
    f("delay_rotor_and_tail", &HelicopterParams::delay_rotor_and_tail,
      "False: the rotor-speed and tail-thrust commands skip the delay Td (the cyclic keeps it)");
    f("cyclic_limit", &HelicopterParams::cyclic_limit, "limit of abs(cyclic) at the rotor, rad");
    f("cyclic_rate_limit", &HelicopterParams::cyclic_rate_limit, "cyclic servo rate limit, rad/s");
    f("rotor_speed_min", &HelicopterParams::rotor_speed_min, "rad/s");
    f("rotor_speed_max", &HelicopterParams::rotor_speed_max, "rad/s");
    f("rotor_speed_rate_limit", &HelicopterParams::rotor_speed_rate_limit, "rad/s^2");
    f("tail_thrust_limit", &HelicopterParams::tail_thrust_limit, "limit of abs(tail thrust command), N");
    f("tail_thrust_rate_limit", &HelicopterParams::tail_thrust_rate_limit, "N/s");
    f("gravity", &HelicopterParams::gravity, "m/s^2");
    f("air_density", &HelicopterParams::air_density, "kg/m^3");
    f("aerodynamics", &HelicopterParams::aerodynamics, "False: no rotor or tail forces and moments (pure rigid body)");
    f("ground_contact", &HelicopterParams::ground_contact, "False: no ground (free fall through z = 0)");
    f("skid_height", &HelicopterParams::skid_height, "CG above the skid contact points, m");
    f("skid_half_length", &HelicopterParams::skid_half_length, "m");
    f("skid_half_width", &HelicopterParams::skid_half_width, "m");
    f("ground_stiffness", &HelicopterParams::ground_stiffness, "N/m, four skid points together");
    f("ground_damping", &HelicopterParams::ground_damping, "N s/m, four skid points together");
    f("ground_friction", &HelicopterParams::ground_friction, "N s/m viscous, four points together");
    f("ground_friction_coefficient", &HelicopterParams::ground_friction_coefficient, "Coulomb cap on the friction, mu");
  }
};

namespace params_detail {
// The text of a field's value in HelicopterParams::set's message.
std::string value_text(double value);
std::string value_text(int value);
std::string value_text(bool value);
std::string value_text(Drivetrain value);
// Rethrows `why` (validate()'s refusal of a set of `field`) as it is when it names the field,
// else with "<field> = <value> refused: " before it.
[[noreturn]] void refuse_set(const char* field, const std::string& value, const std::invalid_argument& why);
}  // namespace params_detail

template <typename T>
void HelicopterParams::set(T HelicopterParams::*member, typename params_detail::FieldValue<T>::type value) {
  HelicopterParams candidate = *this;
  candidate.*member = value;
  try {
    candidate.validate();
  } catch (const std::invalid_argument& why) {
    const char* name = field_name(member);
    params_detail::refuse_set(name ? name : "HelicopterParams field", params_detail::value_text(value), why);
  }
  *this = candidate;
}

template <typename T>
const char* HelicopterParams::field_name(T HelicopterParams::*member) {
  const char* found = nullptr;
  for_each_field([&](const char* name, auto listed, const char*) {
    if constexpr (std::is_same_v<decltype(listed), T HelicopterParams::*>)
      if (listed == member) found = name;
  });
  return found;
}

// Constants derived from HelicopterParams, used by the dynamics.
struct RotorConstants {
  double disc_area;        // pi R^2
  double solidity;         // sigma = b c / (pi R)
  double lock_number;      // gamma = rho a c R^4 / Ib
  double a_sigma;          // a sigma
  double thrust_scale;     // rho pi R^2 R^2: T = C_T * thrust_scale * Omega^2
  // Calm hover (uniform inflow, mu = mu_z = 0) at the rotor speed that carries the weight.
  double hover_inflow;               // lambda0
  double hover_thrust_coefficient;   // C_T0
  double hover_torque_coefficient;   // C_Q0
  double hover_rotor_speed;          // Omega_h = sqrt(m g / (C_T0 thrust_scale)), rad/s
  double hover_torque_per_speed2;    // Q_hover(Omega) = this * Omega^2, N m s^2 (0 without aerodynamics)
  // DC-motor drivetrain: the winding resistance that gives the rotor-speed time constant
  // rotor_speed_tau about the hover, R_m = k^2 / (I_r / tau - dQ_hover/dOmega(Omega_h)), ohm
  // (NaN for the ideal drivetrain).
  double motor_resistance;
  explicit RotorConstants(const HelicopterParams& p);
};

}  // namespace snaphover
