// The wind of every dynamics step, drawn frame by frame in order: the mean wind, plus the
// Dryden gusts, plus a given series. The wind does not depend on the state, so frames can be
// drawn ahead of the dynamics (for the frames rendered ahead, sim/render_ahead.hpp) and the
// stream is the same with or without the overlap.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "env/dryden.hpp"
#include "sim/config.hpp"

namespace snaphover {

class WindSchedule {
 public:
  // Keeps the winds of the last `frames_kept` frames drawn (at least 1).
  WindSchedule(const ClosedLoopConfig& config, int steps_per_frame, int frames_kept);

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
  int drawn_ = 0;
};

}  // namespace snaphover
