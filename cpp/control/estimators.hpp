// Vision height estimators of the 3D snapshot and the bootstrapped take-off
// (docs/model.md § Loom and the height filter).
//
// Sign conventions (tested in tests/test_sim_estimators.py): every quantity here is *up*.
//   height      Z  > 0 above the ground (m),      Z = -z_ned
//   climb rate  w  > 0 climbing (m/s),            w = -zdot_ned
//   loom        L  = Zdot / Z (1/s): > 0 climbing (image contracts), < 0 descending
//   scale change s of the current image against the snapshot (vision/): > 0 when the image
//               has expanded, i.e. the camera is lower than when the snapshot was taken.
// The paper writes eq 11 with NED quantities, w_pred = w + (a_z + g) dT with a_z the vertical
// specific force (NED, -g at rest); in the up convention used here that is
// w_pred = w - (f_down + g) dT, with f_down the NED-down component of the specific force.
#pragma once

#include <Eigen/Core>

#include "common/constants.hpp"

namespace snaphover {

struct HeightFilterParams {
  double alpha = 0.1;   // eq 14: weight of the loom climb-rate measurement, [0, 1]
  double beta = 0.1;    // eq 15: weight of the snapshot range measurement, [0, 1]
  // Eq 14 scales the loom by the snapshot height Z0 (the paper). When true, by the current
  // height estimate instead (w = L Z holds for any height; an option beyond the paper).
  bool loom_scale_by_estimate = false;
  void validate() const;
};

// Predictor-corrector of paper eq 11-15 (docs/model.md § Loom and the height filter): predicted
// from the vertical accelerometer at the IMU rate, corrected at the camera rate by frame-to-frame
// loom (climb rate) and by the range from the snapshot scale change.
class SnapshotHeightFilter {
 public:
  // gravity: the vehicle's (m/s^2, > 0); the accelerometer's specific force plus gravity is
  // the acceleration the filter integrates.
  explicit SnapshotHeightFilter(const HeightFilterParams& params = {}, double gravity = kStandardGravity);

  // Start at the snapshot: Z0 = the height that sets the scale (also the initial estimate).
  void reset(double z0, double climb_rate = 0.0);
  // Eq 11-12 over one IMU step dt; specific_force_down is the NED-down specific force
  // (m/s^2, -g at rest).
  void predict(double specific_force_down, double dt);
  // Eq 14 with the frame-to-frame loom L (1/s).
  void correct_climb_rate(double loom_per_second);
  // Eq 15 with the range R (m), usually range_from_scale_change(z0(), s).
  void correct_height(double range);

  // Eq 13 / paper eq 10 (docs/model.md § Loom and the height filter): the height at which the image
  // is scaled by (1 + s) against a snapshot taken at z0. Exact for a level camera over flat ground
  // (the first-order form is z0 (1 - s)); s <= -1 has no meaning and throws.
  static double range_from_scale_change(double z0, double s);

  double height() const { return height_; }
  double climb_rate() const { return climb_rate_; }
  double z0() const { return z0_; }
  bool initialised() const { return initialised_; }
  const HeightFilterParams& params() const { return params_; }
  double gravity() const { return gravity_; }

 private:
  HeightFilterParams params_;
  double gravity_;
  double z0_ = 0.0, height_ = 0.0, climb_rate_ = 0.0;
  bool initialised_ = false;
};

// Bootstrapped take-off: integrates the frame-to-frame loom from a known initial height.
// With L_frame the loom per frame interval as vision measures it (-(u_R - u_L)/(2d), u the
// displacement of image content from the previous to the current frame), a pure height change
// h_prev -> h gives L_frame = 1 - h_prev / h exactly, so h = h_prev / (1 - L_frame).
class LoomHeightIntegrator {
 public:
  explicit LoomHeightIntegrator(double initial_height = 1.0);
  void reset(double initial_height);
  // One frame: returns the new height estimate. Throws if L_frame >= 1 (infinite height).
  double update(double loom_per_frame);
  double height() const { return height_; }
  int frames() const { return frames_; }

 private:
  double height_ = 1.0;
  int frames_ = 0;
};

// IMU-aided optic-flow velocity (beyond the paper; off in the paper's configuration). The flow
// velocity of one frame pair is noisy, and filtering it (the PIDs' tau_d) delays it. The
// accelerometer knows the horizontal acceleration exactly up to its noise and bias,
// a_ne = (R_body_to_ned f_body)_{north, east} (gravity is vertical), so
//   predict (IMU rate):     v += a_ne dT
//   correct (camera rate):  v += gain (v_flow - mean of v over the frame interval)
// since a frame pair's flow measures the mean velocity between the two frames. gain = 1 takes
// the flow as it is (apart from the half-frame lag); a smaller gain is a complementary filter
// with time constant ~ frame_period / gain: flow at low, accelerometer at high frequencies.
struct VelocityFilterParams {
  double gain = 0.0;  // (0, 1]; 0: off, the outer loop uses the flow velocity directly
  bool enabled() const { return gain > 0.0; }
  void validate() const;
};

class FlowVelocityFilter {
 public:
  explicit FlowVelocityFilter(const VelocityFilterParams& params = {});
  void reset();
  // One IMU step with the horizontal NED acceleration (m/s^2).
  void predict(const Eigen::Vector2d& acceleration_ne, double dt);
  // One camera frame with the flow velocity (NED north, east; m/s). The first call sets the
  // estimate to it; a non-finite flow (no valid measurement this frame) is skipped.
  void correct(const Eigen::Vector2d& flow_velocity_ne);
  const Eigen::Vector2d& velocity() const { return velocity_; }
  bool initialised() const { return initialised_; }
  const VelocityFilterParams& params() const { return params_; }

 private:
  VelocityFilterParams params_;
  Eigen::Vector2d velocity_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d sum_ = Eigen::Vector2d::Zero();  // of the estimate over the frame interval
  double time_ = 0.0;                              // length of that interval, s
  bool initialised_ = false;
};

}  // namespace snaphover
