// The camera stage: the image of each frame, rendered from the vibrated camera pose, ahead
// of the loop on a worker thread where the servo delay allows it (sim/render_ahead.hpp),
// else now.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "env/vibration.hpp"
#include "model/helicopter.hpp"
#include "render/camera.hpp"
#include "render/renderer.hpp"
#include "sim/config.hpp"
#include "sim/render_ahead.hpp"
#include "sim/wind_schedule.hpp"

namespace snaphover {

class CameraStage {
 public:
  static constexpr int kMaxLookahead = 2;  // frames rendered ahead at most

  // delay_steps, steps_per_frame: the helicopter's command delay and the frame length, which
  // decide how far ahead frames can be rendered (none without config.overlap_render).
  CameraStage(const ClosedLoopConfig& config, const Vibration& vibration, int delay_steps, int steps_per_frame);

  double focal_px() const { return camera_.focal_px(); }
  int lookahead() const { return ahead_ ? ahead_->lookahead() : 0; }

  // The camera centre (NED) of a body at position with attitude R at time t: the rotor
  // vibration moves the camera, not the body.
  Eigen::Vector3d camera_position(const Eigen::Vector3d& position, const Eigen::Matrix3d& R, double t) const;

  // At the start of frame `frame`: queues the frames ahead of it not queued yet.
  void queue_ahead(int frame, int last_frame, const Helicopter& heli, const Controls& fill, const WindSchedule& winds);

  // Time spent on one frame's image (s); serial: it was rendered on the calling thread.
  struct Cost {
    double render = 0.0, wait = 0.0, predict = 0.0;
    bool serial = false;
  };
  // This frame's image (image()): the one rendered ahead if its predicted state is heli's bit
  // for bit, else rendered now.
  Cost capture(int frame, double t, const Helicopter& heli);
  const std::vector<std::uint8_t>& image() const { return image_; }
  // The renderer's OpenGL backend, vendor, renderer and version.
  const GlInfo& gl_info() const { return renderer_->gl_info(); }

 private:
  void render(const Helicopter& heli, double t, std::uint8_t* out);

  const ClosedLoopConfig& config_;
  Camera camera_;
  std::unique_ptr<Renderer> renderer_;
  Vibration vibration_;
  std::vector<std::uint8_t> image_;
  std::unique_ptr<RenderAhead> ahead_;  // last: its worker renders with the members above
};

}  // namespace snaphover
