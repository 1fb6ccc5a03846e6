// Internal to render/: what a backend implements behind Renderer (renderer.hpp). Renderer
// checks the pose, holds the lock and picks the backend; a rasteriser only draws.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/backend.hpp"
#include "render/camera.hpp"
#include "render/ground.hpp"

namespace snaphover {

// The mipmap pyramid of a texture as every backend builds it: level 0 is the texture (gray
// copied to R = G = B), each next level halves the sides (rounded down, at least 1) and is the
// box average of the 2 x 2 texels it covers, in llvmpipe's 8-bit rounding (mipmaps.cpp; an odd
// side samples the level above bilinearly at the new texel's centre). RGBA8 texels, alpha
// 255, row-major, top row first.
struct MipLevel {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4
};
std::vector<MipLevel> build_mipmaps(const Texture& texture);

namespace render_detail {

// A backend that cannot start here (its library, vendor library or device is missing); the
// message names the library and what to install. auto moves on to the next backend on this
// error only (not, e.g., on the fork refusal, which any backend would give).
class BackendUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class GroundRasteriser {
 public:
  virtual ~GroundRasteriser() = default;
  // One frame of the view from `pose` (the camera above the ground, checked by the caller):
  // width * height gray bytes, or width * height * 3 RGB bytes when rgb; row 0 = top.
  virtual void draw(const CameraPose& pose, bool rgb, std::uint8_t* out) = 0;
  virtual const RenderInfo& info() const = 0;
  // Throws std::runtime_error when this process cannot draw with it (a forked child of the
  // process whose GL driver started threads).
  virtual void check_process() const {}
  // The texture's mipmap levels as this backend holds them (GL: read back from the driver).
  virtual std::vector<MipLevel> mip_levels() const = 0;
};

// The CPU backend (cpu_ground.cpp): always built. threads >= 1.
std::unique_ptr<GroundRasteriser> make_cpu_rasteriser(const Camera& camera, const Ground& ground, int threads);
// A GL backend ("osmesa", "egl", "egl-gpu"; gl_ground.cpp). Throws BackendUnavailable when the
// backend is not in this build or cannot start here.
std::unique_ptr<GroundRasteriser> make_gl_rasteriser(const Camera& camera, const Ground& ground,
                                                     const std::string& backend);
// The GL backends compiled in ("osmesa", "egl").
std::vector<std::string> gl_backends_compiled();
// What a context of a GL backend reports (a 16 x 16 context, made and destroyed).
RenderInfo gl_context_info(const std::string& backend);

}  // namespace render_detail
}  // namespace snaphover
