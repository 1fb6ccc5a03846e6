#include "vision/i2a.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <utility>

#include <Eigen/Dense>

#include "common/check.hpp"

namespace snaphover {

namespace {
struct BufferCache {
  static constexpr std::size_t kMaxBytes = std::size_t(16) << 20;
  static constexpr std::size_t kMaxBlocks = 32;
  std::mutex mutex;
  std::vector<std::pair<std::size_t, void*>> blocks;  // (bytes, block)
  std::size_t bytes = 0;
  ~BufferCache() {
    for (auto& b : blocks) ::operator delete(b.second);
  }
};
BufferCache& buffer_cache() {
  static BufferCache cache;
  return cache;
}
}  // namespace

void* image_buffer_allocate(std::size_t bytes) {
  if (bytes == 0) return ::operator new(0);
  BufferCache& c = buffer_cache();
  {
    std::lock_guard<std::mutex> lock(c.mutex);
    for (std::size_t k = c.blocks.size(); k-- > 0;)
      if (c.blocks[k].first == bytes) {
        void* block = c.blocks[k].second;
        c.blocks.erase(c.blocks.begin() + static_cast<std::ptrdiff_t>(k));
        c.bytes -= bytes;
        return block;
      }
  }
  return ::operator new(bytes);
}

void image_buffer_free(void* block, std::size_t bytes) noexcept {
  if (block == nullptr) return;
  BufferCache& c = buffer_cache();
  if (bytes >= (std::size_t(64) << 10)) {  // small blocks: malloc keeps them anyway
    std::lock_guard<std::mutex> lock(c.mutex);
    if (c.blocks.size() < BufferCache::kMaxBlocks && c.bytes + bytes <= BufferCache::kMaxBytes) {
      try {
        c.blocks.emplace_back(bytes, block);
        c.bytes += bytes;
        return;
      } catch (...) {
      }
    }
  }
  ::operator delete(block);
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---------------------------------------------------------------------------------------------
// Prefilter and pyramid

// N x N boxcar, 'valid' part only, by separable running sums: O(1) per pixel. Acc is int32 for
// uint8 input (exact, so the result does not depend on summation order) and double for float.
// Vertical running sums first (vectorised across columns), then the horizontal running sums
// of four output rows at a time, interleaved so that their dependency chains overlap.
// Writes convert(sum) to out (rows - n + 1) x (cols - n + 1): the mean as float, or the sum.
template <typename In, typename Acc, typename Out, typename Convert>
void boxcar_into(const In* pixels, int rows, int cols, int n, Out* out_data, Convert convert) {
  struct {
    int rows, cols;
    Out* data;
    Out* row(int r) { return data + static_cast<std::size_t>(r) * cols; }
  } out{rows - n + 1, cols - n + 1, out_data};
  const int oc = out.cols;
  constexpr int kBlock = 4;
  std::vector<Acc> column(cols, Acc(0));
  std::vector<Acc> block(static_cast<std::size_t>(kBlock) * cols);
  auto input = [&](int r) { return pixels + static_cast<std::size_t>(r) * cols; };
  for (int r = 0; r < n; ++r) {
    const In* p = input(r);
    for (int c = 0; c < cols; ++c) column[c] += static_cast<Acc>(p[c]);
  }
  for (int i0 = 0; i0 < out.rows; i0 += kBlock) {
    const int nb = std::min(kBlock, out.rows - i0);
    for (int b = 0; b < nb; ++b) {
      const int i = i0 + b;
      if (i > 0) {
        const In* add = input(i + n - 1);
        const In* sub = input(i - 1);
        for (int c = 0; c < cols; ++c) column[c] += static_cast<Acc>(add[c]) - static_cast<Acc>(sub[c]);
      }
      std::copy(column.begin(), column.end(), block.begin() + static_cast<std::ptrdiff_t>(b) * cols);
    }
    Acc sum[kBlock] = {};
    for (int b = 0; b < nb; ++b) {
      const Acc* v = block.data() + static_cast<std::size_t>(b) * cols;
      for (int c = 0; c < n; ++c) sum[b] += v[c];
      out.row(i0 + b)[0] = convert(sum[b]);
    }
    if (nb == kBlock) {
      const Acc* v0 = block.data();
      const Acc* v1 = v0 + cols;
      const Acc* v2 = v1 + cols;
      const Acc* v3 = v2 + cols;
      Out* o0 = out.row(i0);
      Out* o1 = out.row(i0 + 1);
      Out* o2 = out.row(i0 + 2);
      Out* o3 = out.row(i0 + 3);
      for (int c = 1; c < oc; ++c) {
        sum[0] += v0[c + n - 1] - v0[c - 1];
        sum[1] += v1[c + n - 1] - v1[c - 1];
        sum[2] += v2[c + n - 1] - v2[c - 1];
        sum[3] += v3[c + n - 1] - v3[c - 1];
        o0[c] = convert(sum[0]);
        o1[c] = convert(sum[1]);
        o2[c] = convert(sum[2]);
        o3[c] = convert(sum[3]);
      }
    } else {
      for (int b = 0; b < nb; ++b) {
        const Acc* v = block.data() + static_cast<std::size_t>(b) * cols;
        Out* o = out.row(i0 + b);
        for (int c = 1; c < oc; ++c) {
          sum[b] += v[c + n - 1] - v[c - 1];
          o[c] = convert(sum[b]);
        }
      }
    }
  }
}

template <typename In, typename Acc>
ImageF boxcar(const In* pixels, int rows, int cols, int n) {
  ImageF out;
  out.rows = rows - n + 1;
  out.cols = cols - n + 1;
  out.data.resize(static_cast<std::size_t>(out.rows) * out.cols);
  const float scale = static_cast<float>(1.0 / (static_cast<double>(n) * n));
  boxcar_into<In, Acc>(pixels, rows, cols, n, out.data.data(),
                       [scale](Acc sum) { return static_cast<float>(sum) * scale; });
  return out;
}

// Both boxcars of a uint8 image, the (m n) x (m n) one from the n x n one's integer sums:
// an (m n)-box sum is the sum of m x m n-box sums spaced n apart, so it is exact (the same
// floats as boxcar() with m n) at a fraction of the cost of a second pass over the source.
void boxcar_pair(const std::uint8_t* pixels, int rows, int cols, int n, int m, ImageF* small,
                 ImageF* large) {
  const int sr = rows - n + 1, sc = cols - n + 1;
  // Scratch kept per thread: a fresh ~0.6 MB block per call costs more in page faults (glibc
  // returns it to the system) than the arithmetic.
  thread_local std::vector<std::int32_t> sums;
  sums.resize(static_cast<std::size_t>(sr) * sc);
  boxcar_into<std::uint8_t, std::int32_t>(pixels, rows, cols, n, sums.data(),
                                          [](std::int32_t v) { return v; });
  const float small_scale = static_cast<float>(1.0 / (static_cast<double>(n) * n));
  small->rows = sr;
  small->cols = sc;
  small->data.resize(sums.size());
  for (std::size_t k = 0; k < sums.size(); ++k) small->data[k] = static_cast<float>(sums[k]) * small_scale;
  const int N = m * n;
  large->rows = rows - N + 1;
  large->cols = cols - N + 1;
  large->data.resize(static_cast<std::size_t>(large->rows) * large->cols);
  const float scale = static_cast<float>(1.0 / (static_cast<double>(N) * N));
  const int lc = large->cols;
  std::vector<std::int32_t> column(sc), row(lc);
  for (int i = 0; i < large->rows; ++i) {
    // vertical comb of the n-box sums, then horizontal; every loop runs along a row, so it
    // vectorises (integer sums: exact in any order)
    const std::int32_t* s0 = sums.data() + static_cast<std::size_t>(i) * sc;
    std::int32_t* __restrict col = column.data();
    std::copy(s0, s0 + sc, col);
    for (int a = 1; a < m; ++a) {
      const std::int32_t* __restrict sa = s0 + static_cast<std::size_t>(a) * n * sc;
      for (int j = 0; j < sc; ++j) col[j] += sa[j];
    }
    std::int32_t* __restrict acc = row.data();
    std::copy(col, col + lc, acc);
    for (int b = 1; b < m; ++b) {
      const std::int32_t* __restrict shifted = col + b * n;
      for (int j = 0; j < lc; ++j) acc[j] += shifted[j];
    }
    float* __restrict o = large->row(i);
    for (int j = 0; j < lc; ++j) o[j] = static_cast<float>(acc[j]) * scale;
  }
}

// boxcar_pair for the accurate defaults (n = 8, N = m n = 32) in 16-bit integer lanes: every
// n-px row sum (<= 8 * 255), n-box sum (<= 64 * 255) and n x N partial sum (<= 256 * 255)
// fits in uint16, so every pass is exact and vectorises 8 lanes wide even with plain SSE2.
// Horizontal first, shared by both images: each source row's n-px sliding sums by doubling
// (s_2w[j] = s_w[j] + s_w[j + w], log2 n passes instead of a serial running sum), kept in a
// ring of the last N + 1 rows. Then the vertical running sums of n and of N of those rows:
// the small image is the first; the large one sums (int32) m of the second, n px apart.
// false (nothing written) when the sums would not fit: the caller uses boxcar_pair.
bool boxcar_pair_u16(const std::uint8_t* pixels, int rows, int cols, int n, int m, ImageF* small,
                     ImageF* large) {
  const int N = m * n;
  constexpr long kMax = 65535 / 255;  // largest count of pixels a uint16 sum holds
  if (n < 2 || (n & (n - 1)) != 0 || static_cast<long>(n) * N > kMax) return false;
  const int sr = rows - n + 1, sc = cols - n + 1, lr = rows - N + 1, lc = cols - N + 1;
  small->rows = sr;
  small->cols = sc;
  small->data.resize(static_cast<std::size_t>(sr) * sc);
  large->rows = lr;
  large->cols = lc;
  large->data.resize(static_cast<std::size_t>(lr) * lc);
  const float small_scale = static_cast<float>(1.0 / (static_cast<double>(n) * n));
  const float scale = static_cast<float>(1.0 / (static_cast<double>(N) * N));
  // ~30 KB for 400 columns: below malloc's mmap threshold, so no page faults per call
  const int R = N + 1;
  std::vector<std::uint16_t> scratch(static_cast<std::size_t>(R + 4) * cols);
  std::uint16_t* ring = scratch.data();  // n-px sums of source rows r % R
  std::uint16_t* vs = ring + static_cast<std::size_t>(R) * cols;  // n-row sums of those
  std::uint16_t* vl = vs + cols;                                   // N-row sums of those
  std::uint16_t* t0 = vl + cols;
  std::uint16_t* t1 = t0 + cols;
  std::vector<std::int32_t> acc(m == 4 ? 0 : lc);
  auto slot = [&](int r) { return ring + static_cast<std::size_t>(r % R) * cols; };
  int done = 0;  // source rows whose sums are in the ring
  auto horizontal = [&](int upto) {  // rows [done, upto)
    for (; done < upto; ++done) {
      const std::uint8_t* __restrict p = pixels + static_cast<std::size_t>(done) * cols;
      std::uint16_t* __restrict out = slot(done);
      std::uint16_t* __restrict b = n == 2 ? out : t0;
      int len = cols - 1;
      for (int j = 0; j < len; ++j) b[j] = static_cast<std::uint16_t>(p[j] + p[j + 1]);
      for (int w = 2; w < n; w *= 2) {
        const std::uint16_t* __restrict a = b;
        b = 2 * w == n ? out : (a == t0 ? t1 : t0);
        len -= w;
        for (int j = 0; j < len; ++j) b[j] = static_cast<std::uint16_t>(a[j] + a[j + w]);
      }
    }
  };
  horizontal(std::min(rows, N));
  std::fill(vs, vs + sc, std::uint16_t(0));
  std::fill(vl, vl + sc, std::uint16_t(0));
  for (int r = 0; r < N; ++r) {
    const std::uint16_t* __restrict h = slot(r);
    if (r < n)
      for (int j = 0; j < sc; ++j) vs[j] = static_cast<std::uint16_t>(vs[j] + h[j]);
    for (int j = 0; j < sc; ++j) vl[j] = static_cast<std::uint16_t>(vl[j] + h[j]);
  }
  for (int i = 0; i < sr; ++i) {
    horizontal(std::min(rows, i + N));
    {
      std::uint16_t* __restrict v = vs;
      float* __restrict o = small->row(i);
      if (i == 0) {
        for (int j = 0; j < sc; ++j) o[j] = static_cast<float>(v[j]) * small_scale;
      } else {
        const std::uint16_t* __restrict add = slot(i + n - 1);
        const std::uint16_t* __restrict sub = slot(i - 1);
        for (int j = 0; j < sc; ++j) {
          const std::uint16_t x = static_cast<std::uint16_t>(v[j] + add[j] - sub[j]);
          v[j] = x;
          o[j] = static_cast<float>(x) * small_scale;
        }
      }
    }
    if (i >= lr) continue;
    std::uint16_t* __restrict v = vl;
    if (i > 0) {
      const std::uint16_t* __restrict add = slot(i + N - 1);
      const std::uint16_t* __restrict sub = slot(i - 1);
      for (int j = 0; j < sc; ++j) v[j] = static_cast<std::uint16_t>(v[j] + add[j] - sub[j]);
    }
    float* __restrict o = large->row(i);
    if (m == 4) {
      for (int j = 0; j < lc; ++j)
        o[j] = static_cast<float>(static_cast<std::int32_t>(v[j]) + v[j + n] + v[j + 2 * n] + v[j + 3 * n]) * scale;
    } else {
      std::int32_t* __restrict a = acc.data();
      for (int j = 0; j < lc; ++j) a[j] = v[j];
      for (int b = 1; b < m; ++b)
        for (int j = 0; j < lc; ++j) a[j] += v[j + b * n];
      for (int j = 0; j < lc; ++j) o[j] = static_cast<float>(a[j]) * scale;
    }
  }
  return true;
}

ImageF half(const ImageF& in) {
  ImageF out;
  out.rows = in.rows / 2;
  out.cols = in.cols / 2;
  out.data.resize(static_cast<std::size_t>(out.rows) * out.cols);
  std::vector<float> pair(in.cols);
  for (int r = 0; r < out.rows; ++r) {
    const float* a = in.row(2 * r);
    const float* b = in.row(2 * r + 1);
    for (int c = 0; c < in.cols; ++c) pair[c] = a[c] + b[c];  // vectorised
    float* o = out.row(r);
    for (int c = 0; c < out.cols; ++c) o[c] = 0.25f * (pair[2 * c] + pair[2 * c + 1]);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Per-pixel I2A on a grid (SPEC section 6)

struct GridSolve {
  int rows = 0, cols = 0;
  std::vector<double> x, y, u, v;  // filtered-image coordinates of the patch centres
  std::vector<std::uint8_t> valid;
};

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
// by +-1 px central differences, sums over the whole overlap.
StepResult translation_step(const ImageF& ref, const ImageF& cur, double tx, double ty,
                            const I2AParams& p, int row_stride) {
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
    const float* r = ref.row(y) + x0;
    const float* ru = ref.row(y - 1) + x0;
    const float* rd = ref.row(y + 1) + x0;
    const float* c0 = cur.row(y + iy) + x0 + ix;
    const float* c1 = cur.row(y + iy + 1) + x0 + ix;
    float acc[5][kLanes] = {};
    int j = 0;
    for (; j + kLanes <= nx; j += kLanes) {
      for (int l = 0; l < kLanes; ++l) {
        const int q = j + l;
        const float w = w00 * c0[q] + w01 * c0[q + 1] + w10 * c1[q] + w11 * c1[q + 1];
        const float e = w - r[q];
        const float g1 = r[q - 1] - r[q + 1];
        const float g2 = ru[q] - rd[q];
        acc[0][l] += g1 * g1;
        acc[1][l] += g1 * g2;
        acc[2][l] += g2 * g2;
        acc[3][l] += e * g1;
        acc[4][l] += e * g2;
      }
    }
    for (; j < nx; ++j) {
      const float w = w00 * c0[j] + w01 * c0[j + 1] + w10 * c1[j] + w11 * c1[j + 1];
      const float e = w - r[j];
      const float g1 = r[j - 1] - r[j + 1];
      const float g2 = ru[j] - rd[j];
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
  if (solve2(S[0], S[1], S[2], S[3], S[4], npix, 2.0, p, 1.0, &xh, &yh)) {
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

// -------------------------------------------------------------------------------------------
// Parameters

I2AParams I2AParams::paper() { return I2AParams{}; }

I2AParams I2AParams::accurate() {
  I2AParams p;
  p.iterate = true;
  p.row_stride = 2;
  p.fine_prefilter = 8;
  return p;
}

void I2AParams::validate() const {
  if (prefilter < 1) fail("prefilter must be >= 1 px, got ", prefilter);
  if (patch < 1) fail("patch must be >= 1 px, got ", patch);
  if (shift < 1) fail("shift must be >= 1 px, got ", shift);
  if (grid < 1) fail("grid must be >= 1, got ", grid);
  require_non_negative(min_gradient, "min_gradient");
  if (!(min_eigen_ratio >= 0.0 && min_eigen_ratio < 1.0))
    fail("min_eigen_ratio must be in [0, 1), got ", min_eigen_ratio);
  if (levels < 0 || levels > 10) fail("levels must be in [0, 10], got ", levels);
  if (search_radius < 0) fail("search_radius must be >= 0, got ", search_radius);
  if (finest_level < 0 || finest_level > levels)
    fail("finest_level must be in [0, levels=", levels, "], got ", finest_level);
  if (max_iterations < 1) fail("max_iterations must be >= 1, got ", max_iterations);
  require_positive(tolerance, "tolerance");
  if (refine_shift < 1) fail("refine_shift must be >= 1 px, got ", refine_shift);
  if (row_stride < 1) fail("row_stride must be >= 1, got ", row_stride);
  if (fine_prefilter < 0 || fine_prefilter > prefilter)
    fail("fine_prefilter must be in [0, prefilter=", prefilter, "] px (0 = none), got ", fine_prefilter);
}

int I2AParams::min_image_size() const {
  const int d = iterate ? refine_shift : shift;
  return prefilter - 1 + 2 * d + patch;
}

int FlowField::count_valid() const {
  int n = 0;
  for (auto v : valid) n += v ? 1 : 0;
  return n;
}

// -------------------------------------------------------------------------------------------
// I2A

I2A::I2A(const I2AParams& params) : params_(params) { params_.validate(); }

namespace {
void check_image(int rows, int cols, const I2AParams& p) {
  if (rows <= 0 || cols <= 0) fail("image is empty (", rows, " x ", cols, ")");
  const int need = p.min_image_size();
  if (rows < need || cols < need)
    fail("image of ", rows, " x ", cols, " px is too small for prefilter=", p.prefilter,
         ", patch=", p.patch, ", ", (p.iterate ? "refine_shift=" : "shift="),
         (p.iterate ? p.refine_shift : p.shift), ": needs at least ", need, " x ", need);
}

void add_levels(PreparedImage& out, const I2AParams& p) {
  if (!p.iterate) return;
  for (int k = 0; k < p.levels; ++k) {
    const ImageF& last = out.levels.back();
    if (last.rows / 2 < 16 || last.cols / 2 < 16) break;
    out.levels.push_back(half(last));
  }
}
}  // namespace

PreparedImage I2A::prepare(const std::uint8_t* pixels, int rows, int cols) const {
  check_image(rows, cols, params_);
  if (!pixels) fail("image pointer is null");
  PreparedImage out;
  out.source_rows = rows;
  out.source_cols = cols;
  out.prefilter = params_.prefilter;
  out.pyramid = params_.iterate ? params_.levels : 0;
  const int fine = params_.iterate ? params_.fine_prefilter : 0;
  if (fine > 0 && params_.prefilter % fine == 0) {
    out.levels.emplace_back();
    const int m = params_.prefilter / fine;
    if (!boxcar_pair_u16(pixels, rows, cols, fine, m, &out.fine, &out.levels[0]))
      boxcar_pair(pixels, rows, cols, fine, m, &out.fine, &out.levels[0]);
  } else {
    out.levels.push_back(boxcar<std::uint8_t, std::int32_t>(pixels, rows, cols, params_.prefilter));
    if (fine > 0) out.fine = boxcar<std::uint8_t, std::int32_t>(pixels, rows, cols, fine);
  }
  out.fine_prefilter = fine;
  add_levels(out, params_);
  return out;
}

PreparedImage I2A::prepare(const float* pixels, int rows, int cols) const {
  check_image(rows, cols, params_);
  if (!pixels) fail("image pointer is null");
  const std::size_t n = static_cast<std::size_t>(rows) * cols;
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(pixels[i]))
      fail("image pixel (", i / cols, ", ", i % cols, ") is not finite: ", pixels[i]);
  PreparedImage out;
  out.source_rows = rows;
  out.source_cols = cols;
  out.prefilter = params_.prefilter;
  out.pyramid = params_.iterate ? params_.levels : 0;
  out.levels.push_back(boxcar<float, double>(pixels, rows, cols, params_.prefilter));
  add_levels(out, params_);
  if (params_.iterate && params_.fine_prefilter > 0) {
    out.fine_prefilter = params_.fine_prefilter;
    out.fine = boxcar<float, double>(pixels, rows, cols, params_.fine_prefilter);
  }
  return out;
}

void I2A::check_pair(const PreparedImage& ref, const PreparedImage& cur) const {
  if (ref.empty()) fail("reference image is not prepared");
  if (cur.empty()) fail("current image is not prepared");
  if (ref.source_rows != cur.source_rows || ref.source_cols != cur.source_cols)
    fail("reference and current images differ in shape: ", ref.source_rows, " x ",
         ref.source_cols, " vs ", cur.source_rows, " x ", cur.source_cols);
  // Paper mode reads only level 0, so it also measures images prepared with a pyramid (the
  // closed loop's frames, prepared once for an accurate snapshot and the paper-mode flow).
  const int pyramid = params_.iterate ? params_.levels : 0;
  const int fine = params_.iterate ? params_.fine_prefilter : 0;
  if (ref.prefilter != params_.prefilter || cur.prefilter != params_.prefilter ||
      (params_.iterate && (ref.pyramid != pyramid || cur.pyramid != pyramid ||
                           ref.fine_prefilter != fine || cur.fine_prefilter != fine)))
    fail("images were prepared with other settings (prefilter ", ref.prefilter, " / ",
         cur.prefilter, ", pyramid levels ", ref.pyramid, " / ", cur.pyramid, ", fine_prefilter ",
         ref.fine_prefilter, " / ", cur.fine_prefilter, "; this I2A uses prefilter ",
         params_.prefilter, ", pyramid levels ", pyramid, ", fine_prefilter ", fine,
         "): prepare them with this I2A");
  check_image(ref.source_rows, ref.source_cols, params_);
}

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
  const int coarsest = static_cast<int>(ref.levels.size()) - 1;
  const int finest = std::min(p.finest_level, coarsest);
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
  auto iterate = [&](const ImageF& r, const ImageF& c, int stride, double tol) {
    for (int it = 0; it < p.max_iterations; ++it) {
      const StepResult s = translation_step(r, c, tx, ty, p, stride);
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
    if (!iterate(ref.fine, cur.fine, p.row_stride, p.tolerance)) return out;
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
                         const Similarity* start_from) const {
  // Global similarity, coarse to fine from the translation, fitted down to level 1 (the
  // per-patch residual at level 0 absorbs what is left; a quarter of the full-resolution cost).
  // start_from (tracking): the previous pair's full similarity instead of a translation-only
  // fit with no scale and rotation, so that a scale change far beyond the cold-start capture
  // range (~12 %) is followed frame by frame.
  const I2AParams& p = params_;
  const double cx0 = 0.5 * ref.source_cols - ref.offset(), cy0 = 0.5 * ref.source_rows - ref.offset();
  if (start_from != nullptr) {
    model[0] = start_from->dx;
    model[1] = start_from->dy;
    model[2] = (1.0 + start_from->scale) * std::cos(start_from->rotation) - 1.0;
    model[3] = (1.0 + start_from->scale) * std::sin(start_from->rotation);
  } else {
    const Translation t = translation(ref, cur, guess);
    model[0] = t.dx;
    model[1] = t.dy;
    model[2] = model[3] = 0.0;
    if (!t.valid) return false;
  }
  const int start = std::min(2, static_cast<int>(ref.levels.size()) - 1);
  const int stop = std::min(1, start);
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

FlowField I2A::flow_field(const PreparedImage& ref, const PreparedImage& cur, bool dense,
                          const Eigen::Vector2d& guess) const {
  check_pair(ref, cur);
  const I2AParams& p = params_;
  const double offset = ref.offset();
  FlowField field;
  field.centre_x = 0.5 * ref.source_cols;
  field.centre_y = 0.5 * ref.source_rows;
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
      field.x[k] = g.x[k] + offset;
      field.y[k] = g.y[k] + offset;
      double mu = 0.0, mv = 0.0;
      if (model) {
        const double X = g.x[k] - cx0, Y = g.y[k] - cy0;
        mu = model[0] + model[2] * X - model[3] * Y;
        mv = model[1] + model[2] * Y + model[3] * X;
      }
      field.u[k] = g.valid[k] ? g.u[k] + mu : kNaN;
      field.v[k] = g.valid[k] ? g.v[k] + mv : kNaN;
    }
  };
  if (!p.iterate) {
    fill(per_pixel_grid(ref.levels[0], cur.levels[0], nullptr, p.shift, p.patch, dense ? 0 : p.grid, p),
         nullptr, 0.0, 0.0);
    return field;
  }
  // Accurate: global similarity, then the per-patch residual at full resolution.
  const double cx0 = field.centre_x - offset, cy0 = field.centre_y - offset;
  const ImageF& r0 = ref.levels[0];
  const ImageF& c0 = cur.levels[0];
  double model[4];
  const bool ok = fit_similarity(ref, cur, guess, model);
  // Warp the current image by the model; the residual is solved with the small shift.
  ImageF warped;
  warped.rows = r0.rows;
  warped.cols = r0.cols;
  warped.data.assign(r0.data.size(), 0.0f);
  std::vector<std::uint8_t> mask(r0.data.size(), 0);
  if (ok) {
    for (int y = 0; y < r0.rows; ++y) {
      // Along a row the sample point is affine in x: xs = ax x + bx, ys = ay x + by.
      const double Y = y - cy0;
      const double ax = 1.0 + model[2], bx = model[0] - model[2] * cx0 - model[3] * Y;
      const double ay = model[3], by = y + model[1] + model[2] * Y - model[3] * cx0;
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
  GridSolve g = per_pixel_grid(r0, warped, &mask, p.refine_shift, p.patch, dense ? 0 : p.grid, p);
  if (!ok) std::fill(g.valid.begin(), g.valid.end(), 0);
  fill(g, model, cx0, cy0);
  return field;
}

// -------------------------------------------------------------------------------------------
// Loom and scale change (SPEC eq 9, 10)

double scale_change(const FlowField& field) {
  // Eq 9 over mirror pairs: grid point (r, c) on the right with (r, cols - 1 - c) on the left,
  // both valid. Pairs share their row, so a rotation (u = -theta y) cancels exactly even when
  // invalid patches make the valid set asymmetric; with every point valid this is eq 9 itself.
  double ur = 0, ul = 0, xr = 0, xl = 0;
  int n = 0;
  for (int r = 0; r < field.grid_rows; ++r)
    for (int c = 0; c < field.grid_cols / 2; ++c) {
      const std::size_t left = static_cast<std::size_t>(r) * field.grid_cols + c;
      const std::size_t right = static_cast<std::size_t>(r) * field.grid_cols + (field.grid_cols - 1 - c);
      if (!field.valid[left] || !field.valid[right]) continue;
      if (!(field.x[right] > field.centre_x && field.x[left] < field.centre_x)) continue;
      ur += field.u[right];
      xr += field.x[right];
      ul += field.u[left];
      xl += field.x[left];
      ++n;
    }
  if (n == 0) return kNaN;
  return (ur - ul) / (xr - xl);  // (mean u_R - mean u_L) / (2 d)
}

double loom(const FlowField& field) { return -scale_change(field); }

Eigen::Vector2d mean_flow(const FlowField& field) {
  double su = 0.0, sv = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < field.u.size(); ++i) {
    if (!field.valid[i]) continue;
    su += field.u[i];
    sv += field.v[i];
    ++n;
  }
  if (n == 0) return Eigen::Vector2d::Constant(kNaN);
  return {su / n, sv / n};
}

}  // namespace snaphover
