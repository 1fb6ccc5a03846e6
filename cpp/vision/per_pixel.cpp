// The per-pixel I2A (docs/model.md § I2A: the paper's single step and coarse-to-fine): the
// single-step solve on a grid of patches, and the flow field of accurate mode (a global similarity
// plus the per-patch residual).
#include "vision/i2a.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Dense>

#include "common/check.hpp"
#include "vision/i2a_detail.hpp"

namespace snaphover {

using i2a_detail::GridSolve;
using i2a_detail::sample_range;
using i2a_detail::solve2;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---------------------------------------------------------------------------------------------
// Per-pixel I2A on a grid (docs/model.md § I2A: the paper's single step and coarse-to-fine)



// One domain row of the five I2A products (g1^2, g1 g2, g2^2, e g1, e g2; g1 = f0(x - D) -
// f0(x + D), g2 = f0(y - D) - f0(y + D), e = f - f0) added to or subtracted from the column
// sums c0..c4; with a mask (1 = usable), e-products of unusable pixels count as 0 and c5 counts
// the usable ones. __restrict (the sums never overlap the images) lets the loops vectorise;
// element-wise float arithmetic, so the sums are the same as in scalar code.
void accumulate_products(const float* __restrict left, const float* __restrict right,
                         const float* __restrict centre, const float* __restrict up,
                         const float* __restrict down, const float* __restrict cur,
                         const std::uint8_t* __restrict mask, float* __restrict c0, float* __restrict c1,
                         float* __restrict c2, float* __restrict c3, float* __restrict c4,
                         float* __restrict c5, int n, bool add) {
  if (!mask) {
    if (add) {
      for (int j = 0; j < n; ++j) {
        const float g1 = left[j] - right[j], g2 = up[j] - down[j], e = cur[j] - centre[j];
        c0[j] += g1 * g1;
        c1[j] += g1 * g2;
        c2[j] += g2 * g2;
        c3[j] += e * g1;
        c4[j] += e * g2;
      }
    } else {
      for (int j = 0; j < n; ++j) {
        const float g1 = left[j] - right[j], g2 = up[j] - down[j], e = cur[j] - centre[j];
        c0[j] -= g1 * g1;
        c1[j] -= g1 * g2;
        c2[j] -= g2 * g2;
        c3[j] -= e * g1;
        c4[j] -= e * g2;
      }
    }
    return;
  }
  for (int j = 0; j < n; ++j) {
    const float g1 = left[j] - right[j], g2 = up[j] - down[j], e = cur[j] - centre[j];
    const bool usable = mask[j] != 0;
    const float p3 = usable ? e * g1 : 0.0f, p4 = usable ? e * g2 : 0.0f, p5 = usable ? 1.0f : 0.0f;
    if (add) {
      c0[j] += g1 * g1;
      c1[j] += g1 * g2;
      c2[j] += g2 * g2;
      c3[j] += p3;
      c4[j] += p4;
      c5[j] += p5;
    } else {
      c0[j] -= g1 * g1;
      c1[j] -= g1 * g2;
      c2[j] -= g2 * g2;
      c3[j] -= p3;
      c4[j] -= p4;
      c5[j] -= p5;
    }
  }
}

}  // namespace

namespace i2a_detail {

// 2x2 solve of the I2A normal equations; returns false where the gradient matrix is too weak or
// too one-dimensional. grad_scale converts the g images to gradients (g ~ grad_scale * df/dx).
bool solve2(double A, double B, double E, double C, double F, double npix, double grad_scale,
            const I2AParams& p, double shift, double* xh, double* yh) {
  const double det = A * E - B * B;
  const double mean = 0.5 * (A + E);
  const double radius = std::sqrt(0.25 * (A - E) * (A - E) + B * B);
  const double lmin = mean - radius;
  const double lmax = mean + radius;
  const double floor = npix * grad_scale * grad_scale * p.min_gradient * p.min_gradient;
  if (!(det > 0.0) || !(lmin >= floor) || !(lmin > 0.0) || !(lmin >= p.min_eigen_ratio * lmax))
    return false;
  *xh = 2.0 * shift * (C * E - F * B) / det;
  *yh = 2.0 * shift * (A * F - B * C) / det;
  return true;
}

// Patch positions: a G x G grid, or (G = 0, dense) every position where the patch fits.
// f0 = reference, f = current (same size). mask (optional, 1 = usable pixel of f) excludes
// patches that touch unusable pixels. The five product images are box-summed by running sums:
// a band of P rows slides down the grid rows (each domain row is added once and subtracted
// once, O(1) per pixel), and within a band the column sums' prefix gives every patch sum.
GridSolve per_pixel_grid(const ImageF& f0, const ImageF& f, const std::vector<std::uint8_t>* mask,
                         int D, int P, int G, const I2AParams& p) {
  const int W = f0.cols;
  const int wd = W - 2 * D, hd = f0.rows - 2 * D;  // domain where the shifted references exist
  const int nch = mask ? 6 : 5;
  // Column sums in float: each holds at most P products and sees each row once in and once
  // out, so its rounding stays near 1e-6 relative; the prefix along a row is in double.
  std::vector<float> column(static_cast<std::size_t>(nch) * wd, 0.0f);
  std::vector<double> prefix(static_cast<std::size_t>(nch) * (wd + 1));
  // Adds (sign = +1) or subtracts (-1) the products of domain row i to the column sums, in one
  // pass (no product rows stored: the same values as computing them first).
  auto accumulate = [&](int i, float sign) {
    const int y = i + D;
    const float* r0 = f0.row(y) + D;
    float* c = column.data();
    const std::uint8_t* m = mask ? mask->data() + static_cast<std::size_t>(y) * W + D : nullptr;
    accumulate_products(r0 - D, r0 + D, r0, f0.row(y - D) + D, f0.row(y + D) + D, f.row(y) + D, m, c, c + wd,
                        c + 2 * wd, c + 3 * wd, c + 4 * wd, mask ? c + 5 * wd : nullptr, wd, sign > 0.0f);
  };
  auto add = [&](int i) { accumulate(i, 1.0f); };
  auto subtract = [&](int i) { accumulate(i, -1.0f); };

  GridSolve out;
  const bool dense = G <= 0;
  out.rows = dense ? hd - P + 1 : G;
  out.cols = dense ? wd - P + 1 : G;
  const std::size_t count = static_cast<std::size_t>(out.rows) * out.cols;
  out.x.resize(count);
  out.y.resize(count);
  out.u.assign(count, kNaN);
  out.v.assign(count, kNaN);
  out.valid.assign(count, 0);
  auto start = [&](int k, int span) {
    if (dense) return k;
    return G == 1 ? span / 2 : static_cast<int>(std::lround(static_cast<double>(k) * span / (G - 1)));
  };
  const double npix = static_cast<double>(P) * P;
  int lo = 0, hi = 0;  // the band holds domain rows [lo, hi)
  for (int gr = 0; gr < out.rows; ++gr) {
    const int a = start(gr, hd - P);
    while (hi < a + P) add(hi++);
    while (lo < a) subtract(lo++);
    for (int ch = 0; ch < nch; ++ch) {
      const float* c = column.data() + static_cast<std::size_t>(ch) * wd;
      double* q = prefix.data() + static_cast<std::size_t>(ch) * (wd + 1);
      q[0] = 0.0;
      for (int j = 0; j < wd; ++j) q[j + 1] = q[j] + c[j];
    }
    for (int gc = 0; gc < out.cols; ++gc) {
      const int b = start(gc, wd - P);
      const std::size_t k = static_cast<std::size_t>(gr) * out.cols + gc;
      out.x[k] = D + b + 0.5 * (P - 1);
      out.y[k] = D + a + 0.5 * (P - 1);
      double sum[6];
      for (int ch = 0; ch < nch; ++ch) {
        const double* q = prefix.data() + static_cast<std::size_t>(ch) * (wd + 1);
        sum[ch] = q[b + P] - q[b];
      }
      if (mask && sum[5] < npix - 0.5) continue;
      double xh, yh;
      if (solve2(sum[0], sum[1], sum[2], sum[3], sum[4], npix, 2.0 * D, p, D, &xh, &yh)) {
        out.u[k] = xh;
        out.v[k] = yh;
        out.valid[k] = 1;
      }
    }
  }
  return out;
}

}  // namespace i2a_detail

using i2a_detail::per_pixel_grid;

FlowField I2A::flow_field(const PreparedImage& ref, const PreparedImage& cur, bool dense,
                          const Eigen::Vector2d& guess, int level) const {
  check_pair(ref, cur);
  const I2AParams& p = params_;
  const double offset = ref.offset();
  FlowField field;
  field.centre_x = 0.5 * ref.source_cols;
  field.centre_y = 0.5 * ref.source_rows;
  if (!p.coarse_to_fine() && level != 0) fail("flow_field level must be 0 in paper mode, got ", level);
  if (level < 0 || level >= static_cast<int>(ref.levels.size()))
    fail("flow_field level must be in [0, ", static_cast<int>(ref.levels.size()) - 1, "] (the pyramid), got ", level);
  // Level-k filtered coordinates -> level-0 filtered coordinates, and px of level k -> level 0.
  const double unit = std::ldexp(1.0, level);
  auto to_level0 = [&](double xk) { return xk * unit + 0.5 * (unit - 1.0); };
  auto fill = [&](const GridSolve& g, const double* model, double cx0, double cy0) {
    field.grid_rows = g.rows;
    field.grid_cols = g.cols;
    const std::size_t n = g.valid.size();
    field.x.resize(n);
    field.y.resize(n);
    field.u.resize(n);
    field.v.resize(n);
    field.valid = g.valid;
    for (std::size_t k = 0; k < n; ++k) {
      const double x0 = to_level0(g.x[k]), y0 = to_level0(g.y[k]);
      field.x[k] = x0 + offset;
      field.y[k] = y0 + offset;
      double mu = 0.0, mv = 0.0;
      if (model) {
        const double X = x0 - cx0, Y = y0 - cy0;
        mu = model[0] + model[2] * X - model[3] * Y;
        mv = model[1] + model[2] * Y + model[3] * X;
      }
      field.u[k] = g.valid[k] ? unit * g.u[k] + mu : kNaN;
      field.v[k] = g.valid[k] ? unit * g.v[k] + mv : kNaN;
    }
  };
  if (!p.coarse_to_fine()) {
    fill(per_pixel_grid(ref.levels[0], cur.levels[0], nullptr, p.shift, p.patch, dense ? 0 : p.grid, p),
         nullptr, 0.0, 0.0);
    return field;
  }
  // Accurate: global similarity fitted coarse to fine down to the level above the field's
  // (level 1 for a full-resolution field; the coarsest level at most), then the per-patch
  // residual solved at the field's level. The residual absorbs what the coarser fit leaves:
  // the fit is a quarter of the residual's pixels.
  const double cx0 = field.centre_x - offset, cy0 = field.centre_y - offset;  // level 0
  const ImageF& r0 = ref.levels[level];
  const ImageF& c0 = cur.levels[level];
  double model[4];
  const int coarsest = static_cast<int>(ref.levels.size()) - 1;
  const bool ok = fit_similarity(ref, cur, guess, model, nullptr, std::min(level + 1, coarsest));
  // The model in level-k coordinates: translation in level px about the level's centre.
  const double cxk = (cx0 - 0.5 * (unit - 1.0)) / unit, cyk = (cy0 - 0.5 * (unit - 1.0)) / unit;
  const double tx = model[0] / unit, ty = model[1] / unit;
  // Warp the current image by the model; the residual is solved with the small shift.
  ImageF warped;
  warped.rows = r0.rows;
  warped.cols = r0.cols;
  warped.data.assign(r0.data.size(), 0.0f);
  std::vector<std::uint8_t> mask(r0.data.size(), 0);
  if (ok) {
    for (int y = 0; y < r0.rows; ++y) {
      // Along a row the sample point is affine in x: xs = ax x + bx, ys = ay x + by.
      const double Y = y - cyk;
      const double ax = 1.0 + model[2], bx = tx - model[2] * cxk - model[3] * Y;
      const double ay = model[3], by = y + ty + model[2] * Y - model[3] * cxk;
      int lo, hi;
      sample_range(ax, bx, c0.cols - 1, ay, by, c0.rows - 1, r0.cols, &lo, &hi);
      float* o = warped.row(y);
      std::uint8_t* m = mask.data() + static_cast<std::size_t>(y) * r0.cols;
      for (int x = lo; x < hi; ++x) {
        const double xs = ax * x + bx, ys = ay * x + by;
        const int xi = static_cast<int>(xs), yi = static_cast<int>(ys);
        const float fx = static_cast<float>(xs - xi), fy = static_cast<float>(ys - yi);
        const float* a = c0.row(yi) + xi;
        const float* b = a + c0.cols;
        o[x] = (1 - fy) * ((1 - fx) * a[0] + fx * a[1]) + fy * ((1 - fx) * b[0] + fx * b[1]);
        m[x] = 1;
      }
    }
  }
  // The patch (and the residual's reference shift) in px of the level.
  const int shift = std::max(1, p.refine_shift >> level);
  const int patch = std::max(1, p.patch >> level);
  if (r0.rows < 2 * shift + patch || r0.cols < 2 * shift + patch)
    fail("flow_field level ", level, " is too small for the patch (", r0.rows, " x ", r0.cols, " px, patch ", patch,
         ", shift ", shift, ")");
  GridSolve g = per_pixel_grid(r0, warped, &mask, shift, patch, dense ? 0 : p.grid, p);
  if (!ok) std::fill(g.valid.begin(), g.valid.end(), 0);
  fill(g, model, cx0, cy0);
  return field;
}

}  // namespace snaphover
