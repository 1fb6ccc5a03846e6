// Smoke test of the render library alone, for a build without OSMesa (scripts/check_egl_only.sh):
// the build reports its backends, an EGL renderer really draws (a no-op GL gives a black image)
// and puts the ground where the pinhole geometry says, and the absent backend and an unknown
// name fail with the messages users see.
//
//   render_smoke <expected backends, comma-separated, e.g. "egl">
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/camera.hpp"
#include "render/gl_context.hpp"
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
  const std::string expected = argc > 1 ? argv[1] : "egl";
  std::string built;
  for (const std::string& b : gl_backends_built()) built += (built.empty() ? "" : ",") + b;
  check(built == expected, "backends built: " + built + " (expected " + expected + ")");

  // A 64 x 64 texture, black west of its middle column and white east of it, 1 cm texels: the
  // boundary is at east y = 0.32 m. A level camera 1 m above (0.32 m east, 0.32 m south of the
  // origin) sees y in [-0.26, 0.90] m, inside the black [-0.32, 0.32) (the mirrored copy) and
  // the white [0.32, 0.96): image columns grow east, so the left half is black, the right white.
  Texture texture;
  texture.width = texture.height = 64;
  texture.channels = 1;
  texture.texels.resize(64 * 64);
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j) texture.texels[std::size_t(i) * 64 + j] = j < 32 ? 0 : 255;
  const Ground ground(texture, 0.01);
  const Camera camera(400, 400, 60.0 * 3.14159265358979323846 / 180.0);
  for (const std::string backend : {"egl", "auto"}) {
    Renderer renderer(camera, ground, backend);
    check(renderer.backend() == "egl", backend + " renders on " + renderer.backend() + " (" +
                                           renderer.gl_info().renderer + ", " + renderer.gl_info().version + ")");
    std::vector<std::uint8_t> image(400 * 400);
    renderer.render(Eigen::Vector3d(-0.32, 0.32, -1.0), Eigen::Vector3d::Zero(), image.data());
    double left = 0.0, right = 0.0;
    for (int r = 0; r < 400; ++r)
      for (int c = 0; c < 400; ++c) {
        if (c < 195) left += image[std::size_t(r) * 400 + c];
        if (c >= 205) right += image[std::size_t(r) * 400 + c];
      }
    left /= 400.0 * 195.0;
    right /= 400.0 * 195.0;
    check(left < 1.0 && right > 254.0, backend + ": west half black (mean " + std::to_string(left) +
                                           "), east half white (mean " + std::to_string(right) + ")");
  }
  if (expected.find("osmesa") == std::string::npos)
    check_throws<std::runtime_error>([&] { Renderer(camera, ground, "osmesa"); }, "libosmesa6-dev",
                                     "osmesa is refused with the package to install");
  check_throws<std::invalid_argument>([&] { Renderer(camera, ground, "vulkan"); }, "'auto', 'osmesa', 'egl', 'egl-gpu'",
                                      "an unknown backend lists the choices");
  std::printf("%s\n", failures ? "render smoke test FAILED" : "render smoke test passed");
  return failures ? 1 : 0;
}
