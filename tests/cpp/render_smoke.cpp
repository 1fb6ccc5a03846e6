// Smoke test of the render library alone, for builds without OSMesa or without any OpenGL
// (scripts/check_egl_only.sh): the build reports its backends, each renderer that should work
// really draws (a no-op GL gives a black image) and puts the ground where the pinhole geometry
// says, auto picks what it should, and the absent backends and an unknown name fail with the
// messages users see.
//
//   render_smoke <expected backends, comma-separated, e.g. "cpu,egl" or "cpu">
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/camera.hpp"
#include "render/backend.hpp"
#include "render/ground.hpp"
#include "render/renderer.hpp"

namespace {

int failures = 0;

void check(bool ok, const std::string& what) {
  std::printf("%s: %s\n", ok ? "ok  " : "FAIL", what.c_str());
  if (!ok) ++failures;
}

template <typename Exception, typename F>
void check_throws(F f, const std::string& words, const std::string& what) {
  try {
    f();
  } catch (const Exception& e) {
    check(std::string(e.what()).find(words) != std::string::npos, what + " (" + e.what() + ")");
    return;
  }
  check(false, what + ": no exception");
}

}  // namespace

int main(int argc, char** argv) {
  using namespace snaphover;
  const std::string expected = argc > 1 ? argv[1] : "cpu,egl";
  const bool has_egl = expected.find("egl") != std::string::npos;
  std::string built;
  for (const std::string& b : gl_backends_built()) built += (built.empty() ? "" : ",") + b;
  check(built == expected, "backends built: " + built + " (expected " + expected + ")");

  // A 64 x 64 texture of four quadrants, 1 cm texels: west (columns j < 32) adds 0, east 170;
  // north (rows i < 32) adds 0, south 85. The boundaries are at east y = 0.32 m and north
  // x = -0.32 m. A level camera 1 m above (-0.32, 0.32) sees +-0.58 m around it, inside the
  // quadrants and their mirrored copies (out to 0.64 m from the boundaries). Image columns grow
  // east and rows south, so the image's top-left quarter is 0, top-right 170, bottom-left 85
  // and bottom-right 255: a flipped, transposed or blank (no-op GL) image fails.
  Texture texture;
  texture.width = texture.height = 64;
  texture.channels = 1;
  texture.texels.resize(64 * 64);
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j) texture.texels[std::size_t(i) * 64 + j] = std::uint8_t((j < 32 ? 0 : 170) + (i < 32 ? 0 : 85));
  const Ground ground(texture, 0.01);
  const Camera camera(400, 400, 60.0 * 3.14159265358979323846 / 180.0);
  std::vector<std::string> backends = {"cpu", "auto"};
  if (has_egl) backends.push_back("egl");
  for (const std::string& backend : backends) {
    Renderer renderer(camera, ground, backend);
    // auto: a hardware EGL device where there is one (none on the CI machine), else cpu.
    const std::string expected_backend = backend == "auto" ? "cpu" : backend;
    check(renderer.backend() == expected_backend, backend + " renders on " + renderer.backend() + " (" +
                                                      renderer.gl_info().renderer + ", " +
                                                      renderer.gl_info().version + ")");
    std::vector<std::uint8_t> image(400 * 400);
    renderer.render(Eigen::Vector3d(-0.32, 0.32, -1.0), Eigen::Vector3d::Zero(), image.data());
    double quarter[2][2] = {{0.0, 0.0}, {0.0, 0.0}};  // [bottom][right]
    double count[2][2] = {{0.0, 0.0}, {0.0, 0.0}};
    for (int r = 0; r < 400; ++r)
      for (int c = 0; c < 400; ++c)
        if (std::abs(r - 200) > 5 && std::abs(c - 200) > 5) {
          quarter[r > 200][c > 200] += image[std::size_t(r) * 400 + c];
          count[r > 200][c > 200] += 1.0;
        }
    bool ok = true;
    std::string means;
    for (int b = 0; b < 2; ++b)
      for (int right = 0; right < 2; ++right) {
        const double mean = quarter[b][right] / count[b][right], expected_mean = 170.0 * right + 85.0 * b;
        ok = ok && std::abs(mean - expected_mean) < 1.0;
        means += (means.empty() ? "" : ", ") + std::to_string(mean);
      }
    check(ok, backend + ": quarters (top-left, top-right, bottom-left, bottom-right) = " + means +
                  ", expected 0, 170, 85, 255");
  }
  if (expected.find("osmesa") == std::string::npos)
    check_throws<std::runtime_error>([&] { Renderer(camera, ground, "osmesa"); }, "libosmesa6-dev",
                                     "osmesa is refused with the package to install");
  if (!has_egl)
    check_throws<std::runtime_error>([&] { Renderer(camera, ground, "egl"); }, "libegl-dev",
                                     "egl is refused with the package to install");
  check_throws<std::invalid_argument>([&] { Renderer(camera, ground, "vulkan"); },
                                      "'auto', 'cpu', 'osmesa', 'egl', 'egl-gpu'", "an unknown backend lists the choices");
  std::printf("%s\n", failures ? "render smoke test FAILED" : "render smoke test passed");
  return failures ? 1 : 0;
}
