#include "sim/mission.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "common/check.hpp"
#include "sim/frame_data.hpp"

namespace snaphover {

Mission::Mission(const ClosedLoopConfig& c, std::function<void(bool)> on_position_feedback)
    : config_(c.validated()),
      on_position_feedback_(std::move(on_position_feedback)),
      event_fired_(c.events.size(), false),
      velocity_feedback_(c.velocity_feedback_time <= 0.0),
      velocity_feedback_time_passed_(velocity_feedback_),
      position_feedback_(c.horizontal_source != HorizontalSource::Vision),
      horizontal_source_(c.horizontal_source),
      height_reference_(c.initial_height),
      height_target_(c.height_target),
      target_reached_time_(kMissing),
      yaw_reference_(c.initial_yaw) {}

void Mission::set_position_feedback(bool on) {
  if (on != position_feedback_ && on_position_feedback_) on_position_feedback_(on);
  position_feedback_ = on;
}

void Mission::set_horizontal_source(HorizontalSource source) {
  horizontal_source_ = source;
  if (source != HorizontalSource::Vision) set_position_feedback(true);  // a position to hold at once
}

void Mission::set_yaw_reference(double yaw) {
  require_finite(yaw, "yaw reference");
  yaw_reference_ = yaw;
}

void Mission::set_height_target(double height) {
  require_positive(height, "height target");
  height_target_ = height;
  target_reached_time_ = kMissing;
}

bool Mission::begin_frame(double t, bool has_snapshot, bool flow_valid, const Eigen::Vector2d& flow_velocity) {
  const double eps = 1e-9;
  for (std::size_t i = 0; i < config_.events.size(); ++i) {
    const Event& e = config_.events[i];
    if (event_fired_[i] || t + eps < e.time) continue;
    event_fired_[i] = true;
    switch (e.kind) {
      case EventKind::TakeSnapshot: snapshot_requested_ = true; break;
      case EventKind::PositionFeedback: set_position_feedback(e.value != 0.0); break;
      case EventKind::VelocityFeedback: velocity_feedback_ = e.value != 0.0; break;
      case EventKind::HorizontalSource:
        set_horizontal_source(e.value != 0.0 ? HorizontalSource::Vision : HorizontalSource::Truth);
        break;
      case EventKind::HeightTarget: set_height_target(e.value); break;
      case EventKind::YawReference: yaw_reference_ = e.value; break;
      case EventKind::CameraDropout: dropout_until_ = std::max(dropout_until_, e.time + e.value); break;
    }
  }
  frame_dropped_ = config_.camera_enabled && t + eps < dropout_until_;
  // velocity_feedback_time switches the damping on once, at the first frame at or after it
  // (a time between frames waits for the next one); an event may turn it off again later.
  if (!velocity_feedback_time_passed_ && t + eps >= config_.velocity_feedback_time) {
    velocity_feedback_time_passed_ = true;
    velocity_feedback_ = true;
  }

  bool take = false;
  if (!has_snapshot && config_.camera_enabled && !frame_dropped_) {
    take = snapshot_requested_;
    switch (config_.snapshot_trigger) {
      case SnapshotTrigger::Never: break;
      case SnapshotTrigger::Time: take |= t + eps >= config_.snapshot_time; break;
      case SnapshotTrigger::SpeedBelow:
        take |= t + eps >= config_.snapshot_time && flow_valid && flow_velocity.norm() < config_.snapshot_threshold;
        break;
      case SnapshotTrigger::TakeoffComplete:
        take |= std::isfinite(target_reached_time_) && t + eps >= target_reached_time_ + config_.snapshot_delay;
        break;
    }
  }
  if (!frame_dropped_) snapshot_requested_ = false;  // a request waits for a delivered frame
  return take;
}

void Mission::snapshot_taken() {
  position_reference_ne_.setZero();  // hold the snapshot point: the estimate is relative to it
  if (config_.position_feedback_after_snapshot) set_position_feedback(true);
}

void Mission::step_reference(double t, double dt) {
  if (config_.climb_rate > 0.0) {
    const double step = config_.climb_rate * dt;
    const double gap = height_target_ - height_reference_;
    height_reference_ = std::abs(gap) <= step ? height_target_ : height_reference_ + std::copysign(step, gap);
  } else {
    height_reference_ = height_target_;
  }
  if (height_reference_ == height_target_ && !std::isfinite(target_reached_time_)) target_reached_time_ = t;
}

}  // namespace snaphover
