// The divergence checks of the closed loop: a run stops with a readable status when the
// state is not finite, the vehicle touches the ground, tilts past the attitude limit or flies
// away.
#pragma once

#include <string>

#include "model/helicopter.hpp"
#include "sim/config.hpp"

namespace snaphover {

// Empty if the state y after a step ending at t_end is within the limits of config, else the
// reason, e.g. "ground contact at t = 1.234 s (height 0.01 m)".
std::string divergence(const ContinuousState& y, bool finite, const ClosedLoopConfig& config, double t_end);

}  // namespace snaphover
