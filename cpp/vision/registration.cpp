// Registration of a whole image pair, a translation (I2A::translation, translation_from) or a
// similarity (I2A::similarity: translation, scale, rotation), by one of two algorithms that
// I2AParams::mode chooses between, in one place for each (register_translation,
// register_similarity):
//  - the paper's single step (single_step_translation, single_step_similarity): the per-pixel
//    I2A solve on the G x G grid, then its mean translation or the least-squares similarity of
//    its field;
//  - coarse to fine (coarse_to_fine_translation, coarse_to_fine_similarity): a coarse
//    exhaustive search at the top of the pyramid, then Gauss-Newton level by level.
#include "vision/i2a.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include <Eigen/Dense>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "common/check.hpp"
#include "vision/i2a_detail.hpp"

namespace snaphover {

namespace i2a_detail {

// Columns x in [lo, hi) of a row of n for which both sample coordinates a x + b lie in
// [0, limit) (so that the bilinear 2x2 neighbourhood exists), with a 1e-9 safety margin.
void sample_range(double ax, double bx, int limit_x, double ay, double by, int limit_y, int n,
                  int* lo, int* hi) {
  double l = 0.0, h = n;  // x in [l, h)
  auto clip = [&](double a, double b, int limit) {
    const double eps = 1e-9;
    if (a > 0.0) {
      l = std::max(l, (eps - b) / a);
      h = std::min(h, (limit - eps - b) / a);
    } else if (a < 0.0) {
      l = std::max(l, (limit - eps - b) / a);
      h = std::min(h, (eps - b) / a);
    } else if (!(b >= 0.0 && b < limit)) {
      h = l;
    }
  };
  clip(ax, bx, limit_x);
  clip(ay, by, limit_y);
  *lo = static_cast<int>(std::ceil(l));
  *hi = std::max(*lo, static_cast<int>(std::ceil(h)));
  // guard the ends against rounding: drop a column whose sample falls outside
  auto inside = [&](int x) {
    const double xs = ax * x + bx, ys = ay * x + by;
    return xs >= 0.0 && ys >= 0.0 && xs < limit_x && ys < limit_y;
  };
  while (*lo < *hi && !inside(*lo)) ++*lo;
  while (*hi > *lo && !inside(*hi - 1)) --*hi;
}

}  // namespace i2a_detail

using i2a_detail::GridSolve;
using i2a_detail::per_pixel_grid;
using i2a_detail::sample_range;
using i2a_detail::solve2;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---------------------------------------------------------------------------------------------
// Iterative registration (accurate mode)

// Sums over one row, kept in 8 independent lanes so the compiler can vectorise without
// reassociating anything: the result is the same on every run and machine.
constexpr int kLanes = 8;
// Update (px of a coarse level) below which a coarse level hands over to the next finer one.
constexpr double kCoarseTolerance = 0.05;

struct StepResult {
  double dx = kNaN, dy = kNaN;
  bool valid = false;
};

// One Gauss-Newton step of a global translation t at one level: warp cur by t (bilinear, the
// weights are constant for a translation), residual e = cur(x + t) - ref(x), gradients of ref
// by +-1 px central differences, sums over the whole overlap. unit: intensity units per pixel
// value (1 for means, n^2 for the fine image's n x n box sums). Box sums of n = 2^k are the
// means times 2^2k exactly, so every product and sum below is the same float times a power of
// 2, and the step the same, bit for bit, as on the means.
template <typename T>
StepResult translation_step(const Image<T>& ref, const Image<T>& cur, double tx, double ty,
                            const I2AParams& p, int row_stride, double unit = 1.0) {
  StepResult out;
  const int W = ref.cols, H = ref.rows;
  const double fx = std::floor(tx), fy = std::floor(ty);
  const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
  const float ax = static_cast<float>(tx - fx), ay = static_cast<float>(ty - fy);
  const float w00 = (1 - ax) * (1 - ay), w01 = ax * (1 - ay), w10 = (1 - ax) * ay, w11 = ax * ay;
  const int x0 = std::max(1, -ix), x1 = std::min(W - 2, W - 2 - ix);  // inclusive
  const int y0 = std::max(1, -iy), y1 = std::min(H - 2, H - 2 - iy);
  const int nx = x1 - x0 + 1, ny = y1 - y0 + 1;
  if (nx < 8 || ny < 8) return out;
  double S[5] = {0, 0, 0, 0, 0};
  for (int y = y0; y <= y1; y += row_stride) {
    const T* r = ref.row(y) + x0;
    const T* ru = ref.row(y - 1) + x0;
    const T* rd = ref.row(y + 1) + x0;
    const T* c0 = cur.row(y + iy) + x0 + ix;
    const T* c1 = cur.row(y + iy + 1) + x0 + ix;
    auto f = [](T v) { return static_cast<float>(v); };
    float acc[5][kLanes] = {};
    int j = 0;
    for (; j + kLanes <= nx; j += kLanes) {
      for (int l = 0; l < kLanes; ++l) {
        const int q = j + l;
        const float w = w00 * f(c0[q]) + w01 * f(c0[q + 1]) + w10 * f(c1[q]) + w11 * f(c1[q + 1]);
        const float e = w - f(r[q]);
        const float g1 = f(r[q - 1]) - f(r[q + 1]);
        const float g2 = f(ru[q]) - f(rd[q]);
        acc[0][l] += g1 * g1;
        acc[1][l] += g1 * g2;
        acc[2][l] += g2 * g2;
        acc[3][l] += e * g1;
        acc[4][l] += e * g2;
      }
    }
    for (; j < nx; ++j) {
      const float w = w00 * f(c0[j]) + w01 * f(c0[j + 1]) + w10 * f(c1[j]) + w11 * f(c1[j + 1]);
      const float e = w - f(r[j]);
      const float g1 = f(r[j - 1]) - f(r[j + 1]);
      const float g2 = f(ru[j]) - f(rd[j]);
      acc[0][0] += g1 * g1;
      acc[1][0] += g1 * g2;
      acc[2][0] += g2 * g2;
      acc[3][0] += e * g1;
      acc[4][0] += e * g2;
    }
    for (int k = 0; k < 5; ++k) {
      double row = 0.0;
      for (int l = 0; l < kLanes; ++l) row += acc[k][l];
      S[k] += row;
    }
  }
  double xh, yh;
  const double npix = static_cast<double>(nx) * ((ny + row_stride - 1) / row_stride);
  if (solve2(S[0], S[1], S[2], S[3], S[4], npix, 2.0 * unit, p, 1.0, &xh, &yh)) {
    out.dx = xh;
    out.dy = yh;
    out.valid = true;
  }
  return out;
}

// Integer translation minimising the mean squared difference over the overlap (at least half
// the image in each direction), searched within +-radius of (cx, cy).
bool coarse_search(const ImageF& ref, const ImageF& cur, int cx, int cy, int radius, int* bx,
                   int* by) {
  const int W = ref.cols, H = ref.rows;
  double best = std::numeric_limits<double>::infinity();
  bool found = false;
  for (int ty = cy - radius; ty <= cy + radius; ++ty) {
    const int y0 = std::max(0, -ty), y1 = std::min(H, H - ty);
    if (2 * (y1 - y0) < H) continue;
    for (int tx = cx - radius; tx <= cx + radius; ++tx) {
      const int x0 = std::max(0, -tx), x1 = std::min(W, W - tx);
      if (2 * (x1 - x0) < W) continue;
      double ssd = 0.0;
      for (int y = y0; y < y1; ++y) {
        const float* r = ref.row(y);
        const float* c = cur.row(y + ty) + tx;
        float row = 0.0f;
        for (int x = x0; x < x1; ++x) {
          const float d = c[x] - r[x];
          row += d * d;
        }
        ssd += row;
      }
      ssd /= static_cast<double>(y1 - y0) * (x1 - x0);
      if (ssd < best) {
        best = ssd;
        *bx = tx;
        *by = ty;
        found = true;
      }
    }
  }
  return found;
}

// ---------------------------------------------------------------------------------------------
// Global similarity, one Gauss-Newton step

// Warp x -> x + t + a (x - c) + b R90 (x - c) (level coordinates), p = (tx, ty, a, b); residual
// e = cur(warp(x)) - ref(x), Jacobian rows from the reference gradient (gx, gy) by +-1 px central
// differences: J = (gx, gy, (gx X + gy Y) / norm, (gy X - gx Y) / norm), (X, Y) = x - c.
//
// Along one row Y is constant, so the row's contribution to J^T J and J^T e follows from 13
// sums over the row alone: gx^2, gx gy, gy^2 times 1, X and X^2, and e gx, e gy times 1 and X
// (similarity_row_sums). They are summed in float: a row holds at most a few hundred pixels,
// and float keeps its sum to ~1e-6 relative, far below what moves the fixed point; the rows are
// combined with Y in double.
//
// J^T J depends on the reference and the overlap only, not on the current image, so a level
// computes it on its first iteration and keeps it (SimilaritySystem): the later iterations,
// whose overlap differs by a fraction of a pixel, sum only J^T e. The fixed point (J^T e = 0)
// is the same; only the Newton direction uses the first overlap's matrix.

// The normal matrix of one level, factored once and reused by its later iterations.
struct SimilaritySystem {
  bool ready = false;
  Eigen::LDLT<Eigen::Matrix4d> ldlt;
};

// The indices of similarity_row_sums' output.
enum RowSum { kXX, kXY, kYY, kXXx, kXYx, kYYx, kXXxx, kXYxx, kYYxx, kEX, kEY, kEXx, kEYx, kRowSums };

// Bilinear samples of cur at (ax x + bx, ay x + by), x = lo .. hi-1, into w[0 .. hi-lo-1]; every
// sample lies in [0, cols - 1) x [0, rows - 1) (sample_range). Four at a time with SSE2 (each
// 2 x 1 neighbour pair one 8-byte load), the rest one at a time with the same arithmetic in
// the same order, so the result does not depend on the path.
void warp_row(const ImageF& cur, float ax, float bx, float ay, float by, int lo, int hi, float* w) {
  int x = lo;
#if defined(__SSE2__)
  const float* base = cur.data.data();
  const int cols = cur.cols;
  const __m128 one = _mm_set1_ps(1.0f), ax4 = _mm_set1_ps(ax), bx4 = _mm_set1_ps(bx);
  const __m128 ay4 = _mm_set1_ps(ay), by4 = _mm_set1_ps(by), lanes = _mm_set_ps(3.0f, 2.0f, 1.0f, 0.0f);
  auto pairs = [](const float* p, const float* q) {  // (p[0], p[1], q[0], q[1]), unaligned loads
    const __m128 low = _mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p)));
    return _mm_loadh_pi(low, reinterpret_cast<const __m64*>(q));
  };
  for (; x + 4 <= hi; x += 4) {
    const __m128 xv = _mm_add_ps(_mm_set1_ps(static_cast<float>(x)), lanes);
    const __m128 xs = _mm_add_ps(_mm_mul_ps(ax4, xv), bx4), ys = _mm_add_ps(_mm_mul_ps(ay4, xv), by4);
    const __m128i xi = _mm_cvttps_epi32(xs), yi = _mm_cvttps_epi32(ys);  // floor: both >= 0
    const __m128 fx = _mm_sub_ps(xs, _mm_cvtepi32_ps(xi)), fy = _mm_sub_ps(ys, _mm_cvtepi32_ps(yi));
    alignas(16) int xa[4], ya[4];
    _mm_store_si128(reinterpret_cast<__m128i*>(xa), xi);
    _mm_store_si128(reinterpret_cast<__m128i*>(ya), yi);
    const float* p[4];
    for (int l = 0; l < 4; ++l) p[l] = base + static_cast<std::ptrdiff_t>(ya[l]) * cols + xa[l];
    const __m128 t01 = pairs(p[0], p[1]), t23 = pairs(p[2], p[3]);                // row yi
    const __m128 b01 = pairs(p[0] + cols, p[1] + cols), b23 = pairs(p[2] + cols, p[3] + cols);  // yi + 1
    const __m128 c00 = _mm_shuffle_ps(t01, t23, _MM_SHUFFLE(2, 0, 2, 0));
    const __m128 c01 = _mm_shuffle_ps(t01, t23, _MM_SHUFFLE(3, 1, 3, 1));
    const __m128 c10 = _mm_shuffle_ps(b01, b23, _MM_SHUFFLE(2, 0, 2, 0));
    const __m128 c11 = _mm_shuffle_ps(b01, b23, _MM_SHUFFLE(3, 1, 3, 1));
    const __m128 gx = _mm_sub_ps(one, fx), gy = _mm_sub_ps(one, fy);
    const __m128 top = _mm_add_ps(_mm_mul_ps(gx, c00), _mm_mul_ps(fx, c01));
    const __m128 bottom = _mm_add_ps(_mm_mul_ps(gx, c10), _mm_mul_ps(fx, c11));
    _mm_storeu_ps(w + (x - lo), _mm_add_ps(_mm_mul_ps(gy, top), _mm_mul_ps(fy, bottom)));
  }
#endif
  for (; x < hi; ++x) {
    const float xf = static_cast<float>(x);
    const float xs = ax * xf + bx, ys = ay * xf + by;
    const int xi = static_cast<int>(xs), yi = static_cast<int>(ys);
    const float fx = xs - static_cast<float>(xi), fy = ys - static_cast<float>(yi);
    const float* c0 = cur.row(yi) + xi;
    const float* c1 = c0 + cur.cols;
    w[x - lo] = (1.0f - fy) * ((1.0f - fx) * c0[0] + fx * c0[1]) + (fy * ((1.0f - fx) * c1[0] + fx * c1[1]));
  }
}

// The 13 row sums (RowSum) over columns lo .. hi-1 of reference row r (ru, rd the rows above and
// below), w the warped current row from lo, X = x - cx; without kHessian only kEX .. kEYx.
// kLanes independent lanes: vectorised without reassociation.
template <bool kHessian>
void similarity_row_sums(const float* r, const float* ru, const float* rd, const float* w, int lo, int hi,
                         float cx, float* out) {
  const int n = hi - lo;
  r += lo;
  ru += lo;
  rd += lo;
  const float X0 = static_cast<float>(lo) - cx;
  float acc[kRowSums][kLanes] = {};
  auto add = [&](int q, int l) {
    const float X = X0 + static_cast<float>(q);
    const float e = w[q] - r[q];
    const float gx = 0.5f * (r[q + 1] - r[q - 1]), gy = 0.5f * (rd[q] - ru[q]);
    const float ex = e * gx, ey = e * gy;
    acc[kEX][l] += ex;
    acc[kEY][l] += ey;
    acc[kEXx][l] += ex * X;
    acc[kEYx][l] += ey * X;
    if (kHessian) {
      const float xx = gx * gx, xy = gx * gy, yy = gy * gy;
      acc[kXX][l] += xx;
      acc[kXY][l] += xy;
      acc[kYY][l] += yy;
      acc[kXXx][l] += xx * X;
      acc[kXYx][l] += xy * X;
      acc[kYYx][l] += yy * X;
      acc[kXXxx][l] += xx * X * X;
      acc[kXYxx][l] += xy * X * X;
      acc[kYYxx][l] += yy * X * X;
    }
  };
  int j = 0;
  for (; j + kLanes <= n; j += kLanes)
    for (int l = 0; l < kLanes; ++l) add(j + l, l);
  for (; j < n; ++j) add(j, 0);
  for (int k = 0; k < kRowSums; ++k) {
    float sum = 0.0f;
    for (int l = 0; l < kLanes; ++l) sum += acc[k][l];
    out[k] = sum;
  }
}

// One Gauss-Newton step: delta for p. The first call of a level (sys not ready) also sums J^T J,
// checks it (texture, aperture) and factors it into sys.
bool similarity_step(const ImageF& ref, const ImageF& cur, double cx, double cy, const double* p,
                     double* delta, const I2AParams& prm, SimilaritySystem* sys) {
  const int W = ref.cols, H = ref.rows;
  const double norm = 0.5 * std::max(W, H);  // keeps the 4x4 system well scaled
  const bool hessian = !sys->ready;
  double h[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};  // upper triangle of J^T J, row-major
  double g[4] = {0, 0, 0, 0};                     // J^T e
  double n = 0.0;
  thread_local std::vector<float> warped;
  warped.resize(W);
  const float cxf = static_cast<float>(cx);
  for (int y = 1; y < H - 1; ++y) {
    const double Y = y - cy;
    const double ax = 1.0 + p[2], bx = p[0] - p[2] * cx - p[3] * Y;
    const double ay = p[3], by = y + p[1] + p[2] * Y - p[3] * cx;
    int lo = 0, hi = 0;
    sample_range(ax, bx, W - 1, ay, by, H - 1, W - 1, &lo, &hi);
    lo = std::max(lo, 1);
    // The warp computes its sample coordinates in float: drop an end column whose float
    // coordinate rounds outside (they are monotonic in x, so the ends decide).
    const float axf = static_cast<float>(ax), bxf = static_cast<float>(bx);
    const float ayf = static_cast<float>(ay), byf = static_cast<float>(by);
    auto inside = [&](int x) {
      const float xs = axf * static_cast<float>(x) + bxf, ys = ayf * static_cast<float>(x) + byf;
      return xs >= 0.0f && ys >= 0.0f && xs < static_cast<float>(W - 1) && ys < static_cast<float>(H - 1);
    };
    while (lo < hi && !inside(lo)) ++lo;
    while (hi > lo && !inside(hi - 1)) --hi;
    if (hi <= lo) continue;
    warp_row(cur, axf, bxf, ayf, byf, lo, hi, warped.data());
    float s[kRowSums];
    if (hessian) {
      similarity_row_sums<true>(ref.row(y), ref.row(y - 1), ref.row(y + 1), warped.data(), lo, hi, cxf, s);
    } else {
      similarity_row_sums<false>(ref.row(y), ref.row(y - 1), ref.row(y + 1), warped.data(), lo, hi, cxf, s);
    }
    n += hi - lo;
    // The row's terms with Y = (y - cy) / norm and X scaled by 1 / norm.
    const double Yn = Y / norm, u = 1.0 / norm, u2 = u * u;
    g[0] += s[kEX];
    g[1] += s[kEY];
    g[2] += u * s[kEXx] + Yn * s[kEY];
    g[3] += u * s[kEYx] - Yn * s[kEX];
    if (hessian) {
      h[0] += s[kXX];
      h[1] += s[kXY];
      h[2] += u * s[kXXx] + Yn * s[kXY];
      h[3] += u * s[kXYx] - Yn * s[kXX];
      h[4] += s[kYY];
      h[5] += u * s[kXYx] + Yn * s[kYY];
      h[6] += u * s[kYYx] - Yn * s[kXY];
      h[7] += u2 * s[kXXxx] + 2.0 * Yn * u * s[kXYx] + Yn * Yn * s[kYY];
      h[8] += u2 * s[kXYxx] + Yn * u * (s[kYYx] - s[kXXx]) - Yn * Yn * s[kXY];
      h[9] += u2 * s[kYYxx] - 2.0 * Yn * u * s[kXYx] + Yn * Yn * s[kXX];
    }
  }
  if (n < 64.0) return false;
  if (hessian) {
    Eigen::Matrix4d Hm;
    Hm << h[0], h[1], h[2], h[3], h[1], h[4], h[5], h[6], h[2], h[5], h[7], h[8], h[3], h[6], h[8], h[9];
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(Hm, Eigen::EigenvaluesOnly);
    const double lmin = eig.eigenvalues()(0), lmax = eig.eigenvalues()(3);
    if (!(lmin >= n * prm.min_gradient * prm.min_gradient) || !(lmin >= 1e-2 * prm.min_eigen_ratio * lmax))
      return false;
    sys->ldlt.compute(Hm);
    sys->ready = true;
  }
  const Eigen::Vector4d d = -sys->ldlt.solve(Eigen::Vector4d(g[0], g[1], g[2], g[3]));
  delta[0] = d(0);
  delta[1] = d(1);
  delta[2] = d(2) / norm;
  delta[3] = d(3) / norm;
  return std::isfinite(d.sum());
}

// Level-k coordinate of a level-0 coordinate.
double to_level(double x0, int k) {
  const double s = std::ldexp(1.0, k);
  return (x0 - 0.5 * (s - 1.0)) / s;
}

}  // namespace

Translation I2A::translation(const PreparedImage& ref, const PreparedImage& cur,
                             const Eigen::Vector2d& guess) const {
  check_pair(ref, cur);
  require_finite(guess.x(), "guess dx");
  require_finite(guess.y(), "guess dy");
  return register_translation(ref, cur, guess, -1);
}

Translation I2A::translation_from(const PreparedImage& ref, const PreparedImage& cur,
                                  const Eigen::Vector2d& guess, int start_level) const {
  check_pair(ref, cur);
  require_finite(guess.x(), "guess dx");
  require_finite(guess.y(), "guess dy");
  if (start_level < 0) fail("start_level must be >= 0, got ", start_level);
  return register_translation(ref, cur, guess, start_level);
}

Translation I2A::register_translation(const PreparedImage& ref, const PreparedImage& cur,
                                      const Eigen::Vector2d& guess, int start_level) const {
  if (!params_.coarse_to_fine()) return single_step_translation(ref, cur);
  return coarse_to_fine_translation(ref, cur, guess, params_.finest_level, start_level);
}

Translation I2A::single_step_translation(const PreparedImage& ref, const PreparedImage& cur) const {
  Translation out;
  out.dx = out.dy = kNaN;
  const I2AParams& p = params_;
  const GridSolve g = per_pixel_grid(ref.levels[0], cur.levels[0], nullptr, p.shift, p.patch, p.grid, p);
  double su = 0.0, sv = 0.0;
  int n = 0;
  for (std::size_t k = 0; k < g.valid.size(); ++k)
    if (g.valid[k]) {
      su += g.u[k];
      sv += g.v[k];
      ++n;
    }
  if (n > 0) {
    out.dx = su / n;
    out.dy = sv / n;
    out.valid = true;
  }
  return out;
}

Translation I2A::coarse_to_fine_translation(const PreparedImage& ref, const PreparedImage& cur,
                                            const Eigen::Vector2d& guess, int finest_level,
                                            int start_level) const {
  Translation out;
  out.dx = out.dy = kNaN;
  const I2AParams& p = params_;
  const int coarsest = static_cast<int>(ref.levels.size()) - 1;
  const int finest = std::min(finest_level, coarsest);
  // With a fine image the pyramid hands over at level 1 (level 0 when there is no level 1):
  // the fine image replaces level 0, same source px, and only lands closer.
  const bool use_fine = p.fine_prefilter > 0 && finest == 0;
  const int last = use_fine ? std::min(1, coarsest) : finest;
  // The first level: the coarsest, searched around the guess; or (warm) start_level, from the
  // guess itself.
  const bool search = start_level < 0;
  const int first = search ? coarsest : std::max(std::min(start_level, coarsest), last);
  double tx = std::ldexp(guess.x(), -first), ty = std::ldexp(guess.y(), -first);
  if (search) {
    int bx = 0, by = 0;
    if (!coarse_search(ref.levels[coarsest], cur.levels[coarsest], static_cast<int>(std::lround(tx)),
                       static_cast<int>(std::lround(ty)), p.search_radius, &bx, &by))
      return out;
    tx = bx;
    ty = by;
  }
  // Gauss-Newton on one image pair until the update is below tol; false if a step is invalid
  // or diverges.
  auto iterate = [&](const auto& r, const auto& c, int stride, double tol, double unit = 1.0) {
    for (int it = 0; it < p.max_iterations; ++it) {
      const StepResult s = translation_step(r, c, tx, ty, p, stride, unit);
      ++out.iterations;
      if (!s.valid) return false;
      tx += s.dx;
      ty += s.dy;
      if (!(std::abs(tx) < r.cols && std::abs(ty) < r.rows)) return false;  // diverged
      if (std::hypot(s.dx, s.dy) < tol) break;
    }
    return true;
  };
  for (int level = first; level >= last; --level) {
    if (level != first) {
      tx *= 2.0;
      ty *= 2.0;
    }
    // Coarse levels only need to land within the next level's capture range.
    const bool final_level = level == finest && !use_fine;
    const double tol = final_level ? std::ldexp(p.tolerance, -level) : kCoarseTolerance;
    if (!iterate(ref.levels[level], cur.levels[level], level == 0 ? p.row_stride : 1, tol)) return out;
  }
  if (use_fine) {
    if (last == 1) {
      tx *= 2.0;
      ty *= 2.0;
    }
    // Both as box sums (uint8 frames: the closed loop's), else both as means.
    bool ok = false;
    if (!ref.fine_sums.data.empty() && !cur.fine_sums.data.empty()) {
      ok = iterate(ref.fine_sums, cur.fine_sums, p.row_stride, p.tolerance,
                   static_cast<double>(p.fine_prefilter) * p.fine_prefilter);
    } else if (ref.fine_sums.data.empty() && cur.fine_sums.data.empty()) {
      ok = iterate(ref.fine, cur.fine, p.row_stride, p.tolerance);
    } else {
      ok = iterate(ref.fine_image(), cur.fine_image(), p.row_stride, p.tolerance);
    }
    if (!ok) return out;
    out.dx = tx;
    out.dy = ty;
    out.valid = true;
    return out;
  }
  out.dx = std::ldexp(tx, finest);
  out.dy = std::ldexp(ty, finest);
  out.valid = true;
  return out;
}

bool I2A::fit_similarity(const PreparedImage& ref, const PreparedImage& cur,
                         const Eigen::Vector2d& guess, double* model,
                         const Similarity* start_from, int stop_level) const {
  // Global similarity, coarse to fine from the translation, fitted down to level 1 (the
  // per-patch residual at level 0 absorbs what is left; a quarter of the full-resolution cost).
  // start_from (tracking): the previous pair's full similarity instead of a translation-only
  // fit with no scale and rotation, so that a scale change far beyond the cold-start capture
  // range (~12 %) is followed frame by frame.
  const I2AParams& p = params_;
  const double cx0 = 0.5 * ref.source_cols - ref.offset(), cy0 = 0.5 * ref.source_rows - ref.offset();
  const int coarsest = static_cast<int>(ref.levels.size()) - 1;
  const int stop = std::min(std::max(stop_level, 0), coarsest);
  const int start = std::max(std::min(2, coarsest), stop);
  if (start_from != nullptr) {
    model[0] = start_from->dx;
    model[1] = start_from->dy;
    model[2] = (1.0 + start_from->scale) * std::cos(start_from->rotation) - 1.0;
    model[3] = (1.0 + start_from->scale) * std::sin(start_from->rotation);
  } else {
    // The translation only has to start the fit at its first level: registered down to that
    // level, not to full resolution (whose iterations would be thrown away).
    const Translation t = coarse_to_fine_translation(ref, cur, guess, start);
    model[0] = t.dx;
    model[1] = t.dy;
    model[2] = model[3] = 0.0;
    if (!t.valid) return false;
  }
  model[0] = std::ldexp(model[0], -start);
  model[1] = std::ldexp(model[1], -start);
  for (int level = start; level >= stop; --level) {
    if (level != start) {
      model[0] *= 2.0;
      model[1] *= 2.0;
    }
    const double cx = to_level(cx0, level), cy = to_level(cy0, level);
    const double norm = 0.5 * std::max(ref.levels[level].cols, ref.levels[level].rows);
    // As for the translation, a coarse level only has to land within the next level's capture
    // range (a warm start from the last frame's fit took 3-4 iterations at level 2 to reach
    // the final tolerance there, 2-3 with this one; level 1 takes as many either way).
    const double tol = level == stop ? std::ldexp(p.tolerance, -level) : kCoarseTolerance;
    SimilaritySystem system;
    for (int it = 0; it < p.max_iterations; ++it) {
      double d[4];
      if (!similarity_step(ref.levels[level], cur.levels[level], cx, cy, model, d, p, &system)) return false;
      for (int k = 0; k < 4; ++k) model[k] += d[k];
      if (std::hypot(d[0], d[1]) + norm * std::hypot(d[2], d[3]) < tol) break;
    }
  }
  model[0] = std::ldexp(model[0], stop);
  model[1] = std::ldexp(model[1], stop);
  return true;
}

Similarity I2A::similarity(const PreparedImage& ref, const PreparedImage& cur,
                           const Similarity& guess) const {
  if (!guess.valid) return similarity(ref, cur, Eigen::Vector2d::Zero());
  check_pair(ref, cur);
  require_finite(guess.dx, "guess dx");
  require_finite(guess.dy, "guess dy");
  return register_similarity(ref, cur, Eigen::Vector2d(guess.dx, guess.dy), &guess);
}

Similarity I2A::similarity(const PreparedImage& ref, const PreparedImage& cur,
                           const Eigen::Vector2d& guess) const {
  check_pair(ref, cur);
  require_finite(guess.x(), "guess dx");
  require_finite(guess.y(), "guess dy");
  return register_similarity(ref, cur, guess, nullptr);
}

Similarity I2A::register_similarity(const PreparedImage& ref, const PreparedImage& cur,
                                    const Eigen::Vector2d& guess, const Similarity* start_from) const {
  if (!params_.coarse_to_fine()) return single_step_similarity(ref, cur);
  return coarse_to_fine_similarity(ref, cur, guess, start_from);
}

Similarity I2A::coarse_to_fine_similarity(const PreparedImage& ref, const PreparedImage& cur,
                                          const Eigen::Vector2d& guess, const Similarity* start_from) const {
  if (start_from != nullptr) {
    require_finite(start_from->scale, "guess scale");
    require_finite(start_from->rotation, "guess rotation");
    if (start_from->scale <= -1.0) fail("guess scale must be above -1, got ", start_from->scale);
  }
  double model[4] = {kNaN, kNaN, kNaN, kNaN};
  const bool ok = fit_similarity(ref, cur, guess, model, start_from);
  return similarity_from_model(ok, model);
}

Similarity I2A::single_step_similarity(const PreparedImage& ref, const PreparedImage& cur) const {
  // Least squares of the similarity on the single-step grid field.
  double model[4] = {kNaN, kNaN, kNaN, kNaN};
  bool ok = false;
  const FlowField f = flow_field(ref, cur);
  Eigen::Matrix4d H = Eigen::Matrix4d::Zero();
  Eigen::Vector4d g = Eigen::Vector4d::Zero();
  const double norm = 0.5 * std::max(ref.source_cols, ref.source_rows);
  int n = 0;
  for (std::size_t k = 0; k < f.valid.size(); ++k) {
    if (!f.valid[k]) continue;
    const double X = (f.x[k] - f.centre_x) / norm, Y = (f.y[k] - f.centre_y) / norm;
    const Eigen::Vector4d ju(1.0, 0.0, X, -Y), jv(0.0, 1.0, Y, X);
    H += ju * ju.transpose() + jv * jv.transpose();
    g += ju * f.u[k] + jv * f.v[k];
    ++n;
  }
  if (n >= 3) {
    const Eigen::Vector4d m = H.ldlt().solve(g);
    ok = m.allFinite();
    model[0] = m(0);
    model[1] = m(1);
    model[2] = m(2) / norm;
    model[3] = m(3) / norm;
  }
  return similarity_from_model(ok, model);
}

Similarity I2A::similarity_from_model(bool ok, const double* model) {
  Similarity out;
  if (!ok || !std::isfinite(model[0]) || !std::isfinite(model[1]) || !std::isfinite(model[2]) ||
      !std::isfinite(model[3])) {
    out.dx = out.dy = out.scale = out.rotation = kNaN;
    return out;
  }
  out.dx = model[0];
  out.dy = model[1];
  out.scale = std::hypot(1.0 + model[2], model[3]) - 1.0;
  out.rotation = std::atan2(model[3], 1.0 + model[2]);
  out.valid = true;
  return out;
}

}  // namespace snaphover
