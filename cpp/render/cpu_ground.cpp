// The CPU backend: the ground drawn without OpenGL, pixel by pixel, the way llvmpipe samples it
// (renderer.hpp says what every backend draws; docs/model.md § Camera and renderer).
//
// The ground is a plane, so each pixel centre's ground point, in texture coordinates (s, t)
// (tiles; s east, t south), is a homography of the pixel: s = N_s(u, v) / D(u, v) with N_s, N_t
// and D affine in the pixel position. Per 2 x 2 pixel block (as llvmpipe does: one level of
// detail per quad) the footprint is read from the differences of (s, t) to the block's right
// and lower neighbours, in level-0 texels: rho = max(|d(s, t)/dx|, |d(s, t)/dy|), lambda =
// log2 rho (llvmpipe's piecewise-linear log2), clamped to [0, last level]. The pixel is then
// the trilinear sample: bilinear in levels floor(lambda) and the next, blended by lambda's
// fraction; below lambda = 0 bilinear in level 0 (GL_LINEAR magnification gives the same).
//
// The mirrored tiling folds each coordinate into one tile, s' = min(s mod 2, 2 - s mod 2), and
// every level is stored with a one-texel mirrored border, so a bilinear footprint's four texels
// are always a 2 x 2 block of it. A gray texture keeps each such block in one 32-bit word (a
// texel with its right, lower and lower-right neighbours: four times the bytes, one memory
// read a footprint); an RGB texture one word a texel. Channels are filtered in float and
// rounded to nearest once (as GL's float sampling and its conversion to the 8-bit framebuffer);
// gray = (R + G + B + 1) / 3.
//
// Speed: eight pixels at a time with AVX2 where the CPU has it (chosen at run time; no -march
// needed), else one at a time with the same float operations in the same order and no fused
// multiply-add, so both give the same bytes (SNAPHOVER_CPU_SIMD=none forces the scalar path, for
// the test that compares them). Rows are split between `threads` threads, each row computed
// alone: any thread count gives the same image.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <cstdlib>
#include <limits>
#include <string>
#include <thread>
#include <utility>

#include "common/check.hpp"
#include "render/rasteriser.hpp"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define SNAPHOVER_CPU_X86 1
#endif

namespace snaphover::render_detail {

namespace {

constexpr int kMaxLevels = 16;  // 16384 texels a side: 15 levels

// llvmpipe's level-of-detail logarithm (its fast log2, used unless GALLIVM_PERF asks otherwise):
// for x = m 2^e with m in [1, 2), e + (m - 1), piecewise linear between powers of two (up to
// 0.086 below log2; a true log2 would move the blend between levels by up to 4 % and the
// pixels by several gray levels). Read straight from the bits, as the vector path does: 0
// gives -127 and denormals about that (magnification after the clamp), +inf 128 (the last
// level); NaN stays NaN (a footprint beyond the horizon; the clamp makes it level 0).
float fast_log2(float x) {
  if (x != x) return x;
  std::uint32_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  const int exponent = int((bits >> 23) & 0xffu) - 127;
  bits = (bits & 0x007fffffu) | 0x3f800000u;  // the mantissa, as a float in [1, 2)
  float m;
  std::memcpy(&m, &bits, sizeof m);
  return float(exponent) + (m - 1.0f);
}

// min and max as the SSE/AVX instructions define them (the second operand when either is NaN),
// so that both paths treat a NaN alike.
inline float min_ps(float a, float b) { return a < b ? a : b; }
inline float max_ps(float a, float b) { return a > b ? a : b; }

// The per-frame homography, in float per row: s = (s_row + s_u * u) / (d_row + d_u * u) for the
// pixel centre u = c + 0.5 of a row whose terms were evaluated (in double) at v = r + 0.5.
struct Homography {
  double s_u, s_v, s_1;
  double t_u, t_v, t_1;
  double d_u, d_v, d_1;
  // Whether every pixel (and each block's neighbour one pixel beyond the image) sees the ground
  // within the GL backends' reach: then no pixel needs the horizon test.
  bool covers_image = true;
  // For the horizon test: the ground point's horizontal offset from the camera over D.
  double x_u, x_v, x_1, y_u, y_v, y_1;
};

struct Level {
  int width = 0, height = 0;  // texels (the level's own, without the border)
  int stride = 0;             // width + 2: texels (RGBA) or 2 x 2 blocks (gray) a bordered row
  std::size_t offset = 0;     // index of the level's bordered texel (-1, -1) in the store
};

class CpuGround final : public GroundRasteriser {
 public:
  CpuGround(const Camera& camera, const Ground& ground, int threads);
  void draw(const CameraPose& pose, bool rgb, std::uint8_t* out) override;
  const RenderInfo& info() const override { return info_; }
  // Read back from the store (so the tests of the pyramid also check how it is stored).
  std::vector<MipLevel> mip_levels() const override;

 private:
  Homography homography(const CameraPose& pose) const;
  // Rows [row_begin, row_end) (row_begin even) into out.
  void draw_rows(const Homography& h, int row_begin, int row_end, bool rgb, std::uint8_t* out) const;
  // One row's pixels from their coordinates and their blocks' levels of detail.
  void sample_row(const float* s, const float* t, const float* lod, const std::uint8_t* valid, bool rgb,
                  std::uint8_t* out) const;

  Camera camera_;
  double tile_north_, tile_east_;
  int threads_;
  int channels_;  // 1: gray store (one 32-bit word a 2 x 2 block); 3: RGBA store (one word a texel)
  bool avx2_ = false;
  std::vector<Level> levels_;
  int last_level_ = 0;
  std::vector<std::uint32_t> gray_;  // channels_ == 1: bytes top-left, top-right, bottom-left, bottom-right
  std::vector<std::uint32_t> rgba_;  // channels_ == 3: bytes R, G, B, 255
  alignas(32) std::int32_t level_offset_[kMaxLevels] = {};
  RenderInfo info_;
};

bool cpu_has_avx2() {
#if defined(SNAPHOVER_CPU_X86)
  return __builtin_cpu_supports("avx2");
#else
  return false;
#endif
}

CpuGround::CpuGround(const Camera& camera, const Ground& ground, int threads)
    : camera_(camera),
      tile_north_(ground.tile_north()),
      tile_east_(ground.tile_east()),
      threads_(threads),
      channels_(ground.texture().channels),
      avx2_(cpu_has_avx2()) {
  const std::vector<MipLevel> mipmaps = build_mipmaps(ground.texture());
  if (std::getenv("SNAPHOVER_CPU_SIMD") != nullptr && std::string(std::getenv("SNAPHOVER_CPU_SIMD")) == "none")
    avx2_ = false;  // the scalar path, for the test that both give the same bytes
  if (mipmaps.size() > std::size_t(kMaxLevels)) fail("texture has too many mip levels: ", mipmaps.size());
  last_level_ = int(mipmaps.size()) - 1;
  std::size_t total = 0;
  for (const MipLevel& m : mipmaps) {
    Level level;
    level.width = m.width;
    level.height = m.height;
    level.stride = m.width + 2;
    level.offset = total;
    total += std::size_t(level.stride) * (m.height + 2);
    levels_.push_back(level);
  }
  if (total * 4 > std::size_t(std::numeric_limits<std::int32_t>::max()))
    fail("texture of ", ground.texture().height, " x ", ground.texture().width, " is too large for the cpu backend");
  std::vector<std::uint32_t>& store = channels_ == 1 ? gray_ : rgba_;
  store.assign(total, 0);
  for (std::size_t k = 0; k < mipmaps.size(); ++k) {
    const MipLevel& m = mipmaps[k];
    const Level& level = levels_[k];
    level_offset_[k] = std::int32_t(level.offset);
    for (int i = -1; i <= m.height; ++i) {
      const int row = std::clamp(i, 0, m.height - 1);  // the mirror's border repeats the edge texel
      for (int j = -1; j <= m.width; ++j) {
        const int col = std::clamp(j, 0, m.width - 1);
        const std::uint8_t* texel = &m.rgba[(std::size_t(row) * m.width + col) * 4];
        const std::size_t index = level.offset + std::size_t(i + 1) * level.stride + std::size_t(j + 1);
        if (channels_ == 1) {
          // This texel is the top-left of its own block, the top-right of the block to its left,
          // and so on (blocks start at bordered rows and columns 0 .. size).
          for (int di = 0; di < 2; ++di)
            for (int dj = 0; dj < 2; ++dj) {
              const int bi = i + 1 - di, bj = j + 1 - dj;  // the block's top-left, bordered
              if (bi < 0 || bj < 0 || bi > m.height || bj > m.width) continue;
              gray_[level.offset + std::size_t(bi) * level.stride + std::size_t(bj)] |=
                  std::uint32_t(texel[0]) << (8 * (2 * di + dj));
            }
        } else {
          rgba_[index] = std::uint32_t(texel[0]) | std::uint32_t(texel[1]) << 8 | std::uint32_t(texel[2]) << 16 |
                         0xff000000u;
        }
      }
    }
  }
  info_.backend = "cpu";
  info_.vendor = "snaphover";
  info_.renderer = std::string("cpu (") + (avx2_ ? "avx2" : "scalar") + ", " + std::to_string(threads_) +
                   (threads_ == 1 ? " thread)" : " threads)");
  info_.version = "mipmapped trilinear, isotropic, one level of detail per 2 x 2 block";
}

std::vector<MipLevel> CpuGround::mip_levels() const {
  std::vector<MipLevel> out;
  for (const Level& level : levels_) {
    MipLevel m;
    m.width = level.width;
    m.height = level.height;
    m.rgba.resize(std::size_t(m.width) * m.height * 4);
    for (int i = 0; i < m.height; ++i)
      for (int j = 0; j < m.width; ++j) {
        // Texel (i, j) is bordered texel (i + 1, j + 1): the top-left byte of its gray block.
        const std::size_t index = level.offset + std::size_t(i + 1) * level.stride + std::size_t(j + 1);
        const std::uint32_t word = channels_ == 1 ? (gray_[index] & 0xffu) * 0x010101u : rgba_[index];
        std::uint8_t* texel = &m.rgba[(std::size_t(i) * m.width + j) * 4];
        for (int ch = 0; ch < 3; ++ch) texel[ch] = std::uint8_t(word >> (8 * ch));
        texel[3] = 255;
      }
    out.push_back(std::move(m));
  }
  return out;
}

Homography CpuGround::homography(const CameraPose& pose) const {
  // The ray of image point (u, v) in NED: R (cy - v, u - cx, f) = R.col(1) u - R.col(0) v + k.
  const Eigen::Matrix3d& r = pose.camera_to_ned;
  const double f = camera_.focal_px(), cx = camera_.cx(), cy = camera_.cy();
  const Eigen::Vector3d ray_u = r.col(1), ray_v = -r.col(0), ray_1 = r.col(0) * cy - r.col(1) * cx + r.col(2) * f;
  const double height = -pose.centre_ned.z();
  // Texture coordinates relative to the camera's point, offset by an even number of tiles (the
  // mirrored period) so that the floats stay small wherever the camera is:
  //   s = s_base + h ray_y / (D tile_east),  t = t_base - h ray_x / (D tile_north),  D = ray_z.
  const double s_camera = pose.centre_ned.y() / tile_east_, t_camera = -pose.centre_ned.x() / tile_north_;
  const double s_base = s_camera - 2.0 * std::floor(0.5 * s_camera);
  const double t_base = t_camera - 2.0 * std::floor(0.5 * t_camera);
  const double ks = height / tile_east_, kt = -height / tile_north_;
  Homography h;
  h.d_u = ray_u.z();
  h.d_v = ray_v.z();
  h.d_1 = ray_1.z();
  h.s_u = ks * ray_u.y() + s_base * h.d_u;
  h.s_v = ks * ray_v.y() + s_base * h.d_v;
  h.s_1 = ks * ray_1.y() + s_base * h.d_1;
  h.t_u = kt * ray_u.x() + t_base * h.d_u;
  h.t_v = kt * ray_v.x() + t_base * h.d_v;
  h.t_1 = kt * ray_1.x() + t_base * h.d_1;
  h.x_u = ray_u.x(), h.x_v = ray_v.x(), h.x_1 = ray_1.x();
  h.y_u = ray_u.y(), h.y_v = ray_v.y(), h.y_1 = ray_1.y();
  // The GL backends draw the ground out to 1000 heights from the camera. D and the offsets are
  // affine in (u, v), so checking the corners (one pixel beyond the image, where the last
  // blocks' neighbours are) covers the whole image.
  const double w = camera_.width(), hh = camera_.height();
  for (const double u : {-1.0, w + 2.0})
    for (const double v : {-1.0, hh + 2.0}) {
      const double d = h.d_u * u + h.d_v * v + h.d_1;
      const double x = h.x_u * u + h.x_v * v + h.x_1, y = h.y_u * u + h.y_v * v + h.y_1;
      if (!(d > 0.0) || std::abs(x) > 1000.0 * d || std::abs(y) > 1000.0 * d) h.covers_image = false;
    }
  return h;
}

// Coordinates (s, t) of one row's pixel centres, columns [0, n); valid (when not null) says
// which see the ground. Plain float arithmetic that the compiler may vectorise: the same
// operations whatever the vector width.
void row_coordinates(const Homography& h, int row, int n, float* s, float* t, std::uint8_t* valid) {
  const double v = row + 0.5;
  const float s_row = float(h.s_v * v + h.s_1), t_row = float(h.t_v * v + h.t_1), d_row = float(h.d_v * v + h.d_1);
  const float s_u = float(h.s_u), t_u = float(h.t_u), d_u = float(h.d_u);
  for (int c = 0; c < n; ++c) {
    const float u = float(c) + 0.5f;
    const float inverse = 1.0f / (d_row + d_u * u);
    s[c] = (s_row + s_u * u) * inverse;
    t[c] = (t_row + t_u * u) * inverse;
  }
  if (valid == nullptr) return;
  for (int c = 0; c < n; ++c) {
    const double u = c + 0.5;
    const double d = h.d_u * u + h.d_v * v + h.d_1;
    const double x = h.x_u * u + h.x_v * v + h.x_1, y = h.y_u * u + h.y_v * v + h.y_1;
    valid[c] = d > 0.0 && std::abs(x) <= 1000.0 * d && std::abs(y) <= 1000.0 * d;
  }
}

// Level of detail of blocks [0, quads) of a row pair (top: s0, t0; bottom: s1, t1), clamped to
// [0, last_level]; W, H: level 0's size in texels.
void block_lod(const float* s0, const float* t0, const float* s1, const float* t1, int quads, float W, float H,
               int last_level, float* lod) {
  const float top = float(last_level);
  for (int q = 0; q < quads; ++q) {
    const int c = 2 * q;
    const float dudx = (s0[c + 1] - s0[c]) * W, dvdx = (t0[c + 1] - t0[c]) * H;
    const float dudy = (s1[c] - s0[c]) * W, dvdy = (t1[c] - t0[c]) * H;
    const float rho2 = std::max(dudx * dudx + dvdx * dvdx, dudy * dudy + dvdy * dvdy);
    const float lambda = 0.5f * fast_log2(rho2);
    lod[q] = lambda > 0.0f ? min_ps(lambda, top) : 0.0f;  // NaN (a block beyond the horizon) -> 0
  }
}

// ---- sampling, one pixel at a time (every CPU) -------------------------------------------

struct Footprint {  // one level's bilinear footprint: the top-left texel's index and weights
  std::int32_t index;
  float wu, wv;
};

// The mirrored tiling: s (tiles) into [0, 1]. A coordinate that is not finite (a pose so far
// out that the float overflows) comes out 0: wrong texels, never memory outside the level.
inline float fold(float s) {
  const float s2 = s - 2.0f * std::floor(s * 0.5f);
  return min_ps(max_ps(min_ps(s2, 2.0f - s2), 0.0f), 1.0f);
}

inline Footprint footprint(const Level& level, std::int32_t offset, float s1, float t1) {
  const float u = s1 * float(level.width) - 0.5f, v = t1 * float(level.height) - 0.5f;
  const float fu = std::floor(u), fv = std::floor(v);
  const std::int32_t i = std::int32_t(fu), j = std::int32_t(fv);  // -1 .. size - 1: the border takes -1
  return {offset + (j + 1) * level.stride + (i + 1), u - fu, v - fv};
}

inline float bilinear(float a, float b, float c, float d, float wu, float wv) {
  const float top = a + wu * (b - a), bottom = c + wu * (d - c);
  return top + wv * (bottom - top);
}

inline std::uint8_t to_byte(float value) { return std::uint8_t(std::lrint(value)); }  // nearest, ties even

}  // namespace

#if defined(SNAPHOVER_CPU_X86)
namespace {

// ---- sampling, eight pixels at a time (AVX2) ----------------------------------------------
// The same operations as the scalar path, lane by lane.

// row_coordinates' first loop, eight pixels at a time (the same operations).
__attribute__((target("avx2"))) void row_coordinates_avx2(const Homography& h, int row, int n, float* s, float* t) {
  const double v = row + 0.5;
  const __m256 s_row = _mm256_set1_ps(float(h.s_v * v + h.s_1)), t_row = _mm256_set1_ps(float(h.t_v * v + h.t_1));
  const __m256 d_row = _mm256_set1_ps(float(h.d_v * v + h.d_1));
  const __m256 s_u = _mm256_set1_ps(float(h.s_u)), t_u = _mm256_set1_ps(float(h.t_u)), d_u = _mm256_set1_ps(float(h.d_u));
  const __m256 one = _mm256_set1_ps(1.0f);
  __m256 u = _mm256_setr_ps(0.5f, 1.5f, 2.5f, 3.5f, 4.5f, 5.5f, 6.5f, 7.5f);  // exact: c + 0.5
  for (int c = 0; c < n; c += 8, u = _mm256_add_ps(u, _mm256_set1_ps(8.0f))) {
    const __m256 inverse = _mm256_div_ps(one, _mm256_add_ps(d_row, _mm256_mul_ps(d_u, u)));
    _mm256_storeu_ps(s + c, _mm256_mul_ps(_mm256_add_ps(s_row, _mm256_mul_ps(s_u, u)), inverse));
    _mm256_storeu_ps(t + c, _mm256_mul_ps(_mm256_add_ps(t_row, _mm256_mul_ps(t_u, u)), inverse));
  }
}

// Columns 2q (even) and 2q + 1 (odd) of 16 floats, in block order.
__attribute__((target("avx2"))) inline void split(const float* p, __m256& even, __m256& odd) {
  const __m256i order = _mm256_setr_epi32(0, 1, 4, 5, 2, 3, 6, 7);
  const __m256 a = _mm256_loadu_ps(p), b = _mm256_loadu_ps(p + 8);
  even = _mm256_castsi256_ps(_mm256_permutevar8x32_epi32(_mm256_castps_si256(_mm256_shuffle_ps(a, b, 0x88)), order));
  odd = _mm256_castsi256_ps(_mm256_permutevar8x32_epi32(_mm256_castps_si256(_mm256_shuffle_ps(a, b, 0xdd)), order));
}

// block_lod, eight blocks at a time (the same operations).
__attribute__((target("avx2"))) void block_lod_avx2(const float* s0, const float* t0, const float* s1, const float* t1,
                                                    int quads, float W, float H, int last_level, float* lod) {
  const __m256 w = _mm256_set1_ps(W), h = _mm256_set1_ps(H), top = _mm256_set1_ps(float(last_level));
  for (int q = 0; q < quads; q += 8) {
    __m256 s0e, s0o, t0e, t0o, s1e, s1o, t1e, t1o;
    split(s0 + 2 * q, s0e, s0o);
    split(t0 + 2 * q, t0e, t0o);
    split(s1 + 2 * q, s1e, s1o);
    split(t1 + 2 * q, t1e, t1o);
    const __m256 dudx = _mm256_mul_ps(_mm256_sub_ps(s0o, s0e), w), dvdx = _mm256_mul_ps(_mm256_sub_ps(t0o, t0e), h);
    const __m256 dudy = _mm256_mul_ps(_mm256_sub_ps(s1e, s0e), w), dvdy = _mm256_mul_ps(_mm256_sub_ps(t1e, t0e), h);
    const __m256 rho2 = _mm256_max_ps(_mm256_add_ps(_mm256_mul_ps(dudx, dudx), _mm256_mul_ps(dvdx, dvdx)),
                                      _mm256_add_ps(_mm256_mul_ps(dudy, dudy), _mm256_mul_ps(dvdy, dvdy)));
    // fast_log2: exponent + (mantissa - 1), NaN kept.
    const __m256i bits = _mm256_castps_si256(rho2);
    const __m256 exponent = _mm256_cvtepi32_ps(
        _mm256_sub_epi32(_mm256_and_si256(_mm256_srli_epi32(bits, 23), _mm256_set1_epi32(0xff)), _mm256_set1_epi32(127)));
    const __m256 mantissa = _mm256_castsi256_ps(
        _mm256_or_si256(_mm256_and_si256(bits, _mm256_set1_epi32(0x007fffff)), _mm256_set1_epi32(0x3f800000)));
    __m256 log2 = _mm256_add_ps(exponent, _mm256_sub_ps(mantissa, _mm256_set1_ps(1.0f)));
    log2 = _mm256_blendv_ps(rho2, log2, _mm256_cmp_ps(rho2, rho2, _CMP_ORD_Q));
    const __m256 lambda = _mm256_mul_ps(_mm256_set1_ps(0.5f), log2);
    // lambda > 0 ? min(lambda, top) : 0, NaN -> 0
    const __m256 clamped = _mm256_and_ps(_mm256_min_ps(lambda, top), _mm256_cmp_ps(lambda, _mm256_setzero_ps(), _CMP_GT_OQ));
    _mm256_storeu_ps(lod + q, clamped);
  }
}

struct Lanes {
  __m256i index;
  __m256 wu, wv;
  __m256i stride;
};

__attribute__((target("avx2"))) inline __m256 fold8(__m256 s) {
  const __m256 s2 =
      _mm256_sub_ps(s, _mm256_mul_ps(_mm256_set1_ps(2.0f), _mm256_floor_ps(_mm256_mul_ps(s, _mm256_set1_ps(0.5f)))));
  const __m256 folded = _mm256_max_ps(_mm256_min_ps(s2, _mm256_sub_ps(_mm256_set1_ps(2.0f), s2)), _mm256_setzero_ps());
  return _mm256_min_ps(folded, _mm256_set1_ps(1.0f));
}

// Each lane's entry of a table of 16 (two registers: entries 0-7, 8-15).
__attribute__((target("avx2"))) inline __m256i lookup16(__m256i low, __m256i high, __m256i index) {
  const __m256i from_high = _mm256_cmpgt_epi32(index, _mm256_set1_epi32(7));
  return _mm256_blendv_epi8(_mm256_permutevar8x32_epi32(low, index), _mm256_permutevar8x32_epi32(high, index),
                            from_high);
}

__attribute__((target("avx2"))) inline Lanes footprint8(__m256i level, __m256i width0, __m256i height0,
                                                        __m256i offsets_low, __m256i offsets_high, __m256 s1,
                                                        __m256 t1) {
  const __m256i one = _mm256_set1_epi32(1);
  const __m256i width = _mm256_max_epi32(_mm256_srlv_epi32(width0, level), one);
  const __m256i height = _mm256_max_epi32(_mm256_srlv_epi32(height0, level), one);
  const __m256i stride = _mm256_add_epi32(width, _mm256_set1_epi32(2));
  const __m256 half = _mm256_set1_ps(0.5f);
  const __m256 u = _mm256_sub_ps(_mm256_mul_ps(s1, _mm256_cvtepi32_ps(width)), half);
  const __m256 v = _mm256_sub_ps(_mm256_mul_ps(t1, _mm256_cvtepi32_ps(height)), half);
  const __m256 fu = _mm256_floor_ps(u), fv = _mm256_floor_ps(v);
  const __m256i i = _mm256_add_epi32(_mm256_cvttps_epi32(fu), one);
  const __m256i j = _mm256_add_epi32(_mm256_cvttps_epi32(fv), one);
  const __m256i offset = lookup16(offsets_low, offsets_high, level);
  Lanes lanes;
  lanes.index = _mm256_add_epi32(offset, _mm256_add_epi32(_mm256_mullo_epi32(j, stride), i));
  lanes.wu = _mm256_sub_ps(u, fu);
  lanes.wv = _mm256_sub_ps(v, fv);
  lanes.stride = stride;
  return lanes;
}

__attribute__((target("avx2"))) inline __m256 bilinear8(__m256 a, __m256 b, __m256 c, __m256 d, __m256 wu, __m256 wv) {
  const __m256 top = _mm256_add_ps(a, _mm256_mul_ps(wu, _mm256_sub_ps(b, a)));
  const __m256 bottom = _mm256_add_ps(c, _mm256_mul_ps(wu, _mm256_sub_ps(d, c)));
  return _mm256_add_ps(top, _mm256_mul_ps(wv, _mm256_sub_ps(bottom, top)));
}

// Eight 32-bit words at the lanes' indices. Eight loads: faster than vpgatherdd where gathers
// are microcoded (AMD Zen 2 here: 1.4x the frame), and no slower where they are not.
__attribute__((target("avx2"))) inline __m256i gather8(const std::uint32_t* store, __m256i index) {
  alignas(32) std::int32_t at[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(at), index);
  return _mm256_setr_epi32(int(store[at[0]]), int(store[at[1]]), int(store[at[2]]), int(store[at[3]]),
                           int(store[at[4]]), int(store[at[5]]), int(store[at[6]]), int(store[at[7]]));
}

// Gray store: each gathered 32-bit word holds the footprint's 2 x 2 block.
__attribute__((target("avx2"))) inline __m256 sample_gray8(const std::uint32_t* store, const Lanes& f) {
  const __m256i mask = _mm256_set1_epi32(0xff);
  const __m256i block = gather8(store, f.index);
  const __m256 a = _mm256_cvtepi32_ps(_mm256_and_si256(block, mask));
  const __m256 b = _mm256_cvtepi32_ps(_mm256_and_si256(_mm256_srli_epi32(block, 8), mask));
  const __m256 c = _mm256_cvtepi32_ps(_mm256_and_si256(_mm256_srli_epi32(block, 16), mask));
  const __m256 d = _mm256_cvtepi32_ps(_mm256_srli_epi32(block, 24));
  return bilinear8(a, b, c, d, f.wu, f.wv);
}

__attribute__((target("avx2"))) inline __m256 channel8(__m256i texels, __m128i shift) {
  return _mm256_cvtepi32_ps(_mm256_and_si256(_mm256_srl_epi32(texels, shift), _mm256_set1_epi32(0xff)));
}

// RGBA store: the three channels of the footprint.
__attribute__((target("avx2"))) inline void sample_rgba8(const std::uint32_t* store, const Lanes& f, __m256 out[3]) {
  const int* base = reinterpret_cast<const int*>(store);
  const __m256i one = _mm256_set1_epi32(1);
  const __m256i below = _mm256_add_epi32(f.index, f.stride);
  const __m256i p00 = _mm256_i32gather_epi32(base, f.index, 4);
  const __m256i p10 = _mm256_i32gather_epi32(base, _mm256_add_epi32(f.index, one), 4);
  const __m256i p01 = _mm256_i32gather_epi32(base, below, 4);
  const __m256i p11 = _mm256_i32gather_epi32(base, _mm256_add_epi32(below, one), 4);
  for (int k = 0; k < 3; ++k) {
    const __m128i shift = _mm_cvtsi32_si128(8 * k);
    out[k] = bilinear8(channel8(p00, shift), channel8(p10, shift), channel8(p01, shift), channel8(p11, shift), f.wu,
                       f.wv);
  }
}

__attribute__((target("avx2"))) void sample_row_avx2(const float* s, const float* t, const float* lod, int n,
                                                     const Level* levels, int last_level,
                                                     const std::int32_t* offsets, const std::uint32_t* gray,
                                                     const std::uint32_t* rgba, bool rgb, std::uint8_t* out) {
  const __m256i w0 = _mm256_set1_epi32(levels[0].width), h0 = _mm256_set1_epi32(levels[0].height);
  const __m256i offsets_low = _mm256_load_si256(reinterpret_cast<const __m256i*>(offsets));
  const __m256i offsets_high = _mm256_load_si256(reinterpret_cast<const __m256i*>(offsets + 8));
  const __m256i top = _mm256_set1_epi32(last_level), one = _mm256_set1_epi32(1);
  const __m256i pairs = _mm256_setr_epi32(0, 0, 1, 1, 2, 2, 3, 3);
  alignas(32) std::int32_t values[3][8];
  for (int c = 0; c < n; c += 8) {
    const __m256 s1 = fold8(_mm256_loadu_ps(s + c)), t1 = fold8(_mm256_loadu_ps(t + c));
    const __m256 lambda = _mm256_permutevar8x32_ps(_mm256_castps128_ps256(_mm_loadu_ps(lod + c / 2)), pairs);
    const __m256i level0 = _mm256_cvttps_epi32(lambda);  // lambda >= 0: floor
    const __m256 fraction = _mm256_sub_ps(lambda, _mm256_cvtepi32_ps(level0));
    const __m256i level1 = _mm256_min_epi32(_mm256_add_epi32(level0, one), top);
    const Lanes f0 = footprint8(level0, w0, h0, offsets_low, offsets_high, s1, t1);
    const Lanes f1 = footprint8(level1, w0, h0, offsets_low, offsets_high, s1, t1);
    const int count = std::min(8, n - c);
    if (gray != nullptr) {
      const __m256 v0 = sample_gray8(gray, f0), v1 = sample_gray8(gray, f1);
      const __m256 v = _mm256_add_ps(v0, _mm256_mul_ps(fraction, _mm256_sub_ps(v1, v0)));
      const __m256i words = _mm256_cvtps_epi32(v);
      if (!rgb && count == 8) {
        const __m128i shorts = _mm_packus_epi32(_mm256_castsi256_si128(words), _mm256_extracti128_si256(words, 1));
        _mm_storel_epi64(reinterpret_cast<__m128i*>(out + c), _mm_packus_epi16(shorts, shorts));
        continue;
      }
      _mm256_store_si256(reinterpret_cast<__m256i*>(values[0]), words);
      for (int k = 0; k < count; ++k) {
        const std::uint8_t g = std::uint8_t(values[0][k]);
        if (rgb) {
          out[3 * (c + k)] = out[3 * (c + k) + 1] = out[3 * (c + k) + 2] = g;
        } else {
          out[c + k] = g;
        }
      }
    } else {
      __m256 a[3], b[3];
      sample_rgba8(rgba, f0, a);
      sample_rgba8(rgba, f1, b);
      for (int ch = 0; ch < 3; ++ch)
        _mm256_store_si256(reinterpret_cast<__m256i*>(values[ch]),
                           _mm256_cvtps_epi32(_mm256_add_ps(a[ch], _mm256_mul_ps(fraction, _mm256_sub_ps(b[ch], a[ch])))));
      for (int k = 0; k < count; ++k) {
        if (rgb) {
          for (int ch = 0; ch < 3; ++ch) out[3 * (c + k) + ch] = std::uint8_t(values[ch][k]);
        } else {
          const unsigned sum = unsigned(values[0][k] + values[1][k] + values[2][k]);
          out[c + k] = std::uint8_t((sum + 1u) / 3u);
        }
      }
    }
  }
}

}  // namespace
#endif

namespace {

void sample_row_scalar(const float* s, const float* t, const float* lod, int n, const std::vector<Level>& levels,
                       int last_level, const std::int32_t* offsets, const std::uint32_t* gray,
                       const std::uint32_t* rgba, bool rgb, std::uint8_t* out) {
  for (int c = 0; c < n; ++c) {
    const float s1 = fold(s[c]), t1 = fold(t[c]);
    const float lambda = lod[c / 2];
    const int level0 = int(lambda);
    const float fraction = lambda - float(level0);
    const int level1 = std::min(level0 + 1, last_level);
    const Footprint f0 = footprint(levels[level0], offsets[level0], s1, t1);
    const Footprint f1 = footprint(levels[level1], offsets[level1], s1, t1);
    if (gray != nullptr) {
      auto sample = [gray](const Footprint& f) {
        const std::uint32_t block = gray[f.index];
        return bilinear(float(block & 0xffu), float((block >> 8) & 0xffu), float((block >> 16) & 0xffu),
                        float(block >> 24), f.wu, f.wv);
      };
      const float v0 = sample(f0), v1 = sample(f1);
      const std::uint8_t g = to_byte(v0 + fraction * (v1 - v0));
      if (rgb) {
        out[3 * c] = out[3 * c + 1] = out[3 * c + 2] = g;
      } else {
        out[c] = g;
      }
    } else {
      unsigned sum = 0;
      for (int ch = 0; ch < 3; ++ch) {
        auto sample = [rgba, ch](const Footprint& f, int stride) {
          const std::uint32_t* p = rgba + f.index;
          auto channel = [ch](std::uint32_t texel) { return float((texel >> (8 * ch)) & 0xffu); };
          return bilinear(channel(p[0]), channel(p[1]), channel(p[stride]), channel(p[stride + 1]), f.wu, f.wv);
        };
        const float v0 = sample(f0, levels[level0].stride), v1 = sample(f1, levels[level1].stride);
        const std::uint8_t value = to_byte(v0 + fraction * (v1 - v0));
        if (rgb) out[3 * c + ch] = value;
        sum += value;
      }
      if (!rgb) out[c] = std::uint8_t((sum + 1u) / 3u);
    }
  }
}

}  // namespace

void CpuGround::sample_row(const float* s, const float* t, const float* lod, const std::uint8_t* valid, bool rgb,
                           std::uint8_t* out) const {
  const int n = camera_.width();
  const std::uint32_t* gray = channels_ == 1 ? gray_.data() : nullptr;
  const std::uint32_t* rgba = channels_ == 1 ? nullptr : rgba_.data();
#if defined(SNAPHOVER_CPU_X86)
  if (avx2_) {
    sample_row_avx2(s, t, lod, n, levels_.data(), last_level_, level_offset_, gray, rgba, rgb, out);
  } else
#endif
  {
    sample_row_scalar(s, t, lod, n, levels_, last_level_, level_offset_, gray, rgba, rgb, out);
  }
  if (valid != nullptr) {
    const int bytes = rgb ? 3 : 1;
    for (int c = 0; c < n; ++c)
      if (!valid[c]) std::memset(out + std::size_t(c) * bytes, 0, std::size_t(bytes));  // no ground: black
  }
}

void CpuGround::draw_rows(const Homography& h, int row_begin, int row_end, bool rgb, std::uint8_t* out) const {
  const int width = camera_.width(), height = camera_.height();
  const int quads = (width + 1) / 2;
  const int padded = (2 * quads + 15) / 8 * 8;  // whole vectors of 8, and each block's right neighbour
  std::vector<float> buffer(std::size_t(padded) * 4 + std::size_t(padded / 2 + 8), 0.0f);
  float* s0 = buffer.data();
  float* t0 = s0 + padded;
  float* s1 = t0 + padded;
  float* t1 = s1 + padded;
  float* lod = t1 + padded;
  std::vector<std::uint8_t> valid(h.covers_image ? 0 : std::size_t(padded) * 2);
  std::uint8_t* valid0 = h.covers_image ? nullptr : valid.data();
  std::uint8_t* valid1 = h.covers_image ? nullptr : valid.data() + padded;
  const std::size_t row_bytes = std::size_t(width) * (rgb ? 3 : 1);
  for (int row = row_begin; row < row_end; row += 2) {
    // row + 1 may be one beyond the image: its coordinates only give the blocks' footprints.
#if defined(SNAPHOVER_CPU_X86)
    if (avx2_ && h.covers_image) {
      row_coordinates_avx2(h, row, 2 * quads, s0, t0);
      row_coordinates_avx2(h, row + 1, 2 * quads, s1, t1);
    } else
#endif
    {
      row_coordinates(h, row, 2 * quads, s0, t0, valid0);
      row_coordinates(h, row + 1, 2 * quads, s1, t1, valid1);
    }
#if defined(SNAPHOVER_CPU_X86)
    if (avx2_)
      block_lod_avx2(s0, t0, s1, t1, quads, float(levels_[0].width), float(levels_[0].height), last_level_, lod);
    else
#endif
      block_lod(s0, t0, s1, t1, quads, float(levels_[0].width), float(levels_[0].height), last_level_, lod);
    if (!h.covers_image) {
      // Pixels without ground are drawn black; their coordinates only fed the blocks' levels.
      for (int c = 0; c < 2 * quads; ++c) {
        if (!valid0[c]) s0[c] = t0[c] = 0.0f;
        if (!valid1[c]) s1[c] = t1[c] = 0.0f;
      }
    }
    sample_row(s0, t0, lod, valid0, rgb, out + std::size_t(row) * row_bytes);
    if (row + 1 < height) sample_row(s1, t1, lod, valid1, rgb, out + std::size_t(row + 1) * row_bytes);
  }
}

void CpuGround::draw(const CameraPose& pose, bool rgb, std::uint8_t* out) {
  const Homography h = homography(pose);
  const int height = camera_.height();
  const int pairs = (height + 1) / 2;
  const int threads = std::min(threads_, pairs);
  if (threads <= 1) {
    draw_rows(h, 0, height, rgb, out);
    return;
  }
  // Row pairs split evenly; each thread writes its own rows.
  std::vector<std::thread> workers;
  workers.reserve(std::size_t(threads - 1));
  auto rows_of = [&](int k) { return std::min(height, 2 * (pairs * k / threads)); };
  for (int k = 1; k < threads; ++k)
    workers.emplace_back([this, &h, rgb, out, &rows_of, k] { draw_rows(h, rows_of(k), rows_of(k + 1), rgb, out); });
  draw_rows(h, 0, rows_of(1), rgb, out);
  for (std::thread& worker : workers) worker.join();
}

std::unique_ptr<GroundRasteriser> make_cpu_rasteriser(const Camera& camera, const Ground& ground, int threads) {
  return std::make_unique<CpuGround>(camera, ground, threads);
}

}  // namespace snaphover::render_detail
