#include "sim/camera_stage.hpp"

#include <chrono>

#include "common/rotation.hpp"

namespace snaphover {

CameraStage::CameraStage(const ClosedLoopConfig& config, const Vibration& vibration, int delay_steps,
                         int steps_per_frame)
    : config_(config),
      camera_(config.camera_width, config.camera_height, config.camera_fov),
      renderer_(std::make_unique<Renderer>(camera_, Ground(config.texture, config.metres_per_texel),
                                            config.render.backend, config.render.threads)),
      vibration_(vibration),
      image_(static_cast<std::size_t>(config.camera_width) * static_cast<std::size_t>(config.camera_height), 0) {
  const int lookahead =
      config.overlap_render ? RenderAhead::lookahead_frames(delay_steps, steps_per_frame, kMaxLookahead) : 0;
  if (lookahead > 0)
    ahead_ = std::make_unique<RenderAhead>(lookahead, delay_steps, steps_per_frame, config.frame_rate, image_.size(),
                                           [this](const Helicopter& heli, double t, std::uint8_t* out) {
                                             render(heli, t, out);
                                           });
}

Eigen::Vector3d CameraStage::camera_position(const Eigen::Vector3d& position, const Eigen::Matrix3d& R,
                                             double t) const {
  Eigen::Vector3d camera = position;
  if (config_.vibration_enabled) camera += R * vibration_.offset_body(t);
  return camera;
}

void CameraStage::render(const Helicopter& heli, double t, std::uint8_t* out) {
  const HelicopterState s = heli.state();
  renderer_->render(camera_position(s.position_ned, body_to_ned(s.euler), t), s.euler, out);
}

void CameraStage::queue_ahead(int frame, int last_frame, const Helicopter& heli, const Controls& fill,
                              const WindSchedule& winds) {
  if (ahead_) ahead_->queue(frame, last_frame, heli, fill, winds);
}

CameraStage::Cost CameraStage::capture(int frame, double t, const Helicopter& heli) {
  Cost cost;
  if (ahead_) {
    RenderAhead::Cost ahead;
    const bool ready = ahead_->take(frame, heli.state_vector(), image_, ahead);
    cost.wait = ahead.wait;
    cost.render = ahead.render;
    cost.predict = ahead.predict;
    if (ready) return cost;
  }
  const auto t0 = std::chrono::steady_clock::now();
  render(heli, t, image_.data());
  cost.render += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  cost.serial = true;
  return cost;
}

}  // namespace snaphover
