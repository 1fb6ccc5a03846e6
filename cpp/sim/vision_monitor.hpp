// The vision-loss monitor of the closed loop: after the vision of each frame it tracks the gap
// since the last frame with a valid flow or snapshot measurement, counted over vision-fed
// frames only (the start of the run counts as a known estimate, the initial condition). A gap
// beyond max_vision_gap is a loss; its cause is read from the frame (a dropout, an image
// without texture, else no valid registration). vision_lost_action decides whether the run
// stops for it or flies on and reports it in its final status.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sim/config.hpp"
#include "sim/frame_data.hpp"

namespace snaphover {

// At most this many gray levels between the darkest and the brightest pixel: no texture to
// measure (a flat or 1 x 1 ground texture, or a ground so far below that it averages out).
constexpr int kUniformImageLevels = 2;

class VisionMonitor {
 public:
  explicit VisionMonitor(const ClosedLoopConfig& config);

  // One frame at time t, after its vision: vision_fed (a camera, and the horizontal loop fed
  // by vision this frame), its measurement, its image (read at a new loss only) and whether a
  // snapshot has been taken. Updates the gap and the counters; returns the reason the run
  // stops ("vision lost at t = ... s: <cause>; ..."), or an empty string to go on.
  std::string update(double t, bool vision_fed, const VisionMeasurement& m, const std::vector<std::uint8_t>& image,
                     bool has_snapshot);

  // s since the last valid measurement, this frame (telemetry vision_gap; 0: valid this frame;
  // NaN: not vision-fed).
  double gap() const { return gap_; }
  // The losses so far: how many, when the first was found (s, NaN if none), and the seconds
  // without a vision estimate in them (each from its last valid frame).
  int losses() const { return losses_; }
  double lost_at() const { return lost_at_; }
  double lost_time() const { return lost_time_; }
  // "vision lost at t = ... s: <cause>; ... s without a vision estimate in <n> loss(es) ...":
  // the final status of a run that flew on (vision_lost_action = Continue) after a loss.
  std::string summary() const;

  // Why a frame has no valid measurement: a dropout, no texture (a uniform image), or no valid
  // flow / snapshot registration.
  static std::string cause(const VisionMeasurement& m, const std::vector<std::uint8_t>& image, bool has_snapshot);

 private:
  const ClosedLoopConfig& config_;
  double last_valid_time_ = 0.0;  // s: the last frame with a valid flow or snapshot measurement
  double gap_ = kMissing;
  bool in_loss_ = false;          // the current gap has outlasted max_vision_gap
  int losses_ = 0;
  double lost_at_ = kMissing;
  double lost_time_ = 0.0;
  std::string lost_cause_;  // of the first loss
};

}  // namespace snaphover
