// The GL backends' drawing: the ground's visible footprint as one textured convex polygon
// (render/renderer.hpp says what every backend draws).
#include "render/gl_context.hpp"
#include "render/rasteriser.hpp"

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

namespace render_detail {

namespace {

class GlGroundRasteriser final : public GroundRasteriser {
 public:
  GlGroundRasteriser(const Camera& camera, const Ground& ground, const std::string& backend);
  ~GlGroundRasteriser() override;
  void draw(const CameraPose& pose, bool rgb, std::uint8_t* out) override;
  const RenderInfo& info() const override { return context_->info(); }
  void check_process() const override;
  std::vector<MipLevel> mip_levels() const override;

 private:
  // Draws one frame and returns the context's RGBA buffer (row 0 = top image row), with the
  // context current.
  const std::uint8_t* draw_rgba(const CameraPose& pose);

  Camera camera_;
  double tile_north_;
  double tile_east_;
  int levels_ = 0;
  std::unique_ptr<GlContext> context_;
  unsigned texture_id_ = 0;
  long owner_pid_;  // llvmpipe's threads do not survive fork(): only this process may render
  // Per-frame vertex arrays, reused (a clipped footprint has at most 4 + 5 vertices).
  float positions_[16 * 3] = {};
  float texcoords_[16 * 2] = {};
};

}  // namespace

void GlGroundRasteriser::check_process() const {
  if (!context_->usable_in_this_process())
    throw std::runtime_error("this Renderer was created in process " + std::to_string(owner_pid_) +
                             " and cannot render in this forked child (llvmpipe's rasteriser threads stayed "
                             "in the parent): create renderers inside each worker process, or use the "
                             "multiprocessing 'spawn' / 'forkserver' start method, or LP_NUM_THREADS=0");
}

GlGroundRasteriser::GlGroundRasteriser(const Camera& camera, const Ground& ground, const std::string& backend)
    : camera_(camera),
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
  for (int side = std::max(texture.width, texture.height); side > 0; side /= 2) ++levels_;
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
  draw_rgba(camera_.pose(Eigen::Vector3d(0.0, 0.0, -1.0), Eigen::Vector3d::Zero()));
  check_gl(gl, "Renderer warm-up frame");
}

GlGroundRasteriser::~GlGroundRasteriser() {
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

const std::uint8_t* GlGroundRasteriser::draw_rgba(const CameraPose& pose) {
  const double height = -pose.centre_ned.z();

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

void GlGroundRasteriser::draw(const CameraPose& pose, bool rgb, std::uint8_t* out) {
  CurrentContext current(*context_);
  const std::uint8_t* rgba = draw_rgba(pose);
  const std::size_t count = std::size_t(camera_.width()) * camera_.height();
  if (rgb) {
    for (std::size_t i = 0; i < count; ++i) {
      out[3 * i + 0] = rgba[4 * i + 0];
      out[3 * i + 1] = rgba[4 * i + 1];
      out[3 * i + 2] = rgba[4 * i + 2];
    }
  } else {
    for (std::size_t i = 0; i < count; ++i) {
      const unsigned sum = unsigned(rgba[4 * i]) + rgba[4 * i + 1] + rgba[4 * i + 2];
      out[i] = std::uint8_t((sum + 1u) / 3u);
    }
  }
}

std::vector<MipLevel> GlGroundRasteriser::mip_levels() const {
  CurrentContext current(*context_);
  const GlFunctions& gl = context_->gl();
  gl.BindTexture(GL_TEXTURE_2D, texture_id_);
  gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  std::vector<MipLevel> levels(static_cast<std::size_t>(levels_));
  for (int k = 0; k < levels_; ++k) {
    GLint w = 0, h = 0;
    gl.GetTexLevelParameteriv(GL_TEXTURE_2D, k, GL_TEXTURE_WIDTH, &w);
    gl.GetTexLevelParameteriv(GL_TEXTURE_2D, k, GL_TEXTURE_HEIGHT, &h);
    levels[k].width = w;
    levels[k].height = h;
    levels[k].rgba.resize(std::size_t(w) * h * 4);
    gl.GetTexImage(GL_TEXTURE_2D, k, GL_RGBA, GL_UNSIGNED_BYTE, levels[k].rgba.data());
  }
  check_gl(gl, "reading the mipmap levels");
  return levels;
}

}  // namespace render_detail

std::unique_ptr<render_detail::GroundRasteriser> render_detail::make_gl_rasteriser(const Camera& camera,
                                                                                   const Ground& ground,
                                                                                   const std::string& backend) {
  return std::make_unique<GlGroundRasteriser>(camera, ground, backend);
}

}  // namespace snaphover
