#include "model/state.hpp"

namespace snaphover {

const std::array<const char*, kNumRecorded> kStateNames = {
    "x", "y", "z", "u", "v", "w", "phi", "theta", "psi", "p", "q", "r", "a", "b",
    "rotor_speed", "tail_thrust", "servo_d_lon", "servo_d_lat", "servo_rotor_speed",
    "servo_tail_thrust"};
const std::array<const char*, kNumInputs> kInputNames = {"d_lon", "d_lat", "rotor_speed", "tail_thrust"};

}  // namespace snaphover
