#include "sim/vision_monitor.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

namespace snaphover {

namespace {
std::string format_seconds(double t) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.3f", t);
  return text;
}
}  // namespace

VisionMonitor::VisionMonitor(const ClosedLoopConfig& config) : config_(config) {}

std::string VisionMonitor::cause(const VisionMeasurement& m, const std::vector<std::uint8_t>& image,
                                 bool has_snapshot) {
  if (m.frame_dropped) return "no camera frames (a dropout)";
  if (!image.empty()) {
    const auto [lo, hi] = std::minmax_element(image.begin(), image.end());
    if (*hi - *lo <= kUniformImageLevels)
      return "no texture (a uniform image, gray levels " + std::to_string(*lo) + " to " + std::to_string(*hi) + ")";
  }
  return has_snapshot ? "no valid flow and no valid snapshot registration" : "no valid flow (no snapshot yet)";
}

std::string VisionMonitor::summary() const {
  return "vision lost at t = " + format_seconds(lost_at_) + " s: " + lost_cause_ + "; " + format_seconds(lost_time_) +
         " s without a vision estimate in " + std::to_string(losses_) + (losses_ == 1 ? " loss" : " losses") +
         " (vision_lost_action = continue)";
}

std::string VisionMonitor::update(double t, bool vision_fed, const VisionMeasurement& m,
                                  const std::vector<std::uint8_t>& image, bool has_snapshot) {
  if (!vision_fed) {
    last_valid_time_ = t;  // the gap counts vision-fed frames only
    in_loss_ = false;
    gap_ = kMissing;
    return {};
  }
  if (m.flow_valid || m.snapshot_valid) {
    last_valid_time_ = t;
    in_loss_ = false;
    gap_ = 0.0;
    return {};
  }
  gap_ = t - last_valid_time_;
  if (in_loss_) {
    lost_time_ += 1.0 / config_.frame_rate;
    return {};
  }
  if (!(gap_ > config_.max_vision_gap + 1e-9)) return {};
  // A new loss: the frames since the last valid one count.
  const std::string why_lost = cause(m, image, has_snapshot);
  in_loss_ = true;
  ++losses_;
  lost_time_ += gap_;
  if (losses_ == 1) {
    lost_at_ = t;
    lost_cause_ = why_lost;
  }
  if (config_.vision_lost_action == VisionLostAction::Continue) return {};
  std::ostringstream why;
  why << "vision lost at t = " << format_seconds(t) << " s: " << why_lost
      << "; no valid flow or snapshot measurement since t = " << format_seconds(last_valid_time_)
      << " s (max_vision_gap = " << config_.max_vision_gap << " s)";
  return why.str();
}

}  // namespace snaphover
