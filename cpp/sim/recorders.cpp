#include "sim/recorders.hpp"

#include "common/rotation.hpp"
#include "sim/camera_stage.hpp"
#include "sim/controller_stage.hpp"
#include "sim/estimation.hpp"
#include "sim/mission.hpp"
#include "sim/vision_frontend.hpp"
#include "sim/wind_schedule.hpp"

namespace snaphover {

TelemetryRecorder::TelemetryRecorder(const ClosedLoopConfig& config, const CameraStage* camera,
                                     const VisionFrontEnd* vision, const Estimation& estimation,
                                     const ControllerStage& controller, const Mission& mission,
                                     const WindSchedule& winds)
    : config_(config),
      camera_(camera),
      vision_(vision),
      estimation_(estimation),
      controller_(controller),
      mission_(mission),
      winds_(winds) {}

CameraRecord TelemetryRecorder::camera(int frame, double t, const ContinuousState& x, const VisionMeasurement& m,
                                       double vision_gap, const Controls& command,
                                       const Eigen::Vector3d& wind) const {
  const Eigen::Vector3d euler = x.segment<3>(kPhi);
  const Eigen::Matrix3d R = body_to_ned(euler);
  const Estimate& e = estimation_.estimate();
  const bool snapshot = vision_ && vision_->has_snapshot();
  CameraRecord r;
  r.t = t;
  r.position = x.segment<3>(kX);
  r.velocity = R * x.segment<3>(kU);
  r.euler = euler;
  r.rates = x.segment<3>(kP);
  if (camera_) r.camera_position = camera_->camera_position(x.segment<3>(kX), R, t);
  r.flow_px = m.flow_px;
  r.flow_velocity = e.flow_velocity;
  r.velocity_estimate = estimation_.velocity();
  r.flow_valid = m.flow_valid ? 1.0 : 0.0;
  r.snapshot_px = m.snapshot_px;
  r.snapshot_position = e.snapshot_position;
  r.snapshot_valid = m.snapshot_valid ? 1.0 : 0.0;
  r.snapshot_count = vision_ ? vision_->snapshot_count() : 0;
  r.snapshot_correlation = m.snapshot_correlation;
  r.snapshot_lock = snapshot && !m.frame_dropped ? static_cast<double>(m.snapshot_lock) : kMissing;
  r.frame_dropped = m.frame_dropped ? 1.0 : 0.0;
  r.vision_gap = vision_gap;
  if (is_vision_height(config_.height_source)) {
    r.height_estimate = estimation_.height();
    r.vertical_velocity_estimate = estimation_.climb_rate();
  }
  r.loom = m.loom_frame * config_.frame_rate;
  r.scale_change = m.scale_change;
  if (config_.height_source == HeightSource::Bootstrap) r.integrated_height = estimation_.integrated_height();
  if (camera_) r.scale_height = estimation_.scale_height(snapshot, -x[kZ]);
  r.rotor_speed = x[kOmega];
  const AttitudeCommand& a = controller_.attitude_command();
  r.attitude_command = Eigen::Vector2d(a.roll, a.pitch);
  r.command = command.vector();
  r.wind = wind;
  r.gust_convection_speed = winds_.convection_speed(frame);
  r.height_reference = mission_.height_reference();
  r.position_feedback = mission_.position_feedback() ? 1.0 : 0.0;
  r.velocity_feedback = mission_.velocity_feedback() ? 1.0 : 0.0;
  return r;
}

DynamicsRecord TelemetryRecorder::dynamics(double t, const ContinuousState& x, const Controls& command,
                                           const Controls& servo, const Eigen::Vector3d& wind,
                                           const Eigen::Vector3d& specific_force) const {
  const Eigen::Vector3d euler = x.segment<3>(kPhi);
  DynamicsRecord d;
  d.t = t;
  d.position = x.segment<3>(kX);
  d.velocity = body_to_ned(euler) * x.segment<3>(kU);
  d.euler = euler;
  d.rates = x.segment<3>(kP);
  d.flapping = Eigen::Vector2d(x[kFlapA], x[kFlapB]);
  d.rotor_speed = x[kOmega];
  d.tail_thrust = x[kTail];
  d.command = command.vector();
  d.servo = servo.vector();
  d.wind = wind;
  d.specific_force = specific_force;
  if (is_vision_height(config_.height_source)) {
    d.height_estimate = estimation_.height();
    d.vertical_velocity_estimate = estimation_.climb_rate();
  }
  return d;
}

ImageRecord TelemetryRecorder::image(int frame, double t, const std::vector<std::uint8_t>& image) const {
  ImageRecord r = ImageRecord::of_size(config_.camera_height, config_.camera_width);
  r.t = t;
  r.frame = frame;
  r.pixels.pixels = image.data();
  return r;
}

}  // namespace snaphover
