// The actuators of every channel (d_lon, d_lat, rotor speed, tail thrust): the transport delay
// exp(-Td s) of whole dynamics steps, then the servo 1/(tau_a s + 1) with rate and position
// limits (paper; the limits are ours). The servo outputs are the controls at the rotor.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "model/params.hpp"

namespace snaphover {

// The position limits of the servo outputs, in Controls::vector() order.
Eigen::Vector4d servo_lower_limits(const HelicopterParams& p);
Eigen::Vector4d servo_upper_limits(const HelicopterParams& p);

// The servos over one step of dt.
class Servos {
 public:
  Servos(const HelicopterParams& p, double dt);
  // The outputs one step after `output`, driven by `command` (held over the step): the exact
  // discretisation of 1/(tau_a s + 1) towards the command clamped to the position limits, then
  // the rate limit, then the position limits.
  Eigen::Vector4d step(const Eigen::Vector4d& output, const Eigen::Vector4d& command) const;
  const Eigen::Vector4d& lower() const { return lower_; }
  const Eigen::Vector4d& upper() const { return upper_; }

 private:
  double decay_;                // exp(-dt / tau_a)
  Eigen::Vector4d lower_, upper_;
  Eigen::Vector4d rate_step_;   // the largest change in one step
};

// The transport delay Td = servo_delay as a ring buffer of commands, a whole number of steps
// of dt long (throws std::invalid_argument for a delay it cannot represent rather than round
// it). With delay_rotor_and_tail = false the rotor-speed and tail-thrust channels pass through
// undelayed.
class DelayLine {
 public:
  DelayLine(const HelicopterParams& p, double dt);
  int steps() const { return steps_; }
  // Fills the whole line with `command` (as if it had been commanded for Td).
  void fill(const Eigen::Vector4d& command);
  // Enters this step's command and returns the command that leaves the line.
  Eigen::Vector4d push(const Eigen::Vector4d& command);

 private:
  int steps_;
  bool delay_rotor_and_tail_;
  std::vector<Eigen::Vector4d> line_;
  std::size_t head_ = 0;
};

}  // namespace snaphover
