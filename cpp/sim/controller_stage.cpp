#include "sim/controller_stage.hpp"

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

void ControllerStage::update_outer(const HorizontalFeed& feed, double yaw, double dt_frame) {
  switch (feed.action) {
    case HorizontalFeed::Action::Trim:
      controller_.set_attitude_command(AttitudeCommand{controller_.config().trim.roll, controller_.config().trim.pitch});
      return;
    case HorizontalFeed::Action::Hold: return;  // no measurement: hold the last command
    case HorizontalFeed::Action::Update: break;
  }
  if (feed.position_feedback != controller_.position_feedback()) controller_.set_position_feedback(feed.position_feedback);
  controller_.update_outer(feed.position_error, feed.velocity, yaw, dt_frame);
}

Controls ControllerStage::update_inner(const ImuSample& imu, double rotor_speed, double height_error,
                                       double climb_rate, double yaw_error, double dt) {
  // The rotor speed is the ESC governor's reading (truth): the gust feedforward's C_T needs it.
  controller_.observe_rotor_load(imu.accel[2], rotor_speed, climb_rate, dt);
  return controller_.update_inner(imu.euler, imu.rates, height_error, climb_rate, yaw_error, dt);
}

}  // namespace snaphover
