// Physical constants shared by the whole core (one home each).
#pragma once

namespace snaphover {

// Standard gravity as the paper and SPEC use it (the paper's matrices are printed with 9.81).
inline constexpr double kStandardGravity = 9.81;  // m/s^2

}  // namespace snaphover
