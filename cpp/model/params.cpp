#include "model/params.hpp"

#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <string>

#include "common/check.hpp"
#include "model/rotor.hpp"  // calm_hover

namespace snaphover {

const char* drivetrain_name(Drivetrain d) { return d == Drivetrain::Ideal ? "ideal" : "dc_motor"; }

Drivetrain drivetrain_from_name(const char* name) {
  if (std::strcmp(name, "dc_motor") == 0) return Drivetrain::DcMotor;
  if (std::strcmp(name, "ideal") == 0) return Drivetrain::Ideal;
  fail("drivetrain must be 'dc_motor' or 'ideal', got '", name, "'");
}

namespace {
// A limit may be +inf (off) but must be positive and not NaN.
void require_limit(double value, const char* name) {
  if (std::isnan(value) || value <= 0.0) fail(name, " must be positive (inf = no limit), got ", value);
}
}  // namespace

void HelicopterParams::validate() const {
  require_positive(mass, "mass");
  require_positive(ixx, "ixx");
  require_positive(iyy, "iyy");
  require_positive(izz, "izz");
  require_positive(blade_flap_inertia, "blade_flap_inertia");
  require_positive(rotor_radius, "rotor_radius");
  require_positive(blade_chord, "blade_chord");
  require_positive(lift_slope, "lift_slope");
  require_finite(blade_pitch, "blade_pitch");
  if (std::abs(blade_pitch) >= 0.5) fail("blade_pitch must be below 0.5 rad in magnitude, got ", blade_pitch);
  require_non_negative(profile_drag, "profile_drag");
  require_finite(hub_height, "hub_height");
  require_non_negative(hub_stiffness, "hub_stiffness");
  require_finite(flap_lon_gain, "flap_lon_gain");
  require_finite(flap_lat_gain, "flap_lat_gain");
  require_positive(rotor_speed_tau, "rotor_speed_tau");
  if (drivetrain != Drivetrain::DcMotor && drivetrain != Drivetrain::Ideal)
    fail("drivetrain must be dc_motor or ideal, got ", static_cast<int>(drivetrain));
  require_positive(rotor_inertia, "rotor_inertia");
  require_positive(motor_constant, "motor_constant");
  require_positive(battery_voltage, "battery_voltage");
  require_positive(tail_arm, "tail_arm");
  require_finite(tail_height, "tail_height");
  require_positive(tail_rotor_tau, "tail_rotor_tau");
  require_positive(servo_tau, "servo_tau");
  require_non_negative(servo_delay, "servo_delay");
  if (servo_delay > 10.0) fail("servo_delay must be at most 10 s, got ", servo_delay);
  require_limit(cyclic_limit, "cyclic_limit");
  require_limit(cyclic_rate_limit, "cyclic_rate_limit");
  require_non_negative(rotor_speed_min, "rotor_speed_min");
  require_limit(rotor_speed_max, "rotor_speed_max");
  if (rotor_speed_max <= rotor_speed_min)
    fail("rotor_speed_max must exceed rotor_speed_min (", rotor_speed_min, "), got ", rotor_speed_max);
  require_limit(rotor_speed_rate_limit, "rotor_speed_rate_limit");
  require_limit(tail_thrust_limit, "tail_thrust_limit");
  require_limit(tail_thrust_rate_limit, "tail_thrust_rate_limit");
  require_non_negative(gravity, "gravity");
  require_positive(air_density, "air_density");
  require_non_negative(skid_height, "skid_height");
  require_non_negative(skid_half_length, "skid_half_length");
  require_non_negative(skid_half_width, "skid_half_width");
  require_non_negative(ground_stiffness, "ground_stiffness");
  require_non_negative(ground_damping, "ground_damping");
  require_non_negative(ground_friction, "ground_friction");
  require_non_negative(ground_friction_coefficient, "ground_friction_coefficient");
  for_each_range([this](const char* name, auto member, auto lo, auto hi, const char* unit) {
    const auto value = this->*member;
    if (!(value >= lo && value <= hi))
      fail(name, " must be in [", lo, ", ", hi, "]", *unit ? " " : "", unit, ", got ", value);
  });
  if (drivetrain == Drivetrain::DcMotor) {
    // The winding resistance must come out positive: the rotor's own aerodynamic damping
    // already gives the time constant I_r / (dQ/dOmega); the motor can only make it shorter.
    const RotorConstants k(*this);
    if (!(k.motor_resistance > 0.0) || !std::isfinite(k.motor_resistance)) {
      const double damping = 2.0 * k.hover_torque_per_speed2 * k.hover_rotor_speed;
      fail("rotor_speed_tau (", rotor_speed_tau, " s) must be shorter than the rotor's own aerodynamic "
           "time constant I_r / (dQ/dOmega) = ", rotor_inertia / damping,
           " s for the dc_motor drivetrain (the motor can only stiffen the rotor speed)");
    }
    const double v_hover = motor_constant * k.hover_rotor_speed +
                           k.motor_resistance * k.hover_torque_per_speed2 * k.hover_rotor_speed *
                               k.hover_rotor_speed / motor_constant;
    if (v_hover > battery_voltage)
      fail("battery_voltage (", battery_voltage, " V) must exceed the hover voltage ", v_hover,
           " V of the dc_motor drivetrain");
  }
}

namespace params_detail {

std::string value_text(double value) {
  std::ostringstream s;
  s << value;
  return s.str();
}

std::string value_text(int value) { return std::to_string(value); }

std::string value_text(bool value) { return value ? "true" : "false"; }

std::string value_text(Drivetrain value) { return drivetrain_name(value); }

void refuse_set(const char* field, const std::string& value, const std::invalid_argument& why) {
  const std::string message = why.what();
  const std::size_t n = std::strlen(field);
  const bool names_field = message.compare(0, n, field) == 0 &&
                           (message.size() == n || !(std::isalnum(static_cast<unsigned char>(message[n])) || message[n] == '_'));
  if (names_field) throw why;
  fail(field, " = ", value, " refused: ", message);
}

}  // namespace params_detail

RotorConstants::RotorConstants(const HelicopterParams& p) {
  const double R = p.rotor_radius;
  disc_area = M_PI * R * R;
  solidity = p.blades * p.blade_chord / (M_PI * R);
  lock_number = p.air_density * p.lift_slope * p.blade_chord * R * R * R * R / p.blade_flap_inertia;
  a_sigma = p.lift_slope * solidity;
  thrust_scale = p.air_density * disc_area * R * R;
  // Calm hover: C_T0 from the blade-element/momentum balance at mu = mu_z = 0, then
  // C_Q0 = C_T0 lambda0 + sigma Cd0 / 8 (docs/model.md § Rotor thrust and inflow).
  const CalmHover hover = calm_hover(a_sigma, p.blade_pitch);
  hover_inflow = hover.inflow;
  hover_thrust_coefficient = hover.thrust_coefficient;
  hover_torque_coefficient = hover_thrust_coefficient * hover_inflow + solidity * p.profile_drag / 8.0;
  hover_rotor_speed = hover_thrust_coefficient > 0.0
                          ? std::sqrt(p.mass * p.gravity / (hover_thrust_coefficient * thrust_scale))
                          : 0.0;
  hover_torque_per_speed2 = p.aerodynamics ? hover_torque_coefficient * thrust_scale * R : 0.0;
  motor_resistance = std::numeric_limits<double>::quiet_NaN();
  if (p.drivetrain == Drivetrain::DcMotor) {
    const double damping = 2.0 * hover_torque_per_speed2 * hover_rotor_speed;  // dQ_hover/dOmega
    motor_resistance = p.motor_constant * p.motor_constant / (p.rotor_inertia / p.rotor_speed_tau - damping);
  }
}

}  // namespace snaphover
