// The telemetry recorders of the closed loop: they fill the rows of sim/records.hpp from the
// run's stages and the loop's state of the moment. Which source fills which channel, and when a
// channel stays NaN (no camera, a height not estimated by vision, no snapshot yet), is decided
// here; the channels themselves (names, fields, order) are declared in records.hpp.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "model/helicopter.hpp"
#include "sim/config.hpp"
#include "sim/frame_data.hpp"
#include "sim/records.hpp"

namespace snaphover {

class CameraStage;
class VisionFrontEnd;
class Estimation;
class ControllerStage;
class Mission;
class WindSchedule;

class TelemetryRecorder {
 public:
  // The stages the rows are read from, owned by the ClosedLoop (camera and vision null without
  // a camera); they must outlive the recorder.
  TelemetryRecorder(const ClosedLoopConfig& config, const CameraStage* camera, const VisionFrontEnd* vision,
                    const Estimation& estimation, const ControllerStage& controller, const Mission& mission,
                    const WindSchedule& winds);

  // The row of frame k at time t, after the estimators and the outer loop: the true state x,
  // this frame's measurement and vision gap (s; NaN: not vision-fed), the last servo command
  // and the wind of the frame's first step.
  CameraRecord camera(int frame, double t, const ContinuousState& x, const VisionMeasurement& m, double vision_gap,
                      const Controls& command, const Eigen::Vector3d& wind) const;
  // The row of one dynamics step at time t, before the step: the true state x, the step's
  // servo command and the servo outputs, its wind and the specific force the IMU read (zero
  // where it was not evaluated).
  DynamicsRecord dynamics(double t, const ContinuousState& x, const Controls& command, const Controls& servo,
                          const Eigen::Vector3d& wind, const Eigen::Vector3d& specific_force) const;
  // The row of a kept image (record_frames) of frame k at time t: the camera's image of the
  // frame (camera_height x camera_width), viewed, not copied.
  ImageRecord image(int frame, double t, const std::vector<std::uint8_t>& image) const;

 private:
  const ClosedLoopConfig& config_;
  const CameraStage* camera_;
  const VisionFrontEnd* vision_;
  const Estimation& estimation_;
  const ControllerStage& controller_;
  const Mission& mission_;
  const WindSchedule& winds_;
};

}  // namespace snaphover
