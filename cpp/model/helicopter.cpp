#include "model/helicopter.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/check.hpp"
#include "model/ground.hpp"

namespace snaphover {

namespace {
// The dynamics step, checked before anything is derived from it.
double checked_dt(double dt) {
  require_positive(dt, "dt");
  if (dt > 0.05) fail("dt must be at most 0.05 s, got ", dt);
  return dt;
}
}  // namespace

Helicopter::Helicopter(const HelicopterParams& params, double dt)
    : params_((params.validate(), params)),
      constants_(params),
      dt_(checked_dt(dt)),
      delay_line_(params_, dt_),
      servos_(params_, dt_) {
  reset(resting_on_ground(), Controls());
}

HelicopterState Helicopter::resting_on_ground() const { return snaphover::resting_on_ground(params_); }

void Helicopter::assign(const Helicopter& other) {
  if (&other == this) return;
  BusyGuard guard(busy_, "Helicopter", "assign()");
  other.busy_.check("Helicopter", "copying it");
  *this = other;  // BusyFlag's assignment keeps this object's flag (held by the guard)
}

void Helicopter::reset(const HelicopterState& s, const Controls& fill) {
  BusyGuard guard(busy_, "Helicopter", "reset()");
  auto finite3 = [](const Eigen::Vector3d& v, const char* name) {
    for (int i = 0; i < 3; ++i) require_finite(v[i], name);
  };
  finite3(s.position_ned, "state.position_ned");
  finite3(s.velocity_body, "state.velocity_body");
  finite3(s.euler, "state.euler");
  finite3(s.rates_body, "state.rates_body");
  require_finite(s.flap_a, "state.flap_a");
  require_finite(s.flap_b, "state.flap_b");
  require_non_negative(s.rotor_speed, "state.rotor_speed");
  require_finite(s.tail_thrust, "state.tail_thrust");
  const Eigen::Vector4d servo = s.servo.vector(), f = fill.vector();
  const Eigen::Vector4d& lower = servos_.lower();
  const Eigen::Vector4d& upper = servos_.upper();
  for (int i = 0; i < kNumInputs; ++i) {
    const std::string servo_name = std::string("state.servo.") + kInputNames[i];
    const std::string fill_name = std::string("delay_fill.") + kInputNames[i];
    require_finite(servo[i], servo_name.c_str());
    require_finite(f[i], fill_name.c_str());
    if (servo[i] < lower[i] || servo[i] > upper[i])
      fail(servo_name, " must lie within the servo limits [", lower[i], ", ", upper[i], "], got ", servo[i]);
  }
  x_ = continuous_state(s);
  servo_ = servo;
  delay_line_.fill(f);
  steps_ = 0;
  wind_.setZero();
  inflow_ = kInflowWarmStart;
  ContinuousState scratch;
  derivatives(x_, servo_, wind_, inflow_, scratch);  // converge the warm start once
}

void Helicopter::derivatives(const ContinuousState& x, const Eigen::Vector4d& u,
                             const Eigen::Vector3d& wind_ned, double& inflow, ContinuousState& xdot,
                             RotorOutputs* out) const {
  continuous_dynamics(params_, constants_, x, u, wind_ned, inflow, xdot, out);
}

ContinuousState Helicopter::derivatives(const ContinuousState& x, const Eigen::Vector4d& u,
                                        const Eigen::Vector3d& wind_ned) const {
  ContinuousState xdot;
  double inflow = kInflowWarmStart;
  derivatives(x, u, wind_ned, inflow, xdot);
  return xdot;
}

bool Helicopter::on_ground() const {
  busy_.check("Helicopter", "on_ground()");
  return skids_on_ground(params_, x_);
}

bool Helicopter::step(const Controls& command, const Eigen::Vector3d& wind_ned) {
  BusyGuard guard(busy_, "Helicopter", "step()");
  return advance(command, wind_ned);
}

bool Helicopter::advance(const Controls& command, const Eigen::Vector3d& wind_ned) {
  if (!std::isfinite(command.d_lon)) fail("command.d_lon must be finite, got ", command.d_lon);
  if (!std::isfinite(command.d_lat)) fail("command.d_lat must be finite, got ", command.d_lat);
  if (!std::isfinite(command.rotor_speed)) fail("command.rotor_speed must be finite, got ", command.rotor_speed);
  if (!std::isfinite(command.tail_thrust)) fail("command.tail_thrust must be finite, got ", command.tail_thrust);
  if (!wind_ned.allFinite()) fail("wind_ned must be finite, got (", wind_ned[0], ", ", wind_ned[1], ", ", wind_ned[2], ")");

  const Eigen::Vector4d delayed = delay_line_.push(command.vector());
  const Eigen::Vector4d servo_next = servos_.step(servo_, delayed);
  const Eigen::Vector4d servo_mid = 0.5 * (servo_ + servo_next);

  const double h = dt_;
  ContinuousState k1, k2, k3, k4;
  derivatives(x_, servo_, wind_ned, inflow_, k1);
  derivatives(x_ + 0.5 * h * k1, servo_mid, wind_ned, inflow_, k2);
  derivatives(x_ + 0.5 * h * k2, servo_mid, wind_ned, inflow_, k3);
  derivatives(x_ + h * k3, servo_next, wind_ned, inflow_, k4);
  x_ += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  servo_ = servo_next;
  wind_ = wind_ned;
  ++steps_;
  return finite_unchecked();
}

namespace {
// The stride (in rows) of a run() input: 0 for one row for all steps, 1 for one row per step.
std::ptrdiff_t step_stride(const Helicopter::StepInput& in, int n, long cols, const char* name) {
  const bool once = in.one_dimensional ? in.cols == cols : (in.rows == 1 && in.cols == cols);
  const bool per_step = !in.one_dimensional && in.rows == n && in.cols == cols;
  if (per_step) return 1;
  if (once) return 0;
  const std::string got = in.one_dimensional ? "(" + std::to_string(in.cols) + ",)"
                                             : "(" + std::to_string(in.rows) + ", " + std::to_string(in.cols) + ")";
  fail(name, " must have shape (", cols, ",) or (n, ", cols, ") = (", n, ", ", cols, "); got ", got);
}
}  // namespace

int Helicopter::run(int n, const StepInput& commands, const StepInput& winds, double* history) {
  if (n < 0) fail("n must be non-negative, got ", n);
  const std::ptrdiff_t command_stride = step_stride(commands, n, kNumInputs, "controls");
  const std::ptrdiff_t wind_stride = winds.data ? step_stride(winds, n, 3, "wind_ned") : 0;
  return run(n, commands.data, command_stride, winds.data, wind_stride, history);
}

int Helicopter::run(int n, const double* commands, std::ptrdiff_t command_stride, const double* winds,
                    std::ptrdiff_t wind_stride, double* history) {
  BusyGuard guard(busy_, "Helicopter", "run()");
  if (n < 0) fail("n must be non-negative, got ", n);
  // Check every input before moving, so bad input never leaves a half-advanced state.
  for (int k = 0; k < (command_stride ? n : std::min(n, 1)); ++k)
    for (int i = 0; i < kNumInputs; ++i)
      if (!std::isfinite(commands[k * command_stride * kNumInputs + i]))
        fail("controls[", k, "].", kInputNames[i], " must be finite, got ", commands[k * command_stride * kNumInputs + i]);
  if (winds)
    for (int k = 0; k < (wind_stride ? n : std::min(n, 1)); ++k)
      for (int i = 0; i < 3; ++i)
        if (!std::isfinite(winds[k * wind_stride * 3 + i]))
          fail("wind_ned[", k, "][", i, "] must be finite, got ", winds[k * wind_stride * 3 + i]);
  if (history) record_unchecked(history);
  for (int k = 0; k < n; ++k) {
    const double* c = commands + k * command_stride * kNumInputs;
    const Controls command{c[0], c[1], c[2], c[3]};
    const Eigen::Vector3d wind = winds ? Eigen::Vector3d(winds[k * wind_stride * 3], winds[k * wind_stride * 3 + 1],
                                                         winds[k * wind_stride * 3 + 2])
                                       : Eigen::Vector3d::Zero();
    const bool finite = advance(command, wind);
    if (history) record_unchecked(history + static_cast<std::ptrdiff_t>(k + 1) * kNumRecorded);
    if (!finite) return k + 1;
  }
  return n;
}

HelicopterState Helicopter::state() const {
  busy_.check("Helicopter", "state");
  HelicopterState s;
  s.position_ned = x_.segment<3>(kX);
  s.velocity_body = x_.segment<3>(kU);
  s.euler = x_.segment<3>(kPhi);
  s.rates_body = x_.segment<3>(kP);
  s.flap_a = x_[kFlapA];
  s.flap_b = x_[kFlapB];
  s.rotor_speed = x_[kOmega];
  s.tail_thrust = x_[kTail];
  s.servo = Controls::from_vector(servo_);
  return s;
}

void Helicopter::record(double* row) const {
  busy_.check("Helicopter", "record()");
  record_unchecked(row);
}

void Helicopter::record_unchecked(double* row) const {
  for (int i = 0; i < kNumContinuous; ++i) row[i] = x_[i];
  for (int i = 0; i < kNumInputs; ++i) row[kNumContinuous + i] = servo_[i];
}

bool Helicopter::state_is_finite() const {
  busy_.check("Helicopter", "state_is_finite()");
  return finite_unchecked();
}

RotorOutputs Helicopter::rotor_outputs() const { return rotor_outputs(wind_); }

RotorOutputs Helicopter::rotor_outputs(const Eigen::Vector3d& wind_ned) const {
  busy_.check("Helicopter", "rotor_outputs()");
  RotorOutputs out;
  ContinuousState xdot;
  double inflow = inflow_;
  derivatives(x_, servo_, wind_ned, inflow, xdot, &out);
  return out;
}

Eigen::Vector3d Helicopter::specific_force_body() const { return rotor_outputs().force / params_.mass; }

Eigen::Vector3d Helicopter::specific_force_body(const Eigen::Vector3d& wind_ned) const {
  return rotor_outputs(wind_ned).force / params_.mass;
}

Trim Helicopter::trim_hover(double height, double yaw, const Eigen::Vector3d& wind_ned) const {
  return snaphover::trim_hover(params_, height, yaw, wind_ned);
}

Linearization Helicopter::linearize(const Trim& trim) const { return snaphover::linearize(params_, trim); }

}  // namespace snaphover
