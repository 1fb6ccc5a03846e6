#include "model/helicopter.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "common/check.hpp"
#include "common/rotation.hpp"

namespace snaphover {

const std::array<const char*, kNumRecorded> kStateNames = {
    "x", "y", "z", "u", "v", "w", "phi", "theta", "psi", "p", "q", "r", "a", "b",
    "rotor_speed", "tail_thrust", "servo_d_lon", "servo_d_lat", "servo_rotor_speed",
    "servo_tail_thrust"};
const std::array<const char*, kNumInputs> kInputNames = {"d_lon", "d_lat", "rotor_speed", "tail_thrust"};

// ---------------------------------------------------------------------------------------------
// Inflow. The momentum/blade-element balance is written without divisions,
//   g(l) = 2 l sqrt(mu^2 + (l - mu_z)^2) - c0 - c1 (mu_z - l) = 0,
// so it stays smooth through hover. g(0) < 0 whenever the blades produce positive thrust at
// zero inflow and g grows without bound, so a root l > 0 is bracketed; if g(0) >= 0 (strong
// climb, windmill) there is no induced inflow and l = 0.
double solve_inflow(double mu, double mu_z, double c0, double c1, double guess) {
  auto g = [&](double l, double& slope) {
    const double d = l - mu_z;
    const double s = std::sqrt(mu * mu + d * d);
    slope = 2.0 * s + (s > 0.0 ? 2.0 * l * d / s : 0.0) + c1;
    return 2.0 * l * s - c0 - c1 * (mu_z - l);
  };
  const double g0 = -c0 - c1 * mu_z;
  if (!(g0 < 0.0)) return 0.0;
  // Fast path: Newton from the warm start. Quadratic convergence: once the step is below
  // 1e-9 relative, the remaining error is ~1e-18 relative.
  double l = (std::isfinite(guess) && guess > 0.0) ? guess : std::sqrt(std::max(c0, 1e-12) / 2.0);
  for (int i = 0; i < 6; ++i) {
    // g and g' with a single division: step = g / g' = g s / (s g').
    const double d = l - mu_z;
    const double s = std::sqrt(mu * mu + d * d);
    const double value = 2.0 * l * s - c0 - c1 * (mu_z - l);
    const double s_slope = 2.0 * s * s + 2.0 * l * d + c1 * s;
    if (!(s > 0.0) || !(s_slope > 0.0)) break;
    const double step = value * s / s_slope;
    const double next = l - step;
    if (!(next > 0.0)) break;
    l = next;
    if (std::abs(step) <= 1e-9 * l + 1e-15) return l;
  }
  // Safe path: bracket [0, hi] and Newton steps that stay inside it, else bisection.
  double lo = 0.0, hi = std::max(0.01, std::isfinite(l) ? std::abs(l) : 0.01);
  double slope;
  for (int i = 0; i < 80 && !(g(hi, slope) > 0.0); ++i) hi *= 2.0;
  l = 0.5 * (lo + hi);
  for (int i = 0; i < 200; ++i) {
    const double value = g(l, slope);
    if (value < 0.0) lo = l; else hi = l;
    double next = l - value / slope;
    if (!(slope > 0.0) || !(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - l) <= 1e-12 * next + 1e-16 || hi - lo <= 1e-15 * hi) return next;
    l = next;
  }
  return l;
}

// ---------------------------------------------------------------------------------------------
Helicopter::Helicopter(const HelicopterParams& params, double dt)
    : params_((params.validate(), params)), constants_(params), dt_(dt) {
  require_positive(dt, "dt");
  if (dt > 0.05) fail("dt must be at most 0.05 s, got ", dt);
  // The delay line holds whole steps: refuse a delay it cannot represent rather than round it.
  const double delay = params_.servo_delay / dt_;
  delay_steps_ = static_cast<int>(std::lround(delay));
  if (std::abs(delay - delay_steps_) > 1e-6 * std::max(1.0, delay))
    fail("servo_delay (", params_.servo_delay, " s) must be a whole number of steps of dt = ", dt_,
         " s (nearest: ", delay_steps_ * dt_, " s)");
  servo_decay_ = std::exp(-dt_ / params_.servo_tau);
  lower_ << -params_.cyclic_limit, -params_.cyclic_limit, params_.rotor_speed_min, -params_.tail_thrust_limit;
  upper_ << params_.cyclic_limit, params_.cyclic_limit, params_.rotor_speed_max, params_.tail_thrust_limit;
  rate_step_ << params_.cyclic_rate_limit * dt_, params_.cyclic_rate_limit * dt_,
      params_.rotor_speed_rate_limit * dt_, params_.tail_thrust_rate_limit * dt_;
  skid_reach_ = std::sqrt(params_.skid_half_length * params_.skid_half_length +
                          params_.skid_half_width * params_.skid_half_width + params_.skid_height * params_.skid_height);
  delay_line_.assign(static_cast<std::size_t>(delay_steps_), Eigen::Vector4d::Zero());
  reset(resting_on_ground(), Controls());
}

HelicopterState Helicopter::resting_on_ground() const {
  HelicopterState s;
  // Level on the skids, each spring compressed by its share of the weight (when in contact).
  const double sink = (params_.ground_contact && params_.ground_stiffness > 0.0)
                          ? params_.mass * params_.gravity / params_.ground_stiffness
                          : 0.0;
  s.position = Eigen::Vector3d(0.0, 0.0, -(params_.skid_height - sink));
  s.servo.rotor_speed = std::max(0.0, params_.rotor_speed_min);
  return s;
}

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
  finite3(s.position, "state.position");
  finite3(s.velocity, "state.velocity");
  finite3(s.euler, "state.euler");
  finite3(s.rates, "state.rates");
  require_finite(s.flap_a, "state.flap_a");
  require_finite(s.flap_b, "state.flap_b");
  require_non_negative(s.rotor_speed, "state.rotor_speed");
  require_finite(s.tail_thrust, "state.tail_thrust");
  const Eigen::Vector4d servo = s.servo.vector(), f = fill.vector();
  for (int i = 0; i < kNumInputs; ++i) {
    const std::string servo_name = std::string("state.servo.") + kInputNames[i];
    const std::string fill_name = std::string("delay_fill.") + kInputNames[i];
    require_finite(servo[i], servo_name.c_str());
    require_finite(f[i], fill_name.c_str());
    if (servo[i] < lower_[i] || servo[i] > upper_[i])
      fail(servo_name, " must lie within the servo limits [", lower_[i], ", ", upper_[i], "], got ", servo[i]);
  }
  x_ << s.position, s.velocity, s.euler, s.rates, s.flap_a, s.flap_b, s.rotor_speed, s.tail_thrust;
  servo_ = servo;
  std::fill(delay_line_.begin(), delay_line_.end(), f);
  delay_head_ = 0;
  steps_ = 0;
  wind_.setZero();
  inflow_ = kInflowWarmStart;
  ContinuousState scratch;
  derivatives(x_, servo_, wind_, inflow_, scratch);  // converge the warm start once
}

double Helicopter::esc_voltage(double command) const {
  const double k = params_.motor_constant;
  const double v = k * command + constants_.motor_resistance * constants_.hover_torque_per_speed2 * command * command / k;
  return std::min(std::max(v, 0.0), params_.battery_voltage);
}

void Helicopter::derivatives(const ContinuousState& x, const Eigen::Vector4d& u,
                             const Eigen::Vector3d& wind_ned, double& inflow, ContinuousState& xdot,
                             RotorOutputs* out) const {
  derivatives_impl(x, u, wind_ned, inflow, xdot, out, false);
}

void Helicopter::derivatives_impl(const ContinuousState& x, const Eigen::Vector4d& u,
                                  const Eigen::Vector3d& wind_ned, double& inflow, ContinuousState& xdot,
                                  RotorOutputs* out, bool steady_shaft) const {
  const HelicopterParams& P = params_;
  const bool motor = P.drivetrain == Drivetrain::DcMotor;
  const double sphi = std::sin(x[kPhi]), cphi = std::cos(x[kPhi]);
  const double sth = std::sin(x[kTheta]), cth = std::cos(x[kTheta]);
  const double spsi = std::sin(x[kPsi]), cpsi = std::cos(x[kPsi]);
  // Body -> NED, R = Rz(psi) Ry(theta) Rx(phi).
  const Eigen::Matrix3d R = body_to_ned(x.segment<3>(kPhi));
  const Eigen::Vector3d vel(x[kU], x[kV], x[kW]);
  const Eigen::Vector3d air = vel - R.transpose() * wind_ned;  // air-relative, body axes
  const double p = x[kP], q = x[kQ], r = x[kR];
  const double a = x[kFlapA], b = x[kFlapB], omega = x[kOmega], tail = x[kTail];

  Eigen::Vector3d F = Eigen::Vector3d::Zero(), Mom = Eigen::Vector3d::Zero();
  double a_dot = 0.0, b_dot = 0.0;
  // DC motor: the torque it puts on the shaft, and its reaction on the fuselage.
  double voltage = std::numeric_limits<double>::quiet_NaN(), motor_torque = 0.0;
  if (motor) {
    voltage = esc_voltage(u[2]);
    motor_torque = P.motor_constant * (voltage - P.motor_constant * omega) / constants_.motor_resistance;
  }
  double rotor_torque = 0.0;  // Q_mr
  if (P.aerodynamics) {
    const double Rr = P.rotor_radius;
    double thrust = 0.0, torque = 0.0, ct = 0.0, lambda = 0.0;
    const double tip_speed = omega * Rr;
    if (tip_speed > 1e-6) {
      const double mu = std::sqrt(air[0] * air[0] + air[1] * air[1]) / tip_speed;  // (hypot is slow)
      const double mu_z = air[2] / tip_speed;  // positive descending
      const double c0 = 0.5 * constants_.a_sigma * P.blade_pitch * (1.0 / 3.0 + 0.5 * mu * mu);
      const double c1 = 0.25 * constants_.a_sigma;
      lambda = solve_inflow(mu, mu_z, c0, c1, inflow);
      inflow = lambda;
      ct = c0 + c1 * (mu_z - lambda);
      const double dynamic = constants_.thrust_scale * omega * omega;  // rho pi R^2 (Omega R)^2
      thrust = ct * dynamic;
      const double cq = ct * (lambda - mu_z) +
                        constants_.solidity * P.profile_drag / 8.0 * (1.0 + 7.0 / 3.0 * mu * mu);
      torque = cq * dynamic * Rr;
    }
    // Flapping (paper eq 1): 1/tau_mr = gamma Omega / 16 and Au / tau_mr, written so that both
    // stay finite as Omega -> 0.
    const double inv_tau = constants_.lock_number * omega / 16.0;
    const double au_over_tau = constants_.lock_number / (8.0 * Rr) *
                               (8.0 * ct / constants_.a_sigma + std::sqrt(std::max(ct, 0.0) / 2.0));
    a_dot = -q - a * inv_tau + au_over_tau * air[0] + P.flap_lon_gain * inv_tau * u[0];
    b_dot = -p - b * inv_tau - au_over_tau * air[1] + P.flap_lat_gain * inv_tau * u[1];
    // Thrust along the TPP normal, applied at the hub h_mr above the CG; the moment is that
    // force's lever arm (h T sin, equal to SPEC's T h b to first order) plus the hub spring.
    const double sa = std::sin(a), ca = std::cos(a), sb = std::sin(b), cb = std::cos(b);
    const double shaft = (motor && !steady_shaft) ? motor_torque : torque;
    F << -thrust * sa, thrust * sb + tail, -thrust * ca * cb;
    Mom << P.hub_height * thrust * sb + P.hub_stiffness * b + P.tail_height * tail,
        P.hub_height * thrust * sa + P.hub_stiffness * a,
        shaft - P.tail_arm * tail;
    rotor_torque = torque;
    if (out) {
      out->thrust = thrust;
      out->torque = torque;
      out->inflow = lambda;
      out->thrust_coefficient = ct;
      out->flap_tau = inv_tau > 0.0 ? 1.0 / inv_tau : std::numeric_limits<double>::infinity();
      out->blowback = inv_tau > 0.0 ? au_over_tau / inv_tau : 0.0;
    }
  }
  // Without aerodynamics the motor still turns the rotor against the fuselage.
  if (!P.aerodynamics && motor && !steady_shaft) Mom[2] = motor_torque;
  if (P.ground_contact) add_ground_contact(x, R, F, Mom);
  if (out) {
    out->force = F;
    out->moment = Mom;
    out->shaft_torque = (motor && !steady_shaft) ? motor_torque : rotor_torque;
    out->motor_voltage = voltage;
    out->motor_current = motor ? (voltage - P.motor_constant * omega) / constants_.motor_resistance
                               : std::numeric_limits<double>::quiet_NaN();
  }

  const double g = P.gravity, m = P.mass;
  xdot.segment<3>(kX) = R * vel;
  xdot[kU] = r * vel[1] - q * vel[2] - g * sth + F[0] / m;
  xdot[kV] = p * vel[2] - r * vel[0] + g * cth * sphi + F[1] / m;
  xdot[kW] = q * vel[0] - p * vel[1] + g * cth * cphi + F[2] / m;
  const double tth = sth / cth;
  xdot[kPhi] = p + (q * sphi + r * cphi) * tth;
  xdot[kTheta] = q * cphi - r * sphi;
  xdot[kPsi] = (q * sphi + r * cphi) / cth;
  xdot[kP] = ((P.iyy - P.izz) * q * r + Mom[0]) / P.ixx;
  xdot[kQ] = ((P.izz - P.ixx) * p * r + Mom[1]) / P.iyy;
  xdot[kR] = ((P.ixx - P.iyy) * p * q + Mom[2]) / P.izz;
  xdot[kFlapA] = a_dot;
  xdot[kFlapB] = b_dot;
  if (motor && !steady_shaft)
    xdot[kOmega] = xdot[kR] + (motor_torque - rotor_torque) / P.rotor_inertia;  // I_r (Omega' - r') = Q_m - Q_mr
  else
    xdot[kOmega] = (u[2] - omega) / P.rotor_speed_tau;
  xdot[kTail] = (u[3] - tail) / P.tail_rotor_tau;
}

void Helicopter::add_ground_contact(const ContinuousState& x, const Eigen::Matrix3d& R, Eigen::Vector3d& force,
                                    Eigen::Vector3d& moment) const {
  const HelicopterParams& P = params_;
  // Cheap exit in flight: no skid point can reach below the CG by more than its distance.
  if (x[kZ] + skid_reach_ < 0.0) return;
  const Eigen::Vector3d vel(x[kU], x[kV], x[kW]), omega(x[kP], x[kQ], x[kR]);
  const double k = 0.25 * P.ground_stiffness, c = 0.25 * P.ground_damping, cf = 0.25 * P.ground_friction;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d r((i & 1) ? P.skid_half_length : -P.skid_half_length,
                            (i & 2) ? P.skid_half_width : -P.skid_half_width, P.skid_height);
    const double depth = x[kZ] + R.row(2).dot(r);  // NED z of the point: > 0 below ground
    if (depth <= 0.0) continue;
    const Eigen::Vector3d v_ned = R * (vel + omega.cross(r));
    const double normal = std::max(0.0, k * depth + c * v_ned[2]);
    Eigen::Vector3d f_ned(-cf * v_ned[0], -cf * v_ned[1], -normal);
    const double horizontal = std::sqrt(f_ned[0] * f_ned[0] + f_ned[1] * f_ned[1]);
    const double cap = P.ground_friction_coefficient * normal;
    if (horizontal > cap) {
      f_ned[0] *= cap / horizontal;
      f_ned[1] *= cap / horizontal;
    }
    const Eigen::Vector3d f_body = R.transpose() * f_ned;
    force += f_body;
    moment += r.cross(f_body);
  }
}

bool Helicopter::on_ground() const {
  busy_.check("Helicopter", "on_ground()");
  if (!params_.ground_contact) return false;
  // A skid point at or below the ground plane.
  const double sphi = std::sin(x_[kPhi]), cphi = std::cos(x_[kPhi]);
  const double sth = std::sin(x_[kTheta]), cth = std::cos(x_[kTheta]);
  const Eigen::RowVector3d row2(-sth, sphi * cth, cphi * cth);  // last row of body -> NED
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d r((i & 1) ? params_.skid_half_length : -params_.skid_half_length,
                            (i & 2) ? params_.skid_half_width : -params_.skid_half_width, params_.skid_height);
    if (x_[kZ] + row2.dot(r) >= 0.0) return true;
  }
  return false;
}

Eigen::Vector4d Helicopter::servo_update(const Eigen::Vector4d& delayed) const {
  // Exact discretisation of 1/(tau_a s + 1) for a command held over the step, towards the
  // command clamped to the position limits; then the rate limit.
  const Eigen::Vector4d target = delayed.cwiseMax(lower_).cwiseMin(upper_);
  const Eigen::Vector4d lagged = target + (servo_ - target) * servo_decay_;
  const Eigen::Vector4d change = (lagged - servo_).cwiseMax(-rate_step_).cwiseMin(rate_step_);
  return (servo_ + change).cwiseMax(lower_).cwiseMin(upper_);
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

  const Eigen::Vector4d cmd = command.vector();
  Eigen::Vector4d delayed = cmd;
  if (delay_steps_ > 0) {
    delayed = delay_line_[delay_head_];
    delay_line_[delay_head_] = cmd;
    if (++delay_head_ == delay_line_.size()) delay_head_ = 0;
    if (!params_.delay_rotor_and_tail) delayed.tail<2>() = cmd.tail<2>();
  }
  const Eigen::Vector4d servo_next = servo_update(delayed);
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
  s.position = x_.segment<3>(kX);
  s.velocity = x_.segment<3>(kU);
  s.euler = x_.segment<3>(kPhi);
  s.rates = x_.segment<3>(kP);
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

// ---------------------------------------------------------------------------------------------
namespace {
constexpr int kTrimUnknowns = 8;  // Omega, Y_tr, phi, theta, a, b, d_lon, d_lat
using TrimVector = Eigen::Matrix<double, kTrimUnknowns, 1>;
}  // namespace

Trim Helicopter::trim_hover(double height, double yaw, const Eigen::Vector3d& wind_ned) const {
  require_finite(height, "height");
  require_finite(yaw, "yaw");
  if (!wind_ned.allFinite()) fail("wind_ned must be finite");
  if (!params_.aerodynamics) fail("trim_hover needs aerodynamics = true");
  if (!(params_.gravity > 0.0)) fail("trim_hover needs gravity > 0, got ", params_.gravity);
  if (params_.ground_contact && !(height > skid_reach_))
    fail("height must keep the skids clear of the ground (> ", skid_reach_, " m), got ", height);

  // Initial rotor speed from the hover thrust coefficient at zero advance ratio.
  const double c0 = constants_.a_sigma * params_.blade_pitch / 6.0, c1 = 0.25 * constants_.a_sigma;
  const double lambda_hover = solve_inflow(0.0, 0.0, c0, c1, kInflowWarmStart);
  const double ct_hover = c0 - c1 * lambda_hover;
  if (!(ct_hover > 0.0)) fail("blade_pitch gives no hover thrust (C_T = ", ct_hover, ")");

  double inflow = lambda_hover;
  auto assemble = [&](const TrimVector& z, ContinuousState& x, Eigen::Vector4d& u) {
    x.setZero();
    x[kZ] = -height;
    x[kPhi] = z[2];
    x[kTheta] = z[3];
    x[kPsi] = yaw;
    x[kFlapA] = z[4];
    x[kFlapB] = z[5];
    x[kOmega] = z[0];
    x[kTail] = z[1];
    u << z[6], z[7], z[0], z[1];
  };
  auto residual = [&](const TrimVector& z) {
    ContinuousState x, xdot;
    Eigen::Vector4d u;
    assemble(z, x, u);
    double warm = inflow;
    derivatives_impl(x, u, wind_ned, warm, xdot, nullptr, true);
    TrimVector r;
    r << xdot[kU], xdot[kV], xdot[kW], xdot[kP], xdot[kQ], xdot[kR], xdot[kFlapA], xdot[kFlapB];
    return r;
  };

  TrimVector z = TrimVector::Zero();
  z[0] = std::sqrt(params_.mass * params_.gravity / (ct_hover * constants_.thrust_scale));
  TrimVector r = residual(z);
  int iterations = 0;
  for (; iterations < 60 && r.cwiseAbs().maxCoeff() > 1e-13; ++iterations) {
    Eigen::Matrix<double, kTrimUnknowns, kTrimUnknowns> J;
    for (int j = 0; j < kTrimUnknowns; ++j) {
      const double h = 1e-7 * std::max(1.0, std::abs(z[j]));
      TrimVector zp = z, zm = z;
      zp[j] += h;
      zm[j] -= h;
      J.col(j) = (residual(zp) - residual(zm)) / (2.0 * h);
    }
    TrimVector dz = J.colPivHouseholderQr().solve(-r);
    // Damp wild first steps (the angles must stay well inside +-90 deg).
    const double biggest_angle_step = dz.segment<6>(2).cwiseAbs().maxCoeff();
    if (biggest_angle_step > 0.3) dz *= 0.3 / biggest_angle_step;
    const TrimVector z_next = z + dz;
    if (!z_next.allFinite()) break;
    z = z_next;
    r = residual(z);
    // Keep the warm start of the inflow at the current iterate.
    ContinuousState x, xdot;
    Eigen::Vector4d u;
    assemble(z, x, u);
    derivatives_impl(x, u, wind_ned, inflow, xdot, nullptr, true);
  }

  Trim trim;
  trim.wind_ned = wind_ned;
  trim.iterations = iterations;
  ContinuousState x, xdot;
  Eigen::Vector4d u;
  assemble(z, x, u);
  if (params_.drivetrain == Drivetrain::DcMotor) {
    // The steady state above has the fuselage feeling Q_mr, i.e. Q_m = Q_mr. The ESC command
    // that gives it: V = k Omega + R_m Q_mr / k, and V = k Omega_c + (R_m q / k) Omega_c^2
    // (Q_hover = q Omega^2) solved for its positive root. In calm air Omega_c = Omega.
    RotorOutputs out;
    double warm = inflow;
    derivatives_impl(x, u, wind_ned, warm, xdot, &out, true);
    const double k = params_.motor_constant, rm = constants_.motor_resistance;
    const double voltage = k * x[kOmega] + rm * out.torque / k;
    if (!(voltage > 0.0 && voltage <= params_.battery_voltage))
      fail("trim_hover: the hover needs a motor voltage of ", voltage, " V, outside [0, battery_voltage = ",
           params_.battery_voltage, " V]");
    const double quad = rm * constants_.hover_torque_per_speed2 / k;
    u[2] = quad > 0.0 ? 2.0 * voltage / (k + std::sqrt(k * k + 4.0 * quad * voltage)) : voltage / k;
  }
  derivatives(x, u, wind_ned, inflow, xdot);
  trim.residual = xdot.cwiseAbs().maxCoeff();
  if (!(trim.residual < 1e-8))
    throw std::runtime_error("trim_hover did not converge: residual " + std::to_string(trim.residual));
  trim.state.position = x.segment<3>(kX);
  trim.state.euler = x.segment<3>(kPhi);
  trim.state.flap_a = x[kFlapA];
  trim.state.flap_b = x[kFlapB];
  trim.state.rotor_speed = x[kOmega];
  trim.state.tail_thrust = x[kTail];
  trim.controls = Controls::from_vector(u);
  trim.state.servo = trim.controls;
  for (int i = 0; i < kNumInputs; ++i)
    if (u[i] < lower_[i] || u[i] > upper_[i])
      fail("trim_hover: the trim ", kInputNames[i], " = ", u[i], " lies outside the servo limits [",
           lower_[i], ", ", upper_[i], "]");
  return trim;
}

Linearization Helicopter::linearize(const Trim& trim) const {
  ContinuousState x0;
  const HelicopterState& s = trim.state;
  x0 << s.position, s.velocity, s.euler, s.rates, s.flap_a, s.flap_b, s.rotor_speed, s.tail_thrust;
  if (!x0.allFinite()) fail("linearize: the trim state must be finite");
  const Eigen::Vector4d u0 = s.servo.vector();
  double inflow0 = kInflowWarmStart;
  ContinuousState f0;
  derivatives(x0, u0, trim.wind_ned, inflow0, f0);

  Linearization lin;
  ContinuousState fp, fm;
  for (int j = 0; j < kNumContinuous; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(x0[j]));
    ContinuousState xp = x0, xm = x0;
    xp[j] += h;
    xm[j] -= h;
    double ip = inflow0, im = inflow0;
    derivatives(xp, u0, trim.wind_ned, ip, fp);
    derivatives(xm, u0, trim.wind_ned, im, fm);
    lin.A.col(j) = (fp - fm) / (2.0 * h);
  }
  for (int j = 0; j < kNumInputs; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(u0[j]));
    Eigen::Vector4d up = u0, um = u0;
    up[j] += h;
    um[j] -= h;
    double ip = inflow0, im = inflow0;
    derivatives(x0, up, trim.wind_ned, ip, fp);
    derivatives(x0, um, trim.wind_ned, im, fm);
    lin.B.col(j) = (fp - fm) / (2.0 * h);
  }
  return lin;
}

ContinuousState Helicopter::derivatives(const ContinuousState& x, const Eigen::Vector4d& u,
                                        const Eigen::Vector3d& wind_ned) const {
  ContinuousState xdot;
  double inflow = kInflowWarmStart;
  derivatives(x, u, wind_ned, inflow, xdot);
  return xdot;
}

}  // namespace snaphover
