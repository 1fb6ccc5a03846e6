// The plain data that passes between the stages of one camera frame (sim/closed_loop.hpp):
//
//   camera (image) -> vision front end -> VisionMeasurement -> estimation -> Estimate
//     -> mission and controller -> commands -> dynamics (ImuSample every step)
//
// Missing values are NaN, never zero. Sign conventions: image displacements (+columns, +rows)
// of the image content, horizontal quantities NED, heights and climb rates up.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <limits>
#include <vector>

#include "vision/snapshot.hpp"

namespace snaphover {

constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();

// What the vision front end measured in one frame (sim/vision_frontend.hpp).
struct VisionMeasurement {
  bool frame_dropped = false;  // no image this frame (a camera dropout)
  // Frame-to-frame flow of the image content against the last delivered frame, derotated
  // when configured (px per frame), and its loom (1 / frame, > 0 climbing) where measured.
  Eigen::Vector2d flow_px = Eigen::Vector2d::Constant(kMissing);
  bool flow_valid = false;
  double loom_frame = kMissing;
  // Displacement of the image content against the snapshot (px, derotated when configured),
  // its scale change s (> 0: lower than at the snapshot) and the lock check's verdict.
  Eigen::Vector2d snapshot_px = Eigen::Vector2d::Constant(kMissing);
  bool snapshot_valid = false;
  double scale_change = kMissing;
  double snapshot_correlation = kMissing;
  LockState snapshot_lock = LockState::Lost;
};

// What the estimators make of it (sim/estimation.hpp): metres and seconds.
struct Estimate {
  Eigen::Vector2d flow_velocity = Eigen::Vector2d::Constant(kMissing);      // this frame's flow, NED m/s
  Eigen::Vector2d snapshot_position = Eigen::Vector2d::Constant(kMissing);  // NED m from the first snapshot point
};

// A user's estimator's output (ClosedLoop::set_estimate), used with the External sources: NED
// position (m) and velocity (m/s), height (m) and climb rate (m/s up).
struct ExternalEstimate {
  Eigen::Vector2d position_ne = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity_ne = Eigen::Vector2d::Zero();
  double height = 1.0;
  double climb_rate = 0.0;
};

// Everything one camera frame produced (ClosedLoop::step_frame): what an agent may see, and
// the truth kept apart so that it can be denied it.
struct FrameObservation {
  double t = 0.0;   // s: the frame's time t_k (the image, the vision, the estimates and the truth)
  int frame = 0;    // k
  std::string status;  // the run's status after the frame: "running", "ok" (the last frame) or why it stopped
  std::vector<std::uint8_t> image;  // rows x cols intensities the vision saw (empty without camera)
  int image_rows = 0, image_cols = 0;
  // The IMU samples of the frame's dynamics steps, [t_k, t_{k+1}) (steps_per_frame rows x 3):
  // specific force (body, m/s^2), gyro (body, rad/s), attitude (roll, pitch, yaw; rad), with the
  // configured noise and bias.
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> accel, gyro, attitude;
  VisionMeasurement vision;
  Estimate estimate;
  Eigen::Vector2d velocity_estimate = Eigen::Vector2d::Constant(kMissing);  // what the outer loop damps with
  double height_estimate = kMissing, climb_rate_estimate = kMissing;       // vision height sources
  // Truth at t_k: body position (NED, m), velocity (NED, m/s), Euler angles (rad), body rates (rad/s).
  Eigen::Vector3d position = Eigen::Vector3d::Zero(), velocity = Eigen::Vector3d::Zero(),
                  euler = Eigen::Vector3d::Zero(), rates = Eigen::Vector3d::Zero();
};

}  // namespace snaphover
