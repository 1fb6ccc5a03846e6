// The rotors (docs/model.md § Rotor thrust and inflow, § Flapping; paper eq 1): the main rotor's
// thrust and aerodynamic torque from blade-element theory with uniform momentum inflow, the
// flapping of its tip-path plane (TPP), and the loads of the main and tail rotors about the CG.
#pragma once

#include <Eigen/Core>

#include "model/params.hpp"

namespace snaphover {

// Where every inflow solve without a better guess starts: about the hover inflow ratio.
inline constexpr double kInflowWarmStart = 0.05;

// Solves the uniform momentum inflow lambda0 (docs/model.md § Rotor thrust and inflow) for the
// given advance ratio, axial ratio mu_z (positive descending) and the blade-element thrust law
// C_T = c0 + c1 (mu_z - lambda0). Newton from `guess`, safeguarded by bisection.
double solve_inflow(double mu, double mu_z, double c0, double c1, double guess);

// The calm hover (mu = mu_z = 0) of a rotor with a sigma and collective blade_pitch: the inflow
// lambda0 of C_T = c0 - c1 lambda0, c0 = a sigma theta0 / 6, c1 = a sigma / 4, and that C_T.
struct CalmHover {
  double inflow;
  double thrust_coefficient;
};
CalmHover calm_hover(double a_sigma, double blade_pitch);

// The main rotor at one instant.
struct MainRotor {
  double thrust = 0.0;              // T, N (0 while the tip speed is below 1e-6 m/s)
  double torque = 0.0;              // aerodynamic torque Q_mr, N m
  double thrust_coefficient = 0.0;  // C_T
  double inflow = 0.0;              // lambda0
  double inv_flap_tau = 0.0;        // 1/tau_mr = gamma Omega / 16, 1/s
  double blowback_per_tau = 0.0;    // Au / tau_mr, rad/(m/s)/s
  double flap_a_rate = 0.0;         // a', rad/s
  double flap_b_rate = 0.0;         // b', rad/s
};

// Thrust, torque and flapping rates at rotor speed omega in the air-relative body velocity
// `air`, with body rates p, q, flapping a (aft), b (right) and the cyclic servo outputs d_lon,
// d_lat. `inflow` is the warm start of the inflow solve and receives its solution (unchanged
// while the rotor is stopped). 1/tau_mr and Au/tau_mr are written so that both stay finite as
// Omega -> 0.
MainRotor main_rotor(const HelicopterParams& p, const RotorConstants& k, const Eigen::Vector3d& air, double omega,
                     double roll_rate, double pitch_rate, double flap_a, double flap_b, double d_lon, double d_lat,
                     double& inflow);

// The force and moment about the CG (body axes) of the main-rotor thrust along the TPP normal at
// the hub h_mr above the CG (its lever arm h T sin, equal to the paper's T h b to first order, plus
// the hub spring), the tail thrust along body +y at l_tr behind and h_tr above the CG, and
// shaft_torque, what the drivetrain puts on the fuselage about body z.
void rotor_loads(const HelicopterParams& p, double thrust, double flap_a, double flap_b, double tail_thrust,
                 double shaft_torque, Eigen::Vector3d& force, Eigen::Vector3d& moment);

// The tail motor's first-order lag on its (servoed) thrust command: Y_tr'.
inline double tail_thrust_rate(const HelicopterParams& p, double command, double tail_thrust) {
  return (command - tail_thrust) / p.tail_rotor_tau;
}

}  // namespace snaphover
