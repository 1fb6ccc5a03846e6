// The continuous dynamics xdot = f(x, u, wind) of the helicopter: the rotors (rotor.hpp), the
// drivetrain (drivetrain.hpp) and the ground (ground.hpp) give the force and moment on the
// rigid body (rigid_body.hpp); u are the servo outputs (the controls at the rotor).
#pragma once

#include <Eigen/Core>

#include "model/params.hpp"
#include "model/state.hpp"

namespace snaphover {

// Forces and moments of one evaluation (body axes), for telemetry and the accelerometer.
struct RotorOutputs {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   // aerodynamic + tail force, N
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();  // about the CG, N m
  double thrust = 0.0;        // main-rotor thrust T, N
  double torque = 0.0;        // main-rotor aerodynamic torque Q_mr, N m
  double shaft_torque = 0.0;  // the drivetrain's torque on the fuselage about body z, N m (the sign of Q_mr
                              // in N = Q_mr - l_tr Y_tr): the motor's reaction Q_m (dc_motor), Q_mr (ideal)
  double motor_voltage = 0.0; // the ESC's output V, V (NaN for the ideal drivetrain)
  double motor_current = 0.0; // (V - k Omega) / R_m, A (NaN for the ideal drivetrain)
  double inflow = 0.0;        // lambda0 (induced inflow ratio)
  double thrust_coefficient = 0.0;  // C_T
  double flap_tau = 0.0;      // tau_mr = 16/(gamma Omega), s (inf when Omega = 0)
  double blowback = 0.0;      // Au = da/du, rad/(m/s)
};

// How the fuselage feels the drivetrain in continuous_dynamics.
enum class ShaftTorque {
  Drivetrain,  // as the drivetrain says: the motor's reaction Q_m (dc_motor), Q_mr (ideal)
  // Q_mr and Omega' = (Omega_c - Omega) / tau, as in the ideal drivetrain: the steady state of
  // either drivetrain has Q_m = Q_mr, so the trim solves it this way.
  Steady,
};

// xdot = f(x, u, wind_ned) for parameters p with derived constants k (= RotorConstants(p)).
// `inflow` is the warm start of the inflow solve and receives the solution; `outputs`, if not
// null, receives the loads of this evaluation. Allocation-free.
void continuous_dynamics(const HelicopterParams& p, const RotorConstants& k, const ContinuousState& x,
                         const Eigen::Vector4d& u, const Eigen::Vector3d& wind_ned, double& inflow,
                         ContinuousState& xdot, RotorOutputs* outputs = nullptr,
                         ShaftTorque shaft = ShaftTorque::Drivetrain);

}  // namespace snaphover
