// The mission of the closed loop: what happens when. It fires the scheduled events and the
// snapshot trigger, holds the references (height ramp, heading, the position to hold) and the
// feedback modes (velocity damping, position feedback, where the horizontal feedback comes
// from), and knows which camera frames are dropped. No measurement or estimate lives here.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "sim/config.hpp"

namespace snaphover {

class Mission {
 public:
  // on_position_feedback is told every change of the position feedback flag (the controller
  // restarts its position integrators when it turns on).
  Mission(const ClosedLoopConfig& config, std::function<void(bool)> on_position_feedback);

  // At the frame at time t: fires the events due, switches the velocity damping on at
  // velocity_feedback_time, and returns true when the snapshot must be taken in this frame
  // (trigger or request; never on a dropped frame or without a camera). flow_valid and
  // flow_velocity: the last frame's (SpeedBelow trigger).
  bool begin_frame(double t, bool has_snapshot, bool flow_valid, const Eigen::Vector2d& flow_velocity);
  // After the first snapshot: hold its point, and turn position feedback on if configured.
  void snapshot_taken();
  // One dynamics step at time t (dt long): the height reference moves toward its target.
  void step_reference(double t, double dt);

  // Commands from outside (take effect at the next frame).
  void request_snapshot() { snapshot_requested_ = true; }
  void set_position_feedback(bool on);
  void set_velocity_feedback(bool on) { velocity_feedback_ = on; }
  void set_horizontal_source(HorizontalSource source);
  void set_height_target(double height);
  void set_yaw_reference(double yaw);

  bool frame_dropped() const { return frame_dropped_; }
  bool position_feedback() const { return position_feedback_; }
  bool velocity_feedback() const { return velocity_feedback_; }
  HorizontalSource horizontal_source() const { return horizontal_source_; }
  double height_reference() const { return height_reference_; }
  double yaw_reference() const { return yaw_reference_; }
  const Eigen::Vector2d& position_reference_ne() const { return position_reference_ne_; }

 private:
  const ClosedLoopConfig& config_;
  std::function<void(bool)> on_position_feedback_;
  std::vector<bool> event_fired_;
  bool snapshot_requested_ = false;
  double dropout_until_ = -1.0;  // s: camera frames before this are dropped (CameraDropout)
  bool frame_dropped_ = false;
  bool velocity_feedback_ = false;
  bool velocity_feedback_time_passed_ = false;  // velocity_feedback_time has switched it on
  bool position_feedback_ = false;
  HorizontalSource horizontal_source_;
  double height_reference_, height_target_;
  double target_reached_time_;
  double yaw_reference_;
  Eigen::Vector2d position_reference_ne_ = Eigen::Vector2d::Zero();
};

}  // namespace snaphover
