// The plain data that passes between the stages of one camera frame (sim/closed_loop.hpp):
//
//   camera (image) -> vision front end -> VisionMeasurement -> estimation -> Estimate
//     -> mission and controller -> commands -> dynamics (ImuSample every step)
//
// Missing values are NaN, never zero. Sign conventions: image displacements (+columns, +rows)
// of the image content, horizontal quantities NED, heights and climb rates up.
#pragma once

#include <Eigen/Core>
#include <limits>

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

}  // namespace snaphover
