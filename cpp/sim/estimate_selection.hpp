// Which estimate feeds control, for both axes, in one place: the horizontal source (the
// mission's HorizontalSource: truth, the built-in vision, the user's estimate) and the height
// source (config HeightSource: truth, the vision height filter, the user's estimate) to the
// values the controller's outer loop and height loop take (sim/controller_stage.hpp).
#pragma once

#include <Eigen/Core>

#include "model/helicopter.hpp"
#include "sim/config.hpp"
#include "sim/frame_data.hpp"

namespace snaphover {

class Estimation;
class Mission;

// The outer loop's feed of one frame.
struct HorizontalFeed {
  enum class Action {
    Update,  // the outer loop runs on the error and velocity below
    Hold,    // no velocity measurement this frame: the last attitude command holds
    Trim,    // velocity damping off (vision): the trim attitude
  };
  Action action = Action::Hold;
  bool position_feedback = false;                             // the controller's, for this update
  Eigen::Vector2d position_error = Eigen::Vector2d::Zero();   // NED m: reference minus position
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();         // NED m/s
};

// The height loop's feed of one dynamics step.
struct HeightFeed {
  double height = kMissing;      // m
  double climb_rate = kMissing;  // m/s up
};

class EstimateSelection {
 public:
  // The estimators and the user's estimate are the ClosedLoop's; they must outlive this.
  EstimateSelection(const ClosedLoopConfig& config, const Estimation& estimation, const ExternalEstimate& external);

  // Once a frame. Truth (External): the true (the user's) position against the mission's
  // reference and the true (the user's) velocity, position feedback as the mission sets it.
  // Vision: the snapshot position (when valid and position feedback is on, else no position
  // error) and the estimated velocity; with no velocity measurement (no valid flow and the
  // IMU-aided velocity not ready) Hold; velocity damping off: Trim.
  HorizontalFeed horizontal(const Mission& mission, const VisionMeasurement& vision,
                            const ContinuousState& truth) const;
  // Every dynamics step. Truth: the true height and climb rate; External: the user's;
  // Snapshot, Bootstrap: the vision height filter's.
  HeightFeed height(const ContinuousState& truth) const;
  // The height sensor's reading that scales pixels to metres with a truth or external height
  // source (ScaleMode::Estimate; Estimation::correct): the user's height with External, else
  // the true height.
  double sensor_height(const ContinuousState& truth) const;

 private:
  const ClosedLoopConfig& config_;
  const Estimation& estimation_;
  const ExternalEstimate& external_;
};

}  // namespace snaphover
