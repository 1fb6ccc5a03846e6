#include "model/params.hpp"

#include <cmath>

#include "common/check.hpp"

namespace snaphover {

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
  if (blades < 1) fail("blades must be at least 1, got ", blades);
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
}

RotorConstants::RotorConstants(const HelicopterParams& p) {
  const double R = p.rotor_radius;
  disc_area = M_PI * R * R;
  solidity = p.blades * p.blade_chord / (M_PI * R);
  lock_number = p.air_density * p.lift_slope * p.blade_chord * R * R * R * R / p.blade_flap_inertia;
  a_sigma = p.lift_slope * solidity;
  thrust_scale = p.air_density * disc_area * R * R;
}

}  // namespace snaphover
