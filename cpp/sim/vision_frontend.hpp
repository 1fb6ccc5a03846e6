// The vision front end of the closed loop: per frame, the image is prepared once (prefilter
// and pyramid, vision/i2a.hpp), registered against the last delivered frame (flow, and loom
// where a vision height needs it) and against the snapshot (tracked and lock-checked,
// vision/snapshot.hpp), and both displacements are derotated with the IMU attitude
// (vision/geometry.hpp). Out comes a VisionMeasurement (sim/frame_data.hpp); nothing here
// knows metres.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "sim/config.hpp"
#include "sim/frame_data.hpp"
#include "vision/i2a.hpp"
#include "vision/snapshot.hpp"

namespace snaphover {

class VisionFrontEnd {
 public:
  VisionFrontEnd(const ClosedLoopConfig& config, double focal_px);

  // This frame's image (rows x cols of the config), prepared for flow and snapshot.
  void prepare(const std::vector<std::uint8_t>& image);
  // The prepared image becomes the snapshot, taken at attitude euler (IMU).
  void capture_snapshot(const Eigen::Vector3d& euler);
  bool has_snapshot() const { return tracker_.captured(); }
  int snapshot_count() const { return snapshot_count_; }

  // Flow against the last delivered frame and displacement against the snapshot, at the
  // attitude euler (IMU) of this frame.
  VisionMeasurement measure(const Eigen::Vector3d& euler);
  // A dropped frame: nothing measured, and the next delivered frame has no flow (its pair
  // with the last delivered frame spans the dropout, not one frame interval: a velocity
  // spike).
  VisionMeasurement dropped();
  // After the frame: a delivered frame (attitude euler) becomes the previous one.
  void end_frame(const Eigen::Vector3d& euler);

  // Wall time spent so far (s), by step.
  struct Timing {
    double prepare = 0.0, flow = 0.0, snapshot = 0.0;
  };
  const Timing& timing() const { return timing_; }

 private:
  const ClosedLoopConfig& config_;
  double focal_px_;
  bool need_loom_;
  int flow_field_level_;  // the frame-to-frame field's pyramid level (auto resolved)
  I2A flow_i2a_, snapshot_i2a_;
  SnapshotTracker tracker_;  // the snapshot, its lock check and warm start
  // The two prepared images are the same computation when the settings agree (share_).
  bool share_ = false;
  PreparedImage previous_, current_, previous_flow_, current_flow_;
  bool has_previous_ = false;
  bool delivered_ = false;  // this frame was measured (not dropped)
  Eigen::Vector3d previous_euler_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d snapshot_euler_ = Eigen::Vector3d::Zero();
  Eigen::Vector2d last_flow_px_ = Eigen::Vector2d::Constant(kMissing);  // the last frame's flow
  Eigen::Vector2d flow_guess_ = Eigen::Vector2d::Zero();                // last finite flow
  Eigen::Vector2d last_motion_ = Eigen::Vector2d::Constant(kMissing);  // the last flow, not derotated
  double last_scale_change_ = 0.0;  // the lock check's scale in translation mode
  int snapshot_count_ = 0;
  Timing timing_;
};

}  // namespace snaphover
