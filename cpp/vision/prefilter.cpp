// The I2A's prefilter and pyramid (docs/model.md § I2A: the paper's single step and coarse-to-fine):
// the boxcar of the prefilter (and the lighter fine boxcar), then 2x2-block averages, prepared
// once per image (I2A::prepare).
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

void check_image(int rows, int cols, const I2AParams& p) {
  if (rows <= 0 || cols <= 0) fail("image is empty (", rows, " x ", cols, ")");
  const int need = p.min_image_size();
  if (rows < need || cols < need)
    fail("image of ", rows, " x ", cols, " px is too small for prefilter=", p.prefilter,
         ", patch=", p.patch, ", ", (p.coarse_to_fine() ? "refine_shift=" : "shift="),
         (p.coarse_to_fine() ? p.refine_shift : p.shift), ": needs at least ", need, " x ", need);
}

}  // namespace i2a_detail

using i2a_detail::check_image;

namespace {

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
// the small image is the first, kept as those sums (PreparedImage::fine_sums); the large one
// sums (int32) m of the second, n px apart.
// false (nothing written) when the sums would not fit: the caller uses boxcar_pair.
bool boxcar_pair_u16(const std::uint8_t* pixels, int rows, int cols, int n, int m, ImageU16* small,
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
      std::uint16_t* __restrict o = small->row(i);
      if (i == 0) {
        for (int j = 0; j < sc; ++j) o[j] = v[j];
      } else {
        const std::uint16_t* __restrict add = slot(i + n - 1);
        const std::uint16_t* __restrict sub = slot(i - 1);
        for (int j = 0; j < sc; ++j) {
          const std::uint16_t x = static_cast<std::uint16_t>(v[j] + add[j] - sub[j]);
          v[j] = x;
          o[j] = x;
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

void add_levels(PreparedImage& out, const I2AParams& p) {
  if (!p.coarse_to_fine()) return;
  for (int k = 0; k < p.levels; ++k) {
    const ImageF& last = out.levels.back();
    if (last.rows / 2 < 16 || last.cols / 2 < 16) break;
    out.levels.push_back(half(last));
  }
}
}  // namespace

ImageF PreparedImage::fine_image() const {
  if (fine_sums.data.empty()) return fine;
  // n x n sums to means: n^2 is a power of 2 here (boxcar_pair_u16), so the product is exact
  ImageF out;
  out.rows = fine_sums.rows;
  out.cols = fine_sums.cols;
  out.data.resize(fine_sums.data.size());
  const float scale = static_cast<float>(1.0 / (static_cast<double>(fine_prefilter) * fine_prefilter));
  for (std::size_t k = 0; k < out.data.size(); ++k) out.data[k] = static_cast<float>(fine_sums.data[k]) * scale;
  return out;
}

PreparedImage I2A::prepare(const std::uint8_t* pixels, int rows, int cols) const {
  check_image(rows, cols, params_);
  if (!pixels) fail("image pointer is null");
  PreparedImage out;
  out.source_rows = rows;
  out.source_cols = cols;
  out.prefilter = params_.prefilter;
  out.pyramid = params_.coarse_to_fine() ? params_.levels : 0;
  const int fine = params_.coarse_to_fine() ? params_.fine_prefilter : 0;
  // A uint8 box sum fits int32 while 255 n^2 <= 2^31 - 1, i.e. n <= 2901 px; a larger box
  // (prefilter may reach 2^14 px) sums in int64 (in int32 it wrapped: negative means).
  constexpr int kMaxInt32Box = 2901;
  auto box = [&](int n) {
    return n <= kMaxInt32Box ? boxcar<std::uint8_t, std::int32_t>(pixels, rows, cols, n)
                             : boxcar<std::uint8_t, std::int64_t>(pixels, rows, cols, n);
  };
  if (fine > 0 && params_.prefilter % fine == 0 && params_.prefilter <= kMaxInt32Box) {
    out.levels.emplace_back();
    const int m = params_.prefilter / fine;
    if (!boxcar_pair_u16(pixels, rows, cols, fine, m, &out.fine_sums, &out.levels[0]))
      boxcar_pair(pixels, rows, cols, fine, m, &out.fine, &out.levels[0]);
  } else {
    out.levels.push_back(box(params_.prefilter));
    if (fine > 0) out.fine = box(fine);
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
  out.pyramid = params_.coarse_to_fine() ? params_.levels : 0;
  out.levels.push_back(boxcar<float, double>(pixels, rows, cols, params_.prefilter));
  add_levels(out, params_);
  if (params_.coarse_to_fine() && params_.fine_prefilter > 0) {
    out.fine_prefilter = params_.fine_prefilter;
    out.fine = boxcar<float, double>(pixels, rows, cols, params_.fine_prefilter);
  }
  return out;
}

}  // namespace snaphover
