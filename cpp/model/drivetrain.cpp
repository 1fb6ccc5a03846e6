#include "model/drivetrain.hpp"

#include <algorithm>
#include <cmath>

namespace snaphover {

double esc_voltage(const HelicopterParams& p, const RotorConstants& c, double command) {
  const double k = p.motor_constant;
  const double v = k * command + c.motor_resistance * c.hover_torque_per_speed2 * command * command / k;
  return std::min(std::max(v, 0.0), p.battery_voltage);
}

double esc_command(const HelicopterParams& p, const RotorConstants& c, double voltage) {
  const double k = p.motor_constant, rm = c.motor_resistance;
  const double quad = rm * c.hover_torque_per_speed2 / k;
  return quad > 0.0 ? 2.0 * voltage / (k + std::sqrt(k * k + 4.0 * quad * voltage)) : voltage / k;
}

}  // namespace snaphover
