// The wind of every dynamics step, drawn frame by frame in order: the mean wind, plus the
// Dryden gusts, plus a given series. The wind does not depend on the state, so frames can be
// drawn ahead of the dynamics (for the frames rendered ahead, sim/render_ahead.hpp) and the
// stream is the same with or without the overlap.
//
// With gusts convected at the airspeed (wind.convection = airspeed) the gusts of frame j are
// convected at the airspeed |v - mean wind| (floored) of the start of frame j - convection_lag,
// which the loop records as each frame starts (record_airspeed). The lag is the most frames the
// loop may draw ahead (render ahead), whether or not it does, so the stream is again the same
// with or without the overlap.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "env/dryden.hpp"
#include "sim/config.hpp"

namespace snaphover {

class WindSchedule {
 public:
  // Keeps the winds of the last `frames_kept` frames drawn (at least 1); convection_lag >= 0
  // frames (used with convection = airspeed): at least frames_kept - 1.
  // convection_lag = kLagOfFramesKept: frames_kept - 1, the least lag that keeps the stream the
  // same whether the frames are drawn ahead or not.
  static constexpr int kLagOfFramesKept = -1;
  WindSchedule(const ClosedLoopConfig& config, int steps_per_frame, int frames_kept,
               int convection_lag = kLagOfFramesKept);

  // The vehicle's airspeed at the start of frame k (m/s), recorded in frame order before the
  // frame's winds are drawn. Needed only with convection = airspeed (ignored otherwise).
  void record_airspeed(int k, double airspeed);
  // The convection speed of a kept frame's gusts, m/s (NaN: no Dryden gusts).
  double convection_speed(int k) const;

  // Draws the frames up to frame_end - 1 not drawn yet.
  void draw_until(int frame_end);
  // The steps_per_frame winds of a drawn frame still kept.
  const std::vector<Eigen::Vector3d>& frame(int k) const;
  int frames_drawn() const { return drawn_; }

 private:
  const ClosedLoopConfig& config_;
  int steps_per_frame_;
  std::unique_ptr<Dryden> dryden_;
  std::vector<std::vector<Eigen::Vector3d>> kept_;  // by frame % size
  std::vector<double> kept_convection_;             // by frame % size
  bool follows_airspeed_ = false;
  int convection_lag_ = 0;
  std::vector<double> airspeeds_;  // of frames k - lag .. k, by frame % (lag + 1)
  int airspeeds_recorded_ = 0;
  int drawn_ = 0;
};

}  // namespace snaphover
