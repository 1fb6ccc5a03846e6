#include "sim/wind_schedule.hpp"

#include <algorithm>

#include "common/check.hpp"

namespace snaphover {

WindSchedule::WindSchedule(const ClosedLoopConfig& config, int steps_per_frame, int frames_kept)
    : config_(config),
      steps_per_frame_(steps_per_frame),
      kept_(static_cast<std::size_t>(std::max(frames_kept, 1)),
            std::vector<Eigen::Vector3d>(static_cast<std::size_t>(steps_per_frame))) {
  if (config.wind_enabled) dryden_ = std::make_unique<Dryden>(config.wind_params(), config.dt);
}

void WindSchedule::draw_until(int frame_end) {
  const Eigen::Index series_rows = config_.wind_series.rows();
  for (; drawn_ < frame_end; ++drawn_) {
    std::vector<Eigen::Vector3d>& winds = kept_[static_cast<std::size_t>(drawn_) % kept_.size()];
    for (int s = 0; s < steps_per_frame_; ++s) {
      Eigen::Vector3d& w = winds[static_cast<std::size_t>(s)];
      w = config_.wind.mean_wind_ned + (dryden_ ? dryden_->step() : Eigen::Vector3d::Zero());
      if (series_rows == 1) {
        w += config_.wind_series.row(0).transpose();
      } else if (series_rows > 1) {
        w += config_.wind_series.row(static_cast<Eigen::Index>(drawn_) * steps_per_frame_ + s).transpose();
      }
    }
  }
}

const std::vector<Eigen::Vector3d>& WindSchedule::frame(int k) const {
  if (k < 0 || k >= drawn_ || drawn_ - k > static_cast<int>(kept_.size()))
    fail("WindSchedule: frame ", k, " is not kept (", drawn_, " drawn, ", kept_.size(), " kept)");
  return kept_[static_cast<std::size_t>(k) % kept_.size()];
}

}  // namespace snaphover
