#include "sim/estimation.hpp"

#include <cmath>

#include "common/rotation.hpp"
#include "vision/geometry.hpp"

namespace snaphover {

Estimation::Estimation(const ClosedLoopConfig& c, double focal_px)
    : config_(c.validated()),
      focal_px_(focal_px),
      z0_(c.assumed_height),
      filter_(c.height_filter, c.helicopter.gravity),
      velocity_filter_(c.velocity_filter) {
  if (c.height_source == HeightSource::Snapshot) {
    filter_.reset(c.assumed_height, 0.0);
  } else if (c.height_source == HeightSource::Bootstrap) {
    HeightFilterParams p = c.height_filter;
    p.loom_scale_by_estimate = true;  // no Z0 before the snapshot: w = L Z with the estimate
    filter_ = SnapshotHeightFilter(p, c.helicopter.gravity);
    filter_.reset(c.initial_height, 0.0);  // the known camera height on the ground
    integrator_.reset(c.initial_height);
  }
}

void Estimation::predict(const ImuSample& imu, double dt, bool velocity_filter_on) {
  const bool height = is_vision_height(config_.height_source);
  if (!height && !velocity_filter_on) return;
  const Eigen::Vector3d accel_ned = body_to_ned(imu.euler) * imu.accel;
  if (height) filter_.predict(accel_ned[2], dt);
  if (velocity_filter_on) velocity_filter_.predict(accel_ned.head<2>(), dt);
}

void Estimation::snapshot_taken(double t) {
  snapshot_offset_ne_.setZero();
  last_trusted_position_.setZero();
  last_trusted_time_ = t;
  if (config_.height_source == HeightSource::Bootstrap) {
    z0_ = integrator_.height();  // the integrated height becomes the scale from now on
    const double climb = filter_.climb_rate();
    filter_ = SnapshotHeightFilter(config_.height_filter, config_.helicopter.gravity);
    filter_.reset(z0_, climb);
  }
}

double Estimation::scale_height(bool has_snapshot, double true_height) const {
  const bool estimate = config_.scale_mode == ScaleMode::Estimate ||
                        (config_.height_source == HeightSource::Bootstrap && !has_snapshot);
  switch (config_.height_source) {
    case HeightSource::Truth:
    case HeightSource::External: return estimate ? true_height : config_.assumed_height;
    case HeightSource::Snapshot:
    case HeightSource::Bootstrap: return estimate ? filter_.height() : z0_;
  }
  return config_.assumed_height;
}

void Estimation::correct(const VisionMeasurement& m, const Eigen::Vector3d& euler, bool has_snapshot,
                         double true_height, double t) {
  const double fps = config_.frame_rate;
  // Height: the camera-rate corrections (eq 13-15, the bootstrap integration).
  if (config_.height_source == HeightSource::Bootstrap && !has_snapshot) {
    if (std::isfinite(m.loom_frame) && m.loom_frame < 1.0) {
      integrator_.update(m.loom_frame);
      filter_.correct_climb_rate(m.loom_frame * fps);
      filter_.correct_height(integrator_.height());
    }
  } else if (is_vision_height(config_.height_source)) {
    if (std::isfinite(m.loom_frame)) filter_.correct_climb_rate(m.loom_frame * fps);
    if (std::isfinite(m.scale_change) && m.scale_change > -1.0)
      filter_.correct_height(SnapshotHeightFilter::range_from_scale_change(z0_, m.scale_change));
  }

  // Pixels to metres at the scale height, turned to NED by the IMU heading.
  const double h = scale_height(has_snapshot, true_height);
  estimate_.flow_velocity = m.flow_valid ? Eigen::Vector2d(image_to_ned(m.flow_px, focal_px_, h, euler[2]) * fps)
                                         : Eigen::Vector2d::Constant(kMissing);
  if (config_.velocity_filter.enabled() && m.flow_valid) velocity_filter_.correct(estimate_.flow_velocity);
  estimate_.snapshot_position = m.snapshot_valid
                                    ? Eigen::Vector2d(snapshot_offset_ne_ + image_to_ned(m.snapshot_px, focal_px_, h, euler[2]))
                                    : Eigen::Vector2d::Constant(kMissing);
  if (m.snapshot_valid) {
    last_trusted_position_ = estimate_.snapshot_position;
    last_trusted_time_ = t;
  }
}

Estimation::Retake Estimation::retake_due(const VisionMeasurement& m, bool has_snapshot) const {
  // Re-take the snapshot before the overlap runs low (beyond the paper).
  const bool displaced = config_.resnapshot_px > 0.0 && m.snapshot_px.norm() > config_.resnapshot_px;
  const bool scaled = config_.resnapshot_scale > 0.0 && std::isfinite(m.scale_change) &&
                      std::abs(m.scale_change) > config_.resnapshot_scale;
  if (m.snapshot_valid && (displaced || scaled)) return Retake::Displaced;
  if (has_snapshot && !m.snapshot_valid && config_.snapshot_lost_action == SnapshotLostAction::Resnapshot)
    return Retake::Lost;
  return Retake::None;
}

Eigen::Vector2d Estimation::retake_offset(Retake why, double t) const {
  if (why != Retake::Lost) return estimate_.snapshot_position;
  const Eigen::Vector2d v = velocity();
  return v.allFinite() ? Eigen::Vector2d(last_trusted_position_ + v * (t - last_trusted_time_)) : last_trusted_position_;
}

void Estimation::rebase(Retake why, const Eigen::Vector2d& offset_ne, const VisionMeasurement& m, double t) {
  snapshot_offset_ne_ = offset_ne;
  if (is_vision_height(config_.height_source)) {
    filter_.reset(filter_.height(), filter_.climb_rate());
    // The new Z0: this frame's measured range against the old snapshot when there is one, not
    // the filtered estimate: the filter lags the measurement while climbing, and a lag taken as
    // Z0 stays in every later estimate (re-takes then add up the lags of a gusty climb).
    const bool measured = std::isfinite(m.scale_change) && m.scale_change > -1.0;
    z0_ = measured ? SnapshotHeightFilter::range_from_scale_change(z0_, m.scale_change) : filter_.height();
  }
  if (why == Retake::Lost) {
    // This frame's estimate stays missing; the next one is relative to the new snapshot.
    last_trusted_position_ = offset_ne;
    last_trusted_time_ = t;
  }
}

Eigen::Vector2d Estimation::velocity() const {
  if (velocity_filter_ready()) return velocity_filter_.velocity();
  return estimate_.flow_velocity;
}

}  // namespace snaphover
