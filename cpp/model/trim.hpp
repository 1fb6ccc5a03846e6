// The hover trim and the linearisation about it: free functions of the parameters (each
// validates them and derives RotorConstants itself).
#pragma once

#include <Eigen/Core>

#include "model/params.hpp"
#include "model/state.hpp"

namespace snaphover {

struct Trim {
  HelicopterState state;
  Controls controls;          // the (steady) commands, equal to the servo outputs
  Eigen::Vector3d wind_ned = Eigen::Vector3d::Zero();
  double residual = 0.0;      // max |derivative| of the continuous states at the trim
  int iterations = 0;
};

// Jacobians of the continuous dynamics at a trim, inputs = servo outputs (controls at the rotor).
struct Linearization {
  Eigen::Matrix<double, kNumContinuous, kNumContinuous> A;
  Eigen::Matrix<double, kNumContinuous, kNumInputs> B;
};

// Hover trim: zero ground velocity and rates at the given height and yaw, in a steady wind.
// Solves for rotor speed, tail thrust, roll, pitch, flapping and cyclic (Newton) with the
// fuselage feeling Q_mr (the steady state, Q_m = Q_mr), then the ESC command that holds it
// (dc_motor; in calm air Omega_c = Omega). Throws std::invalid_argument for bad parameters or
// arguments and for a trim outside the servo limits, std::runtime_error if it does not converge.
Trim trim_hover(const HelicopterParams& p, double height = kHoverHeight, double yaw = 0.0,
                const Eigen::Vector3d& wind_ned = Eigen::Vector3d::Zero());

// Central-difference Jacobians of the continuous dynamics at the trim.
Linearization linearize(const HelicopterParams& p, const Trim& trim);

}  // namespace snaphover
