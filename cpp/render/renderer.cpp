#include "render/renderer.hpp"

#include <stdexcept>
#include <utility>

#include "common/check.hpp"
#include "render/rasteriser.hpp"

namespace snaphover {

namespace {

std::unique_ptr<render_detail::GroundRasteriser> make_rasteriser(const Camera& camera, const Ground& ground,
                                                                 const std::string& requested, int threads) {
  const std::string name = resolve_gl_backend(requested);
  if (name == "cpu") return render_detail::make_cpu_rasteriser(camera, ground, threads);
  if (name != "auto") return render_detail::make_gl_rasteriser(camera, ground, name);
  // auto: a hardware EGL device where there is one (the fast path on a GPU), else the CPU
  // backend (on a machine without a GPU llvmpipe spends several times its CPU time).
  try {
    return render_detail::make_gl_rasteriser(camera, ground, "egl-gpu");
  } catch (const render_detail::BackendUnavailable&) {
    return render_detail::make_cpu_rasteriser(camera, ground, threads);
  }
}

}  // namespace

Renderer::Renderer(const Camera& camera, const Ground& ground, const std::string& backend, int threads)
    : camera_(camera), metres_per_texel_(ground.metres_per_texel()), threads_(threads) {
  if (threads < 1 || threads > kMaxThreads) fail("threads must be in [1, ", kMaxThreads, "], got ", threads);
  ground.texture().validate();
  rasteriser_ = make_rasteriser(camera, ground, backend, threads);
}

Renderer::~Renderer() = default;

const std::string& Renderer::backend() const { return rasteriser_->info().backend; }
const RenderInfo& Renderer::gl_info() const { return rasteriser_->info(); }

std::vector<MipLevel> Renderer::mip_levels() {
  std::lock_guard<std::mutex> lock(mutex_);
  rasteriser_->check_process();
  return rasteriser_->mip_levels();
}

void Renderer::draw(const Eigen::Vector3d& position_ned, const Eigen::Vector3d& euler, bool rgb, std::uint8_t* out) {
  const CameraPose pose = camera_.pose(position_ned, euler);  // throws on a non-finite pose
  if (!(-pose.centre_ned.z() > 0.0))
    fail("camera must be above the ground (NED z < 0), got camera z = ", pose.centre_ned.z(), " m");
  rasteriser_->check_process();
  std::lock_guard<std::mutex> lock(mutex_);
  rasteriser_->draw(pose, rgb, out);
}

void Renderer::render(const Eigen::Vector3d& position_ned, const Eigen::Vector3d& euler, std::uint8_t* gray_out) {
  draw(position_ned, euler, /*rgb=*/false, gray_out);
}

void Renderer::render_rgb(const Eigen::Vector3d& position_ned, const Eigen::Vector3d& euler, std::uint8_t* rgb_out) {
  draw(position_ned, euler, /*rgb=*/true, rgb_out);
}

}  // namespace snaphover
