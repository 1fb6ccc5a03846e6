#include "control/pid.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/check.hpp"

namespace snaphover {

namespace {
void require_gain(double value, const std::string& name) {
  if (!std::isfinite(value) || value < 0.0) fail(name, " must be non-negative and finite, got ", value);
}
void require_limit(double value, const std::string& name) {
  if (std::isnan(value) || value < 0.0) fail(name, " must be non-negative (or infinity), got ", value);
}
}  // namespace

void PidGains::validate(const char* name) const {
  const std::string prefix = std::string(name) + ".";
  require_gain(kp, prefix + "kp");
  require_gain(ki, prefix + "ki");
  require_gain(kd, prefix + "kd");
  require_gain(tau_d, prefix + "tau_d");
  require_limit(integral_limit, prefix + "integral_limit");
  require_limit(output_limit, prefix + "output_limit");
}

Pid::Pid(const PidGains& gains) : gains_(gains) { gains_.validate(); }

void Pid::set_gains(const PidGains& gains) {
  gains.validate();
  gains_ = gains;
}

void Pid::reset() {
  integral_ = 0.0;
  rate_ = 0.0;
  previous_error_ = 0.0;
  has_previous_ = false;
  output_ = 0.0;
  saturated_ = false;
}

double Pid::update(double error, double dt) {
  const double error_rate = has_previous_ ? (error - previous_error_) / dt : 0.0;
  return update(error, error_rate, dt);
}

double Pid::update(double error, double error_rate, double dt) {
  require_positive(dt, "Pid.update: dt");
  require_finite(error, "Pid.update: error");
  require_finite(error_rate, "Pid.update: error_rate");
  return step(error, error_rate, dt);
}

double Pid::step(double error, double error_rate, double dt) {
  const PidGains& g = gains_;
  // Conditional integration: while the previous output sat on a limit, stop integrating
  // errors that would drive it further into that limit.
  // With ki = 0 the integrator stays empty, so that setting ki later starts it from zero.
  const bool winding_up = saturated_ && (error * output_ > 0.0);
  if (!winding_up && g.ki > 0.0) integral_ += error * dt;
  if (g.ki > 0.0 && std::isfinite(g.integral_limit)) {
    const double bound = g.integral_limit / g.ki;
    integral_ = std::clamp(integral_, -bound, bound);
  }
  rate_ += dt / (g.tau_d + dt) * (error_rate - rate_);
  previous_error_ = error;
  has_previous_ = true;

  const double raw = g.kp * error + g.ki * integral_ + g.kd * rate_;
  output_ = std::clamp(raw, -g.output_limit, g.output_limit);
  saturated_ = output_ != raw;
  return output_;
}

}  // namespace snaphover
