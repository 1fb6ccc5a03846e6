// Renders the camera's view of the endless mirrored ground (docs/model.md § Camera and renderer).
//
// Every backend draws the same picture: each pixel's centre ray meets the ground plane (a
// homography of the pixel), the texture is sampled there from its box-filtered mip pyramid with
// trilinear (mipmapped, isotropic) filtering at the level of the pixel's footprint, in the
// mirrored tiling; pixels that see no ground (above the horizon) are black. Gray =
// (R + G + B + 1) / 3 in integers, i.e. the average of the three channels rounded to nearest
// (sums are integers, so no ties occur). Backends (backend.hpp): "cpu" samples on the CPU
// (cpu_ground.cpp); "osmesa", "egl", "egl-gpu" draw the ground's footprint as one textured
// polygon in OpenGL (gl_ground.cpp).
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "render/backend.hpp"
#include "render/camera.hpp"
#include "render/ground.hpp"

namespace snaphover {

struct MipLevel;
namespace render_detail {
class GroundRasteriser;
}

class Renderer {
 public:
  // The CPU backend's largest thread count.
  static constexpr int kMaxThreads = 64;

  // backend: a name from backend.hpp ("auto", "cpu", "osmesa", "egl", "egl-gpu"; "" =
  // $SNAPHOVER_GL, else auto). threads: the CPU backend's threads per frame, 1 to kMaxThreads
  // (the GL backends ignore it; llvmpipe has its own). Throws std::invalid_argument for an
  // unknown name or a bad thread count, std::runtime_error when the backend cannot start.
  Renderer(const Camera& camera, const Ground& ground, const std::string& backend = "", int threads = 1);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Fills height * width row-major intensities (row 0 = top of the image). Callable from any
  // thread; calls on one renderer are serialised. Throws std::invalid_argument if the pose is
  // not finite or the camera is not above the ground (z < 0 in NED).
  void render(const Eigen::Vector3d& position_ned, const Eigen::Vector3d& euler, std::uint8_t* gray_out);
  // The same view as height * width * 3 RGB bytes (the 24-bit render gray is averaged from).
  void render_rgb(const Eigen::Vector3d& position_ned, const Eigen::Vector3d& euler, std::uint8_t* rgb_out);

  const Camera& camera() const { return camera_; }
  double metres_per_texel() const { return metres_per_texel_; }
  int threads() const { return threads_; }
  const std::string& backend() const;
  const RenderInfo& gl_info() const;
  // The texture's mip pyramid as the backend holds it (GL: read back from the driver); for
  // tests of the pyramid against build_mipmaps().
  std::vector<MipLevel> mip_levels();

 private:
  void draw(const Eigen::Vector3d& position_ned, const Eigen::Vector3d& euler, bool rgb, std::uint8_t* out);

  Camera camera_;
  double metres_per_texel_;
  int threads_;
  std::unique_ptr<render_detail::GroundRasteriser> rasteriser_;
  std::mutex mutex_;
};

}  // namespace snaphover
