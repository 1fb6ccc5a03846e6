#include "render/renderer.hpp"

#include <unistd.h>

#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "common/check.hpp"

namespace snaphover {

namespace {

// Unbinds the context on every exit path of a frame.
class CurrentContext {
 public:
  explicit CurrentContext(GlContext& context) : context_(context) { context_.make_current(); }
  ~CurrentContext() { context_.release(); }
  CurrentContext(const CurrentContext&) = delete;
  CurrentContext& operator=(const CurrentContext&) = delete;

 private:
  GlContext& context_;
};

void check_gl(const GlFunctions& gl, const char* where) {
  const GLenum error = gl.GetError();
  if (error != GL_NO_ERROR)
    throw std::runtime_error(std::string("OpenGL error 0x") + std::to_string(error) + " in " + where);
}

struct Plane {  // points p with normal . p >= offset are kept
  Eigen::Vector3d normal;
  double offset;
};

// Sutherland-Hodgman clip of a convex polygon by one half-space; returns the new vertex count.
int clip_polygon(const Eigen::Vector3d* in, int n, const Plane& plane, Eigen::Vector3d* out) {
  int m = 0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d& a = in[i];
    const Eigen::Vector3d& b = in[(i + 1) % n];
    const double da = plane.normal.dot(a) - plane.offset;
    const double db = plane.normal.dot(b) - plane.offset;
    if (da >= 0.0) out[m++] = a;
    if ((da >= 0.0) != (db >= 0.0)) out[m++] = a + (b - a) * (da / (da - db));
  }
  return m;
}

}  // namespace

void Renderer::check_process() const {
  if (!context_->usable_in_this_process())
    throw std::runtime_error("this Renderer was created in process " + std::to_string(owner_pid_) +
                             " and cannot render in this forked child (llvmpipe's rasteriser threads stayed "
                             "in the parent): create renderers inside each worker process, or use the "
                             "multiprocessing 'spawn' / 'forkserver' start method, or LP_NUM_THREADS=0");
}

Renderer::Renderer(const Camera& camera, const Ground& ground, const std::string& backend)
    : camera_(camera),
      metres_per_texel_(ground.metres_per_texel()),
      tile_north_(ground.tile_north()),
      tile_east_(ground.tile_east()),
      context_(create_gl_context(camera.width(), camera.height(), backend)),
      owner_pid_(long(::getpid())) {
  const Texture& texture = ground.texture();
  texture.validate();
  CurrentContext current(*context_);
  const GlFunctions& gl = context_->gl();
  gl.Disable(GL_DITHER);
  gl.Disable(GL_DEPTH_TEST);
  gl.Disable(GL_CULL_FACE);
  gl.Disable(GL_BLEND);
  gl.Disable(GL_LIGHTING);
  gl.ClearColor(0.0f, 0.0f, 0.0f, 1.0f);
  gl.Viewport(0, 0, camera_.width(), camera_.height());

  GLint max_texture_size = 0;
  gl.GetIntegerv(GL_MAX_TEXTURE_SIZE, &max_texture_size);
  if (texture.width > max_texture_size || texture.height > max_texture_size)
    fail("texture of ", texture.height, " x ", texture.width, " texels exceeds this GL's maximum side of ",
         max_texture_size);
  gl.GenTextures(1, &texture_id_);
  gl.BindTexture(GL_TEXTURE_2D, texture_id_);
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  // Stored as RGBA8 whatever the source: llvmpipe's native texel layout, which sampled about
  // 10 % faster than L8 here (gray sources give R = G = B, so gray output is unchanged).
  std::vector<std::uint8_t> rgba(std::size_t(texture.width) * texture.height * 4, 255);
  for (std::size_t i = 0, n = std::size_t(texture.width) * texture.height; i < n; ++i)
    for (int k = 0; k < 3; ++k) rgba[4 * i + k] = texture.texels[i * texture.channels + (texture.channels == 1 ? 0 : k)];
  gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, texture.width, texture.height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
               rgba.data());
  gl.GenerateMipmap(GL_TEXTURE_2D);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_MIRRORED_REPEAT);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_MIRRORED_REPEAT);
  gl.TexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_REPLACE);
  gl.Enable(GL_TEXTURE_2D);

  gl.MatrixMode(GL_MODELVIEW);
  gl.LoadIdentity();
  gl.EnableClientState(GL_VERTEX_ARRAY);
  gl.EnableClientState(GL_TEXTURE_COORD_ARRAY);
  gl.VertexPointer(3, GL_FLOAT, 0, positions_);
  gl.TexCoordPointer(2, GL_FLOAT, 0, texcoords_);
  check_gl(gl, "Renderer setup");
  // One throw-away frame compiles llvmpipe's shaders now (~10 ms) rather than in the first
  // frame of a run, so every frame costs the same.
  draw(Eigen::Vector3d(0.0, 0.0, -1.0), Eigen::Vector3d::Zero());
  check_gl(gl, "Renderer warm-up frame");
}

Renderer::~Renderer() {
  if (!context_->usable_in_this_process()) {
    // A forked child: deleting the texture would wait for the parent's threads. Leave it.
    (void)context_.release();
    return;
  }
  try {
    CurrentContext current(*context_);
    context_->gl().DeleteTextures(1, &texture_id_);
  } catch (...) {
    // The context is destroyed next anyway; never throw from a destructor.
  }
}

const std::uint8_t* Renderer::draw(const Eigen::Vector3d& position_ned, const Eigen::Vector3d& euler) {
  const CameraPose pose = camera_.pose(position_ned, euler);
  const double height = -pose.centre_ned.z();
  if (!(height > 0.0))
    fail("camera must be above the ground (NED z < 0), got camera z = ", pose.centre_ned.z(), " m");

  // The visible ground: a large square around the nadir, clipped by the four image-border
  // planes (1 px outside the image) and a near plane, all relative to the camera centre.
  const Eigen::Matrix3d& r = pose.camera_to_ned;
  const double f = camera_.focal_px(), w = camera_.width(), h = camera_.height();
  const double cx = camera_.cx(), cy = camera_.cy(), margin = 1.0;
  const double reach = 1000.0 * height;
  const double z_near = 1e-3 * height;
  const std::array<Plane, 5> planes = {{
      {r * Eigen::Vector3d(0.0, f, cx + margin), 0.0},           // col >= -margin
      {r * Eigen::Vector3d(0.0, -f, w + margin - cx), 0.0},      // col <= W + margin
      {r * Eigen::Vector3d(-f, 0.0, cy + margin), 0.0},          // row >= -margin
      {r * Eigen::Vector3d(f, 0.0, h + margin - cy), 0.0},       // row <= H + margin
      {r.col(2), z_near},                                        // depth >= z_near
  }};
  Eigen::Vector3d buffer_a[16], buffer_b[16];
  buffer_a[0] = {-reach, -reach, height};
  buffer_a[1] = {reach, -reach, height};
  buffer_a[2] = {reach, reach, height};
  buffer_a[3] = {-reach, reach, height};
  int n = 4;
  Eigen::Vector3d* in = buffer_a;
  Eigen::Vector3d* out = buffer_b;
  for (const Plane& plane : planes) {
    n = clip_polygon(in, n, plane, out);
    std::swap(in, out);
    if (n == 0) break;
  }

  // Texture coordinates: s east, t south, in tiles, offset by an even number of tiles (the
  // mirrored period) so that the floats stay small wherever the camera is.
  const double s_camera = pose.centre_ned.y() / tile_east_;
  const double t_camera = -pose.centre_ned.x() / tile_north_;
  const double s_base = s_camera - 2.0 * std::floor(0.5 * s_camera);
  const double t_base = t_camera - 2.0 * std::floor(0.5 * t_camera);
  double max_depth = z_near;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d& p = in[i];
    positions_[3 * i + 0] = float(p.x());
    positions_[3 * i + 1] = float(p.y());
    positions_[3 * i + 2] = float(p.z());
    texcoords_[2 * i + 0] = float(s_base + p.y() / tile_east_);
    texcoords_[2 * i + 1] = float(t_base - p.x() / tile_north_);
    max_depth = std::max(max_depth, r.col(2).dot(p));
  }

  // Clip = P * R^T * p. The row of clip y is negated relative to the usual GL camera so that
  // the bottom-up GL framebuffer holds image row 0 first: buffer row k = image row k.
  const double near_gl = 0.5 * z_near, far_gl = 2.0 * max_depth;
  Eigen::Matrix4d projection = Eigen::Matrix4d::Zero();
  projection(0, 1) = 2.0 * f / w;
  projection(0, 2) = 2.0 * cx / w - 1.0;
  projection(1, 0) = -2.0 * f / h;
  projection(1, 2) = 2.0 * cy / h - 1.0;
  projection(2, 2) = (far_gl + near_gl) / (far_gl - near_gl);
  projection(2, 3) = -2.0 * far_gl * near_gl / (far_gl - near_gl);
  projection(3, 2) = 1.0;
  // A framebuffer object is rasterised without the y inversion Mesa gives window-system buffers
  // (OSMesa's): drawn with the usual GL camera (clip y up), it sees the same window
  // coordinates, so both backends give the same pixels; its context reverses the rows back.
  if (context_->flips_rows()) projection.row(1) *= -1.0;
  Eigen::Matrix4d world_to_camera = Eigen::Matrix4d::Identity();
  world_to_camera.topLeftCorner<3, 3>() = r.transpose();
  const Eigen::Matrix4d clip_from_world = projection * world_to_camera;  // column-major, as GL wants

  // The footprint covers the whole image unless a border ray misses the ground.
  bool covers_image = n > 0;
  for (const double u : {0.0, w})
    for (const double v : {0.0, h}) {
      const Eigen::Vector3d ray = r * Eigen::Vector3d(cy - v, u - cx, f);
      // Rays that meet the ground within reach (the polygon) keep the image covered.
      if (!(ray.z() > 0.0) || (ray.head<2>() * (height / ray.z())).cwiseAbs().maxCoeff() > reach)
        covers_image = false;
    }

  const GlFunctions& gl = context_->gl();
  gl.MatrixMode(GL_PROJECTION);
  gl.LoadMatrixd(clip_from_world.data());
  if (!covers_image) gl.Clear(GL_COLOR_BUFFER_BIT);
  if (n >= 3) gl.DrawArrays(GL_TRIANGLE_FAN, 0, n);
  return context_->finish_frame();
}

template <typename Convert>
void Renderer::render_converted(const Eigen::Vector3d& position_ned, const Eigen::Vector3d& euler, Convert convert) {
  check_process();
  std::lock_guard<std::mutex> lock(mutex_);
  CurrentContext current(*context_);
  convert(draw(position_ned, euler), std::size_t(camera_.width()) * camera_.height());
}

void Renderer::render(const Eigen::Vector3d& position_ned, const Eigen::Vector3d& euler,
                      std::uint8_t* gray_out) {
  render_converted(position_ned, euler, [gray_out](const std::uint8_t* rgba, std::size_t count) {
    for (std::size_t i = 0; i < count; ++i) {
      const unsigned sum = unsigned(rgba[4 * i]) + rgba[4 * i + 1] + rgba[4 * i + 2];
      gray_out[i] = std::uint8_t((sum + 1u) / 3u);
    }
  });
}

void Renderer::render_rgb(const Eigen::Vector3d& position_ned, const Eigen::Vector3d& euler,
                          std::uint8_t* rgb_out) {
  render_converted(position_ned, euler, [rgb_out](const std::uint8_t* rgba, std::size_t count) {
    for (std::size_t i = 0; i < count; ++i) {
      rgb_out[3 * i + 0] = rgba[4 * i + 0];
      rgb_out[3 * i + 1] = rgba[4 * i + 1];
      rgb_out[3 * i + 2] = rgba[4 * i + 2];
    }
  });
}

}  // namespace snaphover
