// Renders the camera's view of the endless mirrored ground (SPEC section 5).
//
// One GL context per renderer, created and given the mipmapped texture once. Each frame draws
// the ground's visible footprint, computed in double precision relative to the camera, as one
// convex polygon with trilinear (mipmapped, isotropic) sampling; pixels that see no ground
// (above the horizon) are black. Gray = (R + G + B + 1) / 3 in integers, i.e. the average of
// the three channels rounded to nearest (sums are integers, so no ties occur).
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>

#include <Eigen/Core>

#include "render/camera.hpp"
#include "render/gl_context.hpp"
#include "render/ground.hpp"

namespace snaphover {

class Renderer {
 public:
  // backend: a GL backend name (gl_context.hpp: "auto", "osmesa", "egl", "egl-gpu"; "" =
  // $SNAPHOVER_GL, else auto). Throws std::invalid_argument for an unknown name and
  // std::runtime_error when the backend cannot start.
  Renderer(const Camera& camera, const Ground& ground, const std::string& backend = "");
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Fills height * width row-major intensities (row 0 = top of the image). Callable from any
  // thread: the context is made current for the call and released after it; calls on one
  // renderer are serialised. Throws std::invalid_argument if the pose is not finite or the
  // camera is not above the ground (z < 0 in NED).
  void render(const Eigen::Vector3d& position_ned, const Eigen::Vector3d& euler, std::uint8_t* gray_out);
  // The same view as height * width * 3 RGB bytes (the 24-bit render gray is averaged from).
  void render_rgb(const Eigen::Vector3d& position_ned, const Eigen::Vector3d& euler, std::uint8_t* rgb_out);

  const Camera& camera() const { return camera_; }
  double metres_per_texel() const { return metres_per_texel_; }
  const std::string& backend() const { return context_->backend(); }
  const GlInfo& gl_info() const { return context_->info(); }

 private:
  // Throws std::runtime_error in a forked child (its GL context lives in the parent).
  void check_process() const;
  // Draws one frame and returns the context's RGBA buffer (row 0 = top image row). Caller
  // holds mutex_, and must release the context after reading the buffer.
  const std::uint8_t* draw(const Eigen::Vector3d& position_ned, const Eigen::Vector3d& euler);
  // One frame under the lock with the context current; convert(rgba, pixel count) writes the
  // caller's output from the RGBA buffer (defined and instantiated in renderer.cpp).
  template <typename Convert>
  void render_converted(const Eigen::Vector3d& position_ned, const Eigen::Vector3d& euler, Convert convert);

  Camera camera_;
  double metres_per_texel_;
  double tile_north_;
  double tile_east_;
  std::unique_ptr<GlContext> context_;
  unsigned texture_id_ = 0;
  std::mutex mutex_;
  long owner_pid_;  // llvmpipe's threads do not survive fork(): only this process may render
  // Per-frame vertex arrays, reused (a clipped footprint has at most 4 + 5 vertices).
  float positions_[16 * 3] = {};
  float texcoords_[16 * 2] = {};
};

}  // namespace snaphover
