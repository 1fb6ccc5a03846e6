#include "sim/estimate_selection.hpp"

#include "common/rotation.hpp"
#include "sim/estimation.hpp"
#include "sim/mission.hpp"

namespace snaphover {

EstimateSelection::EstimateSelection(const ClosedLoopConfig& config, const Estimation& estimation,
                                     const ExternalEstimate& external)
    : config_(config), estimation_(estimation), external_(external) {}

HorizontalFeed EstimateSelection::horizontal(const Mission& mission, const VisionMeasurement& vision,
                                             const ContinuousState& x) const {
  HorizontalFeed feed;
  if (mission.horizontal_source() != HorizontalSource::Vision) {
    const bool truth = mission.horizontal_source() == HorizontalSource::Truth;
    const Eigen::Vector2d position = truth ? Eigen::Vector2d(x[kX], x[kY]) : external_.position_ne;
    feed.action = HorizontalFeed::Action::Update;
    // Position feedback as set (on unless an event turned it off: velocity-only hold).
    feed.position_feedback = mission.position_feedback();
    feed.position_error = mission.position_reference_ne() - position;
    feed.velocity =
        truth ? Eigen::Vector2d((body_to_ned(x.segment<3>(kPhi)) * x.segment<3>(kU)).head<2>()) : external_.velocity_ne;
    return feed;
  }
  if (!mission.velocity_feedback()) {
    feed.action = HorizontalFeed::Action::Trim;
    return feed;
  }
  if (!(vision.flow_valid || estimation_.velocity_filter_ready())) {
    feed.action = HorizontalFeed::Action::Hold;
    return feed;
  }
  feed.action = HorizontalFeed::Action::Update;
  feed.position_feedback = mission.position_feedback() && vision.snapshot_valid;
  feed.position_error = feed.position_feedback ? Eigen::Vector2d(-estimation_.estimate().snapshot_position)
                                               : Eigen::Vector2d::Zero();
  feed.velocity = estimation_.velocity();
  return feed;
}

HeightFeed EstimateSelection::height(const ContinuousState& x) const {
  HeightFeed feed;
  switch (config_.height_source) {
    case HeightSource::Truth: {
      const Eigen::Matrix3d R = body_to_ned(x.segment<3>(kPhi));
      feed.height = -x[kZ];
      feed.climb_rate = -(R * x.segment<3>(kU))[2];
      break;
    }
    case HeightSource::External:
      feed.height = external_.height;
      feed.climb_rate = external_.climb_rate;
      break;
    case HeightSource::Snapshot:
    case HeightSource::Bootstrap:
      feed.height = estimation_.height();
      feed.climb_rate = estimation_.climb_rate();
      break;
  }
  return feed;
}

double EstimateSelection::sensor_height(const ContinuousState& x) const {
  return config_.height_source == HeightSource::External ? external_.height : -x[kZ];
}

}  // namespace snaphover
