#include "model/dynamics.hpp"

#include <limits>

#include "common/rotation.hpp"
#include "model/drivetrain.hpp"
#include "model/ground.hpp"
#include "model/rigid_body.hpp"
#include "model/rotor.hpp"

namespace snaphover {

void continuous_dynamics(const HelicopterParams& P, const RotorConstants& k, const ContinuousState& x,
                         const Eigen::Vector4d& u, const Eigen::Vector3d& wind_ned, double& inflow,
                         ContinuousState& xdot, RotorOutputs* out, ShaftTorque shaft) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const bool motor = P.drivetrain == Drivetrain::DcMotor;
  // The DC motor drives the shaft, and the fuselage feels its reaction.
  const bool motor_shaft = motor && shaft == ShaftTorque::Drivetrain;
  const Eigen::Matrix3d R = body_to_ned(x.segment<3>(kPhi));
  const Eigen::Vector3d vel(x[kU], x[kV], x[kW]);
  const Eigen::Vector3d air = vel - R.transpose() * wind_ned;  // air-relative, body axes
  const double omega = x[kOmega], tail = x[kTail];

  Eigen::Vector3d F = Eigen::Vector3d::Zero(), Mom = Eigen::Vector3d::Zero();
  double voltage = kNaN, drive = 0.0;  // the ESC's voltage and the motor's torque Q_m
  if (motor) {
    voltage = esc_voltage(P, k, u[2]);
    drive = motor_torque(P, k, voltage, omega);
  }
  MainRotor rotor;  // at rest without aerodynamics: no thrust, torque or flapping
  if (P.aerodynamics) {
    rotor = main_rotor(P, k, air, omega, x[kP], x[kQ], x[kFlapA], x[kFlapB], u[0], u[1], inflow);
    rotor_loads(P, rotor.thrust, x[kFlapA], x[kFlapB], tail, motor_shaft ? drive : rotor.torque, F, Mom);
    if (out) {
      out->thrust = rotor.thrust;
      out->torque = rotor.torque;
      out->inflow = rotor.inflow;
      out->thrust_coefficient = rotor.thrust_coefficient;
      out->flap_tau = rotor.inv_flap_tau > 0.0 ? 1.0 / rotor.inv_flap_tau : std::numeric_limits<double>::infinity();
      out->blowback = rotor.inv_flap_tau > 0.0 ? rotor.blowback_per_tau / rotor.inv_flap_tau : 0.0;
    }
  }
  // Without aerodynamics the motor still turns the rotor against the fuselage.
  if (!P.aerodynamics && motor_shaft) Mom[2] = drive;
  if (P.ground_contact) add_ground_contact(P, x, R, F, Mom);
  if (out) {
    out->force = F;
    out->moment = Mom;
    out->shaft_torque = motor_shaft ? drive : rotor.torque;
    out->motor_voltage = voltage;
    out->motor_current = motor ? motor_current(P, k, voltage, omega) : kNaN;
  }

  rigid_body_derivatives(P, x, R, F, Mom, xdot);
  xdot[kFlapA] = rotor.flap_a_rate;
  xdot[kFlapB] = rotor.flap_b_rate;
  xdot[kOmega] = motor_shaft ? motor_rotor_acceleration(P, xdot[kR], drive, rotor.torque)
                             : lagged_rotor_acceleration(P, u[2], omega);
  xdot[kTail] = tail_thrust_rate(P, u[3], tail);
}

}  // namespace snaphover
