// The controller stage: the cascaded PID controller (control/cascaded.hpp) fed from the
// mission's modes and the estimates. The outer loop runs once a frame on the vision estimates
// (or truth), the inner loop every dynamics step on the IMU.
#pragma once

#include <Eigen/Core>

#include "control/cascaded.hpp"
#include "model/helicopter.hpp"
#include "sim/config.hpp"
#include "sim/estimation.hpp"
#include "sim/frame_data.hpp"
#include "sim/imu.hpp"
#include "sim/mission.hpp"

namespace snaphover {

class ControllerStage {
 public:
  // The controller's trim from the model's hover trim unless config says otherwise.
  ControllerStage(const ClosedLoopConfig& config, const Helicopter& heli, const Trim& trim);

  // Immediately (the controller restarts its position integrators when it turns on).
  void set_position_feedback(bool on) { controller_.set_position_feedback(on); }

  // Once a frame: position and velocity to the attitude command. Truth (external) horizontal
  // source: the true (the user's) position against the mission's reference and the true (the
  // user's) velocity. Vision: the
  // snapshot position (when valid and position feedback is on) and the estimated velocity;
  // with no velocity measurement the last command holds; velocity damping off: the trim
  // attitude.
  void update_outer(const Mission& mission, const VisionMeasurement& vision, const Estimation& estimation,
                    const ContinuousState& truth, const Eigen::Vector3d& imu_euler, double dt_frame,
                    const ExternalEstimate& external);
  // A user outer loop: this attitude command (rad) instead of the outer loop's.
  void set_attitude_command(double roll, double pitch) { controller_.set_attitude_command(AttitudeCommand{roll, pitch}); }

  // Every dynamics step: attitude, rates, height and heading to the servo commands.
  Controls update_inner(const ImuSample& imu, double rotor_speed, double height_error, double climb_rate,
                        double yaw_error, double dt);

  const AttitudeCommand& attitude_command() const { return controller_.attitude_command(); }

 private:
  CascadedController controller_;
};

}  // namespace snaphover
