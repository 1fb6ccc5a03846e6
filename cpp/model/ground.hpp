// Ground contact (HelicopterParams::ground_contact; our model, the paper has none): four skid
// points at (+-skid_half_length, +-skid_half_width, skid_height) in body axes, each a
// spring-damper normal force (a quarter of the totals, pushing only) with viscous friction
// capped by Coulomb's mu N.
#pragma once

#include <Eigen/Core>

#include "model/params.hpp"
#include "model/state.hpp"

namespace snaphover {

// The largest distance of a skid point from the CG, m.
double skid_reach(const HelicopterParams& p);

// Adds the ground's reaction on the skids (body axes, about the CG) at the continuous state x
// with body-to-NED rotation R to force and moment. Call only with ground_contact.
void add_ground_contact(const HelicopterParams& p, const ContinuousState& x, const Eigen::Matrix3d& R,
                        Eigen::Vector3d& force, Eigen::Vector3d& moment);

// Whether a skid point at x touches or penetrates the ground plane (false without ground_contact).
bool skids_on_ground(const HelicopterParams& p, const ContinuousState& x);

// Level, at rest on the skids at the origin (each spring compressed by its share of the weight
// when in contact), rotor stopped: the state a Helicopter starts in.
HelicopterState resting_on_ground(const HelicopterParams& p);

}  // namespace snaphover
