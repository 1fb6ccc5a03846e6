// The controller stage: the cascaded PID controller (control/cascaded.hpp) fed with the
// estimates that sim/estimate_selection.hpp chooses. The outer loop runs once a frame on the
// vision estimates (or truth, or the user's), the inner loop every dynamics step on the IMU.
#pragma once

#include <Eigen/Core>

#include "control/cascaded.hpp"
#include "model/helicopter.hpp"
#include "sim/config.hpp"
#include "sim/estimate_selection.hpp"
#include "sim/imu.hpp"

namespace snaphover {

class ControllerStage {
 public:
  // The controller's trim from the model's hover trim unless config says otherwise.
  ControllerStage(const ClosedLoopConfig& config, const Helicopter& heli, const Trim& trim);

  // Immediately (the controller restarts its position integrators when it turns on).
  void set_position_feedback(bool on) { controller_.set_position_feedback(on); }

  // Once a frame: the outer loop's feed (sim/estimate_selection.hpp: which estimate feeds it)
  // to the attitude command at the heading yaw (rad, IMU): Update runs the outer loop on the
  // feed's error and velocity, with its position feedback; Hold keeps the last command; Trim
  // commands the trim attitude.
  void update_outer(const HorizontalFeed& feed, double yaw, double dt_frame);
  // A user outer loop: this attitude command (rad) instead of the outer loop's.
  void set_attitude_command(double roll, double pitch) { controller_.set_attitude_command(AttitudeCommand{roll, pitch}); }

  // Every dynamics step: attitude, rates, height and heading to the servo commands (the height
  // error and climb rate from EstimateSelection::height).
  Controls update_inner(const ImuSample& imu, double rotor_speed, double height_error, double climb_rate,
                        double yaw_error, double dt);

  const AttitudeCommand& attitude_command() const { return controller_.attitude_command(); }

 private:
  CascadedController controller_;
};

}  // namespace snaphover
