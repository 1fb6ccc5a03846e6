#include "model/actuators.hpp"

#include <algorithm>
#include <cmath>

#include "common/check.hpp"

namespace snaphover {

Eigen::Vector4d servo_lower_limits(const HelicopterParams& p) {
  return {-p.cyclic_limit, -p.cyclic_limit, p.rotor_speed_min, -p.tail_thrust_limit};
}

Eigen::Vector4d servo_upper_limits(const HelicopterParams& p) {
  return {p.cyclic_limit, p.cyclic_limit, p.rotor_speed_max, p.tail_thrust_limit};
}

Servos::Servos(const HelicopterParams& p, double dt)
    : decay_(std::exp(-dt / p.servo_tau)), lower_(servo_lower_limits(p)), upper_(servo_upper_limits(p)) {
  rate_step_ << p.cyclic_rate_limit * dt, p.cyclic_rate_limit * dt, p.rotor_speed_rate_limit * dt,
      p.tail_thrust_rate_limit * dt;
}

Eigen::Vector4d Servos::step(const Eigen::Vector4d& output, const Eigen::Vector4d& command) const {
  const Eigen::Vector4d target = command.cwiseMax(lower_).cwiseMin(upper_);
  const Eigen::Vector4d lagged = target + (output - target) * decay_;
  const Eigen::Vector4d change = (lagged - output).cwiseMax(-rate_step_).cwiseMin(rate_step_);
  return (output + change).cwiseMax(lower_).cwiseMin(upper_);
}

DelayLine::DelayLine(const HelicopterParams& p, double dt) : delay_rotor_and_tail_(p.delay_rotor_and_tail) {
  const double delay = p.servo_delay / dt;
  steps_ = static_cast<int>(std::lround(delay));
  if (std::abs(delay - steps_) > 1e-6 * std::max(1.0, delay))
    fail("servo_delay (", p.servo_delay, " s) must be a whole number of steps of dt = ", dt,
         " s (nearest: ", steps_ * dt, " s)");
  line_.assign(static_cast<std::size_t>(steps_), Eigen::Vector4d::Zero());
}

void DelayLine::fill(const Eigen::Vector4d& command) {
  std::fill(line_.begin(), line_.end(), command);
  head_ = 0;
}

Eigen::Vector4d DelayLine::push(const Eigen::Vector4d& command) {
  if (steps_ == 0) return command;
  Eigen::Vector4d delayed = line_[head_];
  line_[head_] = command;
  if (++head_ == line_.size()) head_ = 0;
  if (!delay_rotor_and_tail_) delayed.tail<2>() = command.tail<2>();
  return delayed;
}

}  // namespace snaphover
