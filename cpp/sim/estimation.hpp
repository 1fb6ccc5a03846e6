// The estimators of the closed loop: from the vision measurement (pixels) and the IMU to the
// metres the outer loop feeds back. They own the height filter of the 3D snapshot (eq 11-15),
// the loom integrator of the take-off bootstrap, the IMU-aided flow velocity and the
// snapshot's offset and scale (Z0); the filters themselves are control/estimators.hpp.
//
//   every dynamics step: predict() with the IMU sample;
//   every delivered frame: correct() with the VisionMeasurement, then retake_due() says
//   whether the snapshot must be re-taken (rebase()).
#pragma once

#include <Eigen/Core>

#include "control/estimators.hpp"
#include "sim/config.hpp"
#include "sim/frame_data.hpp"
#include "sim/imu.hpp"

namespace snaphover {

class Estimation {
 public:
  Estimation(const ClosedLoopConfig& config, double focal_px);

  // Eq 11-12 and the flow velocity's prediction over one step dt, with the accelerometer
  // rotated to NED by the IMU attitude. velocity_filter_on: the outer loop uses vision.
  void predict(const ImuSample& imu, double dt, bool velocity_filter_on);

  // The first snapshot at time t: the position estimate starts from its point; a take-off
  // bootstrap hands its integrated height over as Z0 (paper section 7).
  void snapshot_taken(double t);

  // The camera-rate corrections (eq 13-15, the bootstrap integration, the flow velocity) and
  // the pixels-to-metres conversion of this frame's measurement at the IMU attitude euler.
  // true_height: the height sensor's reading, or the external height estimate (a truth or
  // external height source with ScaleMode::Estimate).
  void correct(const VisionMeasurement& m, const Eigen::Vector3d& euler, bool has_snapshot, double true_height,
               double t);

  // A dropped frame: no estimate from vision this frame (the filters run on the IMU).
  void frame_dropped() { estimate_ = Estimate{}; }

  enum class Retake {
    None,
    Displaced,  // displacement or scale change beyond resnapshot_px / resnapshot_scale
    Lost,       // the snapshot is lost and snapshot_lost_action = Resnapshot
  };
  Retake retake_due(const VisionMeasurement& m, bool has_snapshot) const;
  // The offset the re-taken snapshot starts from: the estimate of this frame when it has one,
  // else (lost) the last trusted estimate carried on by the velocity estimate since.
  Eigen::Vector2d retake_offset(Retake why, double t) const;
  // This frame becomes the snapshot with estimate offset_ne; with a vision height, this
  // frame's measured range (else the height estimate) becomes the new Z0.
  void rebase(Retake why, const Eigen::Vector2d& offset_ne, const VisionMeasurement& m, double t);

  const Estimate& estimate() const { return estimate_; }
  // What the outer loop damps with (NED, m/s): the IMU-aided flow velocity once it has a flow
  // measurement, else this frame's flow velocity.
  Eigen::Vector2d velocity() const;
  bool velocity_filter_ready() const { return config_.velocity_filter.enabled() && velocity_filter_.initialised(); }
  double height() const { return filter_.height(); }
  double climb_rate() const { return filter_.climb_rate(); }
  double integrated_height() const { return integrator_.height(); }
  // The height that converts angles to metres (ScaleMode).
  double scale_height(bool has_snapshot, double true_height) const;

 private:
  const ClosedLoopConfig& config_;
  double focal_px_;
  double z0_;
  SnapshotHeightFilter filter_;
  FlowVelocityFilter velocity_filter_;
  LoomHeightIntegrator integrator_;
  Eigen::Vector2d snapshot_offset_ne_ = Eigen::Vector2d::Zero();  // NED of the current snapshot
  Eigen::Vector2d last_trusted_position_ = Eigen::Vector2d::Zero();  // NED, m
  double last_trusted_time_ = 0.0;
  Estimate estimate_;
};

}  // namespace snaphover
