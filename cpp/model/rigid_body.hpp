// The rigid body (docs/model.md § Rigid body): Newton-Euler equations in body axes with gravity,
// and the kinematics of NED position and 3-2-1 Euler angles.
#pragma once

#include <Eigen/Core>

#include "model/params.hpp"
#include "model/state.hpp"

namespace snaphover {

// Fills xdot[kX .. kR] (position, body velocity, Euler angles, body rates) at the continuous
// state x with body-to-NED rotation R, under gravity and the external force and moment about
// the CG (body axes; rotors, tail and ground).
void rigid_body_derivatives(const HelicopterParams& p, const ContinuousState& x, const Eigen::Matrix3d& R,
                            const Eigen::Vector3d& force, const Eigen::Vector3d& moment, ContinuousState& xdot);

}  // namespace snaphover
