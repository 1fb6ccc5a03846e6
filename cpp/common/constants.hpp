// Physical constants shared by the whole core (one home each).
#pragma once

namespace snaphover {

// Standard gravity as the paper uses it (its matrices are printed with 9.81;
// docs/model.md § Frames and signs).
inline constexpr double kStandardGravity = 9.81;  // m/s^2

// The paper's hover height: the default of every height the model, the loop and the scenarios
// start at, hold or assume.
inline constexpr double kHoverHeight = 1.0;  // m

}  // namespace snaphover
