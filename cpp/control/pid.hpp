// A discrete PID controller with a filtered derivative, integrator clamping and output limits.
//
// The update law for one call with error e, sample time dt (all gains in the output's units
// per unit of the error):
//   integral  I += e dt                      (skipped while the output is saturated in the
//                                              direction e pushes: conditional integration;
//                                              and while ki = 0),
//             then |ki I| <= integral_limit  (clamping anti-windup)
//   rate      de = (e - e_prev)/dt            (error form; 0 on the first call: no kick), or
//             de = the caller's measured error rate (e.g. -gyro rate: no derivative kick)
//   filtered  D += dt/(tau_d + dt) (de - D)    (backward-Euler first-order low pass;
//                                              tau_d = 0 passes de through unfiltered)
//   output    u = clamp(kp e + ki I + kd D, -output_limit, +output_limit)
// The Python tuning (snaphover.tuning) simulates exactly this law in linear form, so the gains
// it finds are the gains this class runs.
#pragma once

#include <limits>

namespace snaphover {

struct PidGains {
  double kp = 0.0;  ///< proportional gain
  double ki = 0.0;  ///< integral gain (per second)
  double kd = 0.0;  ///< derivative gain (seconds)
  double tau_d = 0.0;  ///< derivative low-pass time constant, s (0: unfiltered)
  /// Largest |ki * integral| the integrator may contribute (output units); infinity: no clamp.
  double integral_limit = std::numeric_limits<double>::infinity();
  /// Symmetric output limit |u| <= output_limit (output units); infinity: unlimited.
  double output_limit = std::numeric_limits<double>::infinity();

  /// Throws std::invalid_argument naming the field (prefixed by `name`) if any value is
  /// NaN or negative (kp, ki, kd, tau_d finite; the two limits may be +infinity).
  void validate(const char* name = "PidGains") const;

  /// f(name, member) for every field, in order: the one list of them (bindings, JSON).
  template <typename F>
  static void for_each_field(F&& f) {
    f("kp", &PidGains::kp);
    f("ki", &PidGains::ki);
    f("kd", &PidGains::kd);
    f("tau_d", &PidGains::tau_d);
    f("integral_limit", &PidGains::integral_limit);
    f("output_limit", &PidGains::output_limit);
  }
};

class Pid {
 public:
  explicit Pid(const PidGains& gains = PidGains{});

  /// One step with the derivative taken from successive errors.
  double update(double error, double dt);
  /// One step with a measured error rate (d error / dt) as the derivative input, e.g. minus
  /// the gyro rate for an attitude loop or minus the velocity for a position loop.
  double update(double error, double error_rate, double dt);

  /// Clears the integrator, the derivative filter and the error history.
  void reset();
  /// Clears only the integrator (e.g. when position feedback is switched on).
  void reset_integral() { integral_ = 0.0; }

  const PidGains& gains() const { return gains_; }
  void set_gains(const PidGains& gains);
  double integral() const { return integral_; }
  double filtered_rate() const { return rate_; }
  double last_output() const { return output_; }
  /// Whether the last output was clipped by output_limit.
  bool saturated() const { return saturated_; }

 private:
  double step(double error, double error_rate, double dt);

  PidGains gains_;
  double integral_ = 0.0;
  double rate_ = 0.0;
  double previous_error_ = 0.0;
  bool has_previous_ = false;
  double output_ = 0.0;
  bool saturated_ = false;
};

}  // namespace snaphover
