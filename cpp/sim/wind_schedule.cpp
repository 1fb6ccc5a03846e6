#include "sim/wind_schedule.hpp"

#include <algorithm>

#include "common/check.hpp"
#include "sim/frame_data.hpp"

namespace snaphover {

WindSchedule::WindSchedule(const ClosedLoopConfig& config, int steps_per_frame, int frames_kept, int convection_lag)
    : config_(config.validated()),
      steps_per_frame_(steps_per_frame),
      kept_(static_cast<std::size_t>(std::max(frames_kept, 1)),
            std::vector<Eigen::Vector3d>(static_cast<std::size_t>(steps_per_frame))),
      kept_convection_(kept_.size(), kMissing),
      convection_lag_(convection_lag == kLagOfFramesKept ? static_cast<int>(kept_.size()) - 1 : convection_lag) {
  if (convection_lag_ < 0 || convection_lag_ + 1 < static_cast<int>(kept_.size()))
    fail("WindSchedule: convection_lag must be at least frames_kept - 1 = ", kept_.size() - 1, ", got ",
         convection_lag);
  if (config.wind_enabled) {
    dryden_ = std::make_unique<Dryden>(config.wind_params(), config.dt);
    follows_airspeed_ = config.wind.convection == GustConvection::Airspeed;
  }
  airspeeds_.assign(static_cast<std::size_t>(convection_lag_) + 1, kMissing);
}

void WindSchedule::record_airspeed(int k, double airspeed) {
  if (k != airspeeds_recorded_) fail("WindSchedule: airspeed of frame ", k, " recorded out of order");
  airspeeds_[static_cast<std::size_t>(k) % airspeeds_.size()] = airspeed;
  ++airspeeds_recorded_;
}

double WindSchedule::convection_speed(int k) const {
  frame(k);  // checks that it is kept
  return kept_convection_[static_cast<std::size_t>(k) % kept_.size()];
}

void WindSchedule::draw_until(int frame_end) {
  const Eigen::Index series_rows = config_.wind_series.rows();
  for (; drawn_ < frame_end; ++drawn_) {
    std::vector<Eigen::Vector3d>& winds = kept_[static_cast<std::size_t>(drawn_) % kept_.size()];
    if (follows_airspeed_) {
      const int source = std::max(0, drawn_ - convection_lag_);
      if (source >= airspeeds_recorded_ || airspeeds_recorded_ - source > static_cast<int>(airspeeds_.size()))
        fail("WindSchedule: frame ", drawn_, " needs the airspeed of frame ", source, ", not recorded");
      dryden_->set_convection_speed(airspeeds_[static_cast<std::size_t>(source) % airspeeds_.size()]);
    }
    kept_convection_[static_cast<std::size_t>(drawn_) % kept_.size()] =
        dryden_ ? dryden_->convection_speed() : kMissing;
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
