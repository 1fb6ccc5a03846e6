// The data of the helicopter model (its parameters are params.hpp): the controls, the full
// state, and the layout of the continuous state vector that the dynamics, the trim and the
// state histories share.
#pragma once

#include <Eigen/Core>
#include <array>

namespace snaphover {

// Commands at the servo input (or, as HelicopterState::servo, the servo outputs).
struct Controls {
  double d_lon = 0.0;        // longitudinal cyclic, rad at the rotor (+ tilts the TPP aft)
  double d_lat = 0.0;        // lateral cyclic, rad at the rotor (+ tilts the TPP right)
  double rotor_speed = 0.0;  // main-rotor speed setpoint, rad/s
  double tail_thrust = 0.0;  // tail-rotor thrust setpoint, N along body +y
  Eigen::Vector4d vector() const { return {d_lon, d_lat, rotor_speed, tail_thrust}; }
  static Controls from_vector(const Eigen::Vector4d& v) { return {v[0], v[1], v[2], v[3]}; }
};

struct HelicopterState {
  Eigen::Vector3d position_ned = Eigen::Vector3d::Zero();  // NED, m
  Eigen::Vector3d velocity_body = Eigen::Vector3d::Zero();  // body (u, v, w), m/s, ground-relative
  Eigen::Vector3d euler = Eigen::Vector3d::Zero();     // (roll phi, pitch theta, yaw psi), rad
  Eigen::Vector3d rates_body = Eigen::Vector3d::Zero();     // body (p, q, r), rad/s
  double flap_a = 0.0;       // TPP tilt aft, rad
  double flap_b = 0.0;       // TPP tilt right, rad
  double rotor_speed = 0.0;  // Omega, rad/s
  double tail_thrust = 0.0;  // Y_tr, N along body +y
  Controls servo;            // servo outputs (the controls at the rotor)
};

// Continuous-state layout of the Jacobians (and of Helicopter::state_vector()).
enum StateIndex : int {
  kX = 0, kY, kZ, kU, kV, kW, kPhi, kTheta, kPsi, kP, kQ, kR, kFlapA, kFlapB, kOmega, kTail,
  kNumContinuous
};
constexpr int kNumInputs = 4;
// The continuous states followed by the four servo outputs: one row of a state history.
constexpr int kNumRecorded = kNumContinuous + kNumInputs;
extern const std::array<const char*, kNumRecorded> kStateNames;
extern const std::array<const char*, kNumInputs> kInputNames;

using ContinuousState = Eigen::Matrix<double, kNumContinuous, 1>;

// The continuous part of a state, in StateIndex order (the servo outputs are not in it).
inline ContinuousState continuous_state(const HelicopterState& s) {
  ContinuousState x;
  x << s.position_ned, s.velocity_body, s.euler, s.rates_body, s.flap_a, s.flap_b, s.rotor_speed, s.tail_thrust;
  return x;
}

}  // namespace snaphover
