// Registration of a whole image pair in accurate mode: a coarse exhaustive search at the top
// of the pyramid, then Gauss-Newton coarse to fine for a translation (I2A::translation) or a
// similarity (I2A::similarity: translation, scale, rotation).
#include "vision/i2a.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Dense>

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

// One row of the similarity normal equations: the terms of pixel x added to hr (upper
// triangle of J^T J) and gr (J^T e), in order of x.
struct SimilarityRow {
  const float* r;   // reference row y, and the rows above and below
  const float* ru;
  const float* rd;
  double Y, axr, bxr, ayr, byr;
  int lo, hi;  // columns sampled
};

inline void similarity_pixel(const ImageF& cur, const SimilarityRow& row, int x, double cx, double norm,
                             double* hr, double* gr) {
  const double X = x - cx, Y = row.Y;
  const double xs = row.axr * x + row.bxr, ys = row.ayr * x + row.byr;
  const int xi = static_cast<int>(xs), yi = static_cast<int>(ys);
  const double ax = xs - xi, ay = ys - yi;
  const float* c0 = cur.row(yi) + xi;
  const float* c1 = cur.row(yi + 1) + xi;
  const double w = (1 - ay) * ((1 - ax) * c0[0] + ax * c0[1]) + ay * ((1 - ax) * c1[0] + ax * c1[1]);
  const double e = w - row.r[x];
  const double gx = 0.5 * (static_cast<double>(row.r[x + 1]) - row.r[x - 1]);
  const double gy = 0.5 * (static_cast<double>(row.rd[x]) - row.ru[x]);
  const double s0 = gx, s1 = gy, s2 = (gx * X + gy * Y) / norm, s3 = (gy * X - gx * Y) / norm;
  hr[0] += s0 * s0; hr[1] += s0 * s1; hr[2] += s0 * s2; hr[3] += s0 * s3;
  hr[4] += s1 * s1; hr[5] += s1 * s2; hr[6] += s1 * s3;
  hr[7] += s2 * s2; hr[8] += s2 * s3;
  hr[9] += s3 * s3;
  gr[0] += s0 * e; gr[1] += s1 * e; gr[2] += s2 * e; gr[3] += s3 * e;
}

// Two rows at once, one per lane of a 2-double vector, over the columns both sample: each
// lane does exactly the arithmetic of similarity_pixel for its row, in the same order of x,
// so the sums are the same as one row at a time.
typedef double Double2 __attribute__((vector_size(16)));

void similarity_pixels2(const ImageF& cur, const SimilarityRow& a, const SimilarityRow& b, int x0, int x1,
                        double cx, double norm, double* hra, double* gra, double* hrb, double* grb) {
  Double2 H[10], G[4];
  for (int k = 0; k < 10; ++k) H[k] = Double2{hra[k], hrb[k]};
  for (int k = 0; k < 4; ++k) G[k] = Double2{gra[k], grb[k]};
  const Double2 Y = {a.Y, b.Y}, axr = {a.axr, b.axr}, bxr = {a.bxr, b.bxr}, ayr = {a.ayr, b.ayr},
                byr = {a.byr, b.byr};
  const Double2 one = {1.0, 1.0}, half = {0.5, 0.5}, nrm = {norm, norm};
  for (int x = x0; x < x1; ++x) {
    const double xd = x;
    const Double2 xv = {xd, xd};
    const Double2 X = xv - Double2{cx, cx};
    const Double2 xs = axr * xv + bxr, ys = ayr * xv + byr;
    const int xia = static_cast<int>(xs[0]), xib = static_cast<int>(xs[1]);
    const int yia = static_cast<int>(ys[0]), yib = static_cast<int>(ys[1]);
    const Double2 ax = xs - Double2{double(xia), double(xib)}, ay = ys - Double2{double(yia), double(yib)};
    const float* c0a = cur.row(yia) + xia;
    const float* c1a = cur.row(yia + 1) + xia;
    const float* c0b = cur.row(yib) + xib;
    const float* c1b = cur.row(yib + 1) + xib;
    const Double2 c00 = {c0a[0], c0b[0]}, c01 = {c0a[1], c0b[1]}, c10 = {c1a[0], c1b[0]}, c11 = {c1a[1], c1b[1]};
    const Double2 w = (one - ay) * ((one - ax) * c00 + ax * c01) + ay * ((one - ax) * c10 + ax * c11);
    const Double2 e = w - Double2{a.r[x], b.r[x]};
    const Double2 gx = half * (Double2{a.r[x + 1], b.r[x + 1]} - Double2{a.r[x - 1], b.r[x - 1]});
    const Double2 gy = half * (Double2{a.rd[x], b.rd[x]} - Double2{a.ru[x], b.ru[x]});
    const Double2 s0 = gx, s1 = gy, s2 = (gx * X + gy * Y) / nrm, s3 = (gy * X - gx * Y) / nrm;
    H[0] += s0 * s0; H[1] += s0 * s1; H[2] += s0 * s2; H[3] += s0 * s3;
    H[4] += s1 * s1; H[5] += s1 * s2; H[6] += s1 * s3;
    H[7] += s2 * s2; H[8] += s2 * s3;
    H[9] += s3 * s3;
    G[0] += s0 * e; G[1] += s1 * e; G[2] += s2 * e; G[3] += s3 * e;
  }
  for (int k = 0; k < 10; ++k) {
    hra[k] = H[k][0];
    hrb[k] = H[k][1];
  }
  for (int k = 0; k < 4; ++k) {
    gra[k] = G[k][0];
    grb[k] = G[k][1];
  }
}

// Global similarity warp x -> x + t + a (x - c) + b R90 (x - c) (level coordinates), fitted by
// Gauss-Newton on the whole overlap. p = (tx, ty, a, b).
bool similarity_step(const ImageF& ref, const ImageF& cur, double cx, double cy, const double* p,
                     double* delta, const I2AParams& prm) {
  const int W = ref.cols, H = ref.rows;
  const double norm = 0.5 * std::max(W, H);  // keeps the 4x4 system well scaled
  double h[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};  // upper triangle, row-major
  double g[4] = {0, 0, 0, 0};
  double n = 0.0;
  auto setup = [&](int y) {
    SimilarityRow row;
    row.r = ref.row(y);
    row.ru = ref.row(y - 1);
    row.rd = ref.row(y + 1);
    row.Y = y - cy;
    row.axr = 1.0 + p[2];
    row.bxr = p[0] - p[2] * cx - p[3] * row.Y;
    row.ayr = p[3];
    row.byr = y + p[1] + p[2] * row.Y - p[3] * cx;
    sample_range(row.axr, row.bxr, W - 1, row.ayr, row.byr, H - 1, W - 1, &row.lo, &row.hi);
    row.lo = std::max(row.lo, 1);
    row.hi = std::max(row.hi, row.lo);
    return row;
  };
  // Rows in pairs (the last one alone if the count is odd); each row's sums are added to the
  // totals in order of y, as a row at a time would.
  for (int y = 1; y < H - 1; y += 2) {
    const bool pair = y + 1 < H - 1;
    const SimilarityRow a = setup(y);
    double hra[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0}, gra[4] = {0, 0, 0, 0};
    double hrb[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0}, grb[4] = {0, 0, 0, 0};
    if (!pair) {
      for (int x = a.lo; x < a.hi; ++x) similarity_pixel(cur, a, x, cx, norm, hra, gra);
    } else {
      const SimilarityRow b = setup(y + 1);
      const int common_lo = std::max(a.lo, b.lo), common_hi = std::min(a.hi, b.hi);
      if (common_lo < common_hi) {
        for (int x = a.lo; x < common_lo; ++x) similarity_pixel(cur, a, x, cx, norm, hra, gra);
        for (int x = b.lo; x < common_lo; ++x) similarity_pixel(cur, b, x, cx, norm, hrb, grb);
        similarity_pixels2(cur, a, b, common_lo, common_hi, cx, norm, hra, gra, hrb, grb);
        for (int x = common_hi; x < a.hi; ++x) similarity_pixel(cur, a, x, cx, norm, hra, gra);
        for (int x = common_hi; x < b.hi; ++x) similarity_pixel(cur, b, x, cx, norm, hrb, grb);
      } else {
        for (int x = a.lo; x < a.hi; ++x) similarity_pixel(cur, a, x, cx, norm, hra, gra);
        for (int x = b.lo; x < b.hi; ++x) similarity_pixel(cur, b, x, cx, norm, hrb, grb);
      }
      n += static_cast<double>(b.hi - b.lo);
    }
    n += static_cast<double>(a.hi - a.lo);
    for (int k = 0; k < 10; ++k) h[k] += hra[k];
    for (int k = 0; k < 4; ++k) g[k] += gra[k];
    if (pair) {
      for (int k = 0; k < 10; ++k) h[k] += hrb[k];
      for (int k = 0; k < 4; ++k) g[k] += grb[k];
    }
  }
  if (n < 64.0) return false;
  Eigen::Matrix4d Hm;
  Hm << h[0], h[1], h[2], h[3], h[1], h[4], h[5], h[6], h[2], h[5], h[7], h[8], h[3], h[6], h[8], h[9];
  const Eigen::Vector4d gv(g[0], g[1], g[2], g[3]);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(Hm, Eigen::EigenvaluesOnly);
  const double lmin = eig.eigenvalues()(0), lmax = eig.eigenvalues()(3);
  if (!(lmin >= n * prm.min_gradient * prm.min_gradient) || !(lmin >= 1e-2 * prm.min_eigen_ratio * lmax))
    return false;
  const Eigen::Vector4d d = -Hm.ldlt().solve(gv);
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
  Translation out;
  out.dx = out.dy = kNaN;
  const I2AParams& p = params_;
  if (!p.iterate) {
    const GridSolve g = per_pixel_grid(ref.levels[0], cur.levels[0], nullptr, p.shift, p.patch,
                                       p.grid, p);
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
  return coarse_to_fine(ref, cur, guess, p.finest_level);
}

Translation I2A::coarse_to_fine(const PreparedImage& ref, const PreparedImage& cur,
                                const Eigen::Vector2d& guess, int finest_level) const {
  Translation out;
  out.dx = out.dy = kNaN;
  const I2AParams& p = params_;
  const int coarsest = static_cast<int>(ref.levels.size()) - 1;
  const int finest = std::min(finest_level, coarsest);
  // With a fine image the pyramid hands over at level 1 (level 0 when there is no level 1):
  // the fine image replaces level 0, same source px, and only lands closer.
  const bool use_fine = p.fine_prefilter > 0 && finest == 0;
  const int last = use_fine ? std::min(1, coarsest) : finest;
  double tx = std::ldexp(guess.x(), -coarsest), ty = std::ldexp(guess.y(), -coarsest);
  int bx = 0, by = 0;
  if (!coarse_search(ref.levels[coarsest], cur.levels[coarsest], static_cast<int>(std::lround(tx)),
                     static_cast<int>(std::lround(ty)), p.search_radius, &bx, &by))
    return out;
  tx = bx;
  ty = by;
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
  for (int level = coarsest; level >= last; --level) {
    if (level != coarsest) {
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
    const Translation t = coarse_to_fine(ref, cur, guess, start);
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
    for (int it = 0; it < p.max_iterations; ++it) {
      double d[4];
      if (!similarity_step(ref.levels[level], cur.levels[level], cx, cy, model, d, p)) return false;
      for (int k = 0; k < 4; ++k) model[k] += d[k];
      if (std::hypot(d[0], d[1]) + norm * std::hypot(d[2], d[3]) < std::ldexp(p.tolerance, -level))
        break;
    }
  }
  model[0] = std::ldexp(model[0], stop);
  model[1] = std::ldexp(model[1], stop);
  return true;
}

Similarity I2A::similarity(const PreparedImage& ref, const PreparedImage& cur,
                           const Similarity& guess) const {
  if (!guess.valid) return similarity(ref, cur, Eigen::Vector2d::Zero());
  if (!params_.iterate) return similarity(ref, cur, Eigen::Vector2d(guess.dx, guess.dy));
  check_pair(ref, cur);
  require_finite(guess.dx, "guess dx");
  require_finite(guess.dy, "guess dy");
  require_finite(guess.scale, "guess scale");
  require_finite(guess.rotation, "guess rotation");
  if (guess.scale <= -1.0) fail("guess scale must be above -1, got ", guess.scale);
  double model[4] = {kNaN, kNaN, kNaN, kNaN};
  const bool ok = fit_similarity(ref, cur, Eigen::Vector2d(guess.dx, guess.dy), model, &guess);
  return similarity_from_model(ok, model);
}

Similarity I2A::similarity(const PreparedImage& ref, const PreparedImage& cur,
                           const Eigen::Vector2d& guess) const {
  check_pair(ref, cur);
  require_finite(guess.x(), "guess dx");
  require_finite(guess.y(), "guess dy");
  double model[4] = {kNaN, kNaN, kNaN, kNaN};
  bool ok = false;
  if (params_.iterate) {
    ok = fit_similarity(ref, cur, guess, model);
  } else {
    // Paper mode: least squares of the similarity on the single-step grid field.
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
