#include "sim/controller_stage.hpp"

#include "common/rotation.hpp"
#include "control/rotor_load.hpp"

namespace snaphover {

namespace {
ControllerConfig trimmed(const ClosedLoopConfig& c, const Helicopter& heli, const Trim& trim) {
  ControllerConfig controller = c.controller;
  if (c.controller_trim_from_model)
    controller.trim = ControllerTrim::from_model(c.helicopter, trim, heli.linearize(trim));
  return controller;
}
}  // namespace

ControllerStage::ControllerStage(const ClosedLoopConfig& c, const Helicopter& heli, const Trim& trim)
    : controller_(trimmed(c, heli, trim), RotorLoadModel(c.helicopter)) {}

void ControllerStage::update_outer(const Mission& mission, const VisionMeasurement& vision,
                                   const Estimation& estimation, const ContinuousState& x,
                                   const Eigen::Vector3d& euler, double dt_frame,
                                   const ExternalEstimate& external) {
  if (mission.horizontal_source() != HorizontalSource::Vision) {
    const bool truth = mission.horizontal_source() == HorizontalSource::Truth;
    const Eigen::Vector2d position = truth ? Eigen::Vector2d(x[kX], x[kY]) : external.position_ne;
    const Eigen::Vector2d velocity =
        truth ? Eigen::Vector2d((body_to_ned(x.segment<3>(kPhi)) * x.segment<3>(kU)).head<2>()) : external.velocity_ne;
    // Position feedback as set (on unless an event turned it off: velocity-only hold).
    if (controller_.position_feedback() != mission.position_feedback())
      controller_.set_position_feedback(mission.position_feedback());
    controller_.update_outer(mission.position_reference_ne() - position, velocity, euler[2], dt_frame);
    return;
  }
  if (!mission.velocity_feedback() || !(vision.flow_valid || estimation.velocity_filter_ready())) {
    if (!mission.velocity_feedback())
      controller_.set_attitude_command(AttitudeCommand{controller_.config().trim.roll, controller_.config().trim.pitch});
    return;  // no measurement: hold the last command
  }
  const bool use_position = mission.position_feedback() && vision.snapshot_valid;
  if (use_position != controller_.position_feedback()) controller_.set_position_feedback(use_position);
  const Eigen::Vector2d error =
      use_position ? Eigen::Vector2d(-estimation.estimate().snapshot_position) : Eigen::Vector2d::Zero();
  controller_.update_outer(error, estimation.velocity(), euler[2], dt_frame);
}

Controls ControllerStage::update_inner(const ImuSample& imu, double rotor_speed, double height_error,
                                       double climb_rate, double yaw_error, double dt) {
  // The rotor speed is the ESC governor's reading (truth): the gust feedforward's C_T needs it.
  controller_.observe_rotor_load(imu.accel[2], rotor_speed, climb_rate, dt);
  return controller_.update_inner(imu.euler, imu.rates, height_error, climb_rate, yaw_error, dt);
}

}  // namespace snaphover
