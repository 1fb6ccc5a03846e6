#include "model/trim.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "common/check.hpp"
#include "model/actuators.hpp"
#include "model/drivetrain.hpp"
#include "model/dynamics.hpp"
#include "model/ground.hpp"
#include "model/rotor.hpp"

namespace snaphover {

namespace {
constexpr int kTrimUnknowns = 8;  // Omega, Y_tr, phi, theta, a, b, d_lon, d_lat
using TrimVector = Eigen::Matrix<double, kTrimUnknowns, 1>;
}  // namespace

Trim trim_hover(const HelicopterParams& params, double height, double yaw, const Eigen::Vector3d& wind_ned) {
  params.validate();
  require_finite(height, "height");
  require_finite(yaw, "yaw");
  if (!wind_ned.allFinite()) fail("wind_ned must be finite");
  if (!params.aerodynamics) fail("trim_hover needs aerodynamics = true");
  if (!(params.gravity > 0.0)) fail("trim_hover needs gravity > 0, got ", params.gravity);
  const double reach = skid_reach(params);
  if (params.ground_contact && !(height > reach))
    fail("height must keep the skids clear of the ground (> ", reach, " m), got ", height);

  // Start from the calm hover at zero advance ratio: its inflow and rotor speed.
  const RotorConstants constants(params);
  const double ct_hover = constants.hover_thrust_coefficient;
  if (!(ct_hover > 0.0)) fail("blade_pitch gives no hover thrust (C_T = ", ct_hover, ")");

  double inflow = constants.hover_inflow;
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
  auto steady = [&](const ContinuousState& x, const Eigen::Vector4d& u, double& warm, ContinuousState& xdot,
                    RotorOutputs* out = nullptr) {
    continuous_dynamics(params, constants, x, u, wind_ned, warm, xdot, out, ShaftTorque::Steady);
  };
  auto residual = [&](const TrimVector& z) {
    ContinuousState x, xdot;
    Eigen::Vector4d u;
    assemble(z, x, u);
    double warm = inflow;
    steady(x, u, warm, xdot);
    TrimVector r;
    r << xdot[kU], xdot[kV], xdot[kW], xdot[kP], xdot[kQ], xdot[kR], xdot[kFlapA], xdot[kFlapB];
    return r;
  };

  TrimVector z = TrimVector::Zero();
  z[0] = constants.hover_rotor_speed;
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
    steady(x, u, inflow, xdot);
  }

  Trim trim;
  trim.wind_ned = wind_ned;
  trim.iterations = iterations;
  ContinuousState x, xdot;
  Eigen::Vector4d u;
  assemble(z, x, u);
  if (params.drivetrain == Drivetrain::DcMotor) {
    // The steady state above has the fuselage feeling Q_mr, i.e. Q_m = Q_mr: the voltage that
    // holds it, and the ESC command that gives that voltage. In calm air Omega_c = Omega.
    RotorOutputs out;
    double warm = inflow;
    steady(x, u, warm, xdot, &out);
    const double voltage = steady_motor_voltage(params, constants, x[kOmega], out.torque);
    if (!(voltage > 0.0 && voltage <= params.battery_voltage))
      fail("trim_hover: the hover needs a motor voltage of ", voltage, " V, outside [0, battery_voltage = ",
           params.battery_voltage, " V]");
    u[2] = esc_command(params, constants, voltage);
  }
  continuous_dynamics(params, constants, x, u, wind_ned, inflow, xdot);
  trim.residual = xdot.cwiseAbs().maxCoeff();
  if (!(trim.residual < 1e-8))
    throw std::runtime_error("trim_hover did not converge: residual " + std::to_string(trim.residual));
  trim.state.position_ned = x.segment<3>(kX);
  trim.state.euler = x.segment<3>(kPhi);
  trim.state.flap_a = x[kFlapA];
  trim.state.flap_b = x[kFlapB];
  trim.state.rotor_speed = x[kOmega];
  trim.state.tail_thrust = x[kTail];
  trim.controls = Controls::from_vector(u);
  trim.state.servo = trim.controls;
  const Eigen::Vector4d lower = servo_lower_limits(params), upper = servo_upper_limits(params);
  for (int i = 0; i < kNumInputs; ++i)
    if (u[i] < lower[i] || u[i] > upper[i])
      fail("trim_hover: the trim ", kInputNames[i], " = ", u[i], " lies outside the servo limits [", lower[i], ", ",
           upper[i], "]");
  return trim;
}

Linearization linearize(const HelicopterParams& params, const Trim& trim) {
  params.validate();
  const ContinuousState x0 = continuous_state(trim.state);
  if (!x0.allFinite()) fail("linearize: the trim state must be finite");
  const RotorConstants constants(params);
  const Eigen::Vector4d u0 = trim.state.servo.vector();
  auto f = [&](const ContinuousState& x, const Eigen::Vector4d& u, double& inflow, ContinuousState& xdot) {
    continuous_dynamics(params, constants, x, u, trim.wind_ned, inflow, xdot);
  };
  // Converge the inflow at the trim once: every perturbed evaluation starts from it.
  double inflow0 = kInflowWarmStart;
  ContinuousState f0;
  f(x0, u0, inflow0, f0);

  Linearization lin;
  ContinuousState fp, fm;
  for (int j = 0; j < kNumContinuous; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(x0[j]));
    ContinuousState xp = x0, xm = x0;
    xp[j] += h;
    xm[j] -= h;
    double ip = inflow0, im = inflow0;
    f(xp, u0, ip, fp);
    f(xm, u0, im, fm);
    lin.A.col(j) = (fp - fm) / (2.0 * h);
  }
  for (int j = 0; j < kNumInputs; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(u0[j]));
    Eigen::Vector4d up = u0, um = u0;
    up[j] += h;
    um[j] -= h;
    double ip = inflow0, im = inflow0;
    f(x0, up, ip, fp);
    f(x0, um, im, fm);
    lin.B.col(j) = (fp - fm) / (2.0 * h);
  }
  return lin;
}

}  // namespace snaphover
