// The I2A's parameters and entry point. The work is in prefilter.cpp (prefilter, pyramid),
// per_pixel.cpp (the single-step grid solve, flow fields), registration.cpp (translation and
// similarity) and loom.cpp.
#include "vision/i2a.hpp"

#include "common/check.hpp"
#include "vision/i2a_detail.hpp"

namespace snaphover {

// -------------------------------------------------------------------------------------------
// Parameters

I2AParams I2AParams::paper() { return I2AParams{}; }

I2AParams I2AParams::accurate() {
  I2AParams p;
  p.mode = I2AMode::Accurate;
  p.fine_prefilter = 8;
  // The fine iterations sum every 4th row, half the fine boxcar's width. A noise-free
  // translation's fixed point is exact on any subset of rows, but the bilinear warp's error
  // (~ a (1 - a) f_yy at a sub-pixel shift a) is cancelled by the gradient only when the sums
  // sample f_y f_yy, whose band reaches twice the boxcar's, densely enough: at every 8th row
  // the rows estimate of a 0.55 px vibration came out 2-5 % off (200-400 px cameras; every 4th
  // row: -2.2 % at 200 px, within 0.3 % at 300-400 px; every 2nd: within 0.3 %). On the
  // generated hard scenes, with and without 2 gray levels of noise, every 4th row is as
  // precise as every 2nd (benchmarks/vision.py). The iterations are bound by memory
  // traffic (reference rows y-1, y, y+1 and current rows y, y+1 per sampled row): 5/8 of it.
  p.row_stride = 4;
  return p;
}

void I2AParams::validate() const {
  // Every integer within a range that makes sense for an image (kMaxImageSide px a side), so
  // that no size computed from them (min_image_size, search windows) can wrap.
  constexpr int kMaxImageSide = 1 << 14;
  auto within = [](int value, int low, int high, const char* name, const char* unit) {
    if (value < low || value > high) fail(name, " must be in [", low, ", ", high, "]", unit, ", got ", value);
  };
  within(prefilter, 1, kMaxImageSide, "prefilter", " px");
  within(patch, 1, kMaxImageSide, "patch", " px");
  within(shift, 1, kMaxImageSide, "shift", " px");
  within(grid, 1, kMaxImageSide, "grid", "");
  within(search_radius, 0, 256, "search_radius", " px of the coarsest level");
  within(max_iterations, 1, 1000, "max_iterations", "");
  within(refine_shift, 1, kMaxImageSide, "refine_shift", " px");
  within(row_stride, 1, kMaxImageSide, "row_stride", "");
  require_non_negative(min_gradient, "min_gradient");
  if (!(min_eigen_ratio >= 0.0 && min_eigen_ratio < 1.0))
    fail("min_eigen_ratio must be in [0, 1), got ", min_eigen_ratio);
  if (levels < 0 || levels > 10) fail("levels must be in [0, 10], got ", levels);
  if (finest_level < 0 || finest_level > levels)
    fail("finest_level must be in [0, levels=", levels, "], got ", finest_level);
  require_positive(tolerance, "tolerance");
  if (fine_prefilter < 0 || fine_prefilter > prefilter)
    fail("fine_prefilter must be in [0, prefilter=", prefilter, "] px (0 = none), got ", fine_prefilter);
}

int I2AParams::min_image_size() const {
  const int d = coarse_to_fine() ? refine_shift : shift;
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

void I2A::check_pair(const PreparedImage& ref, const PreparedImage& cur) const {
  if (ref.empty()) fail("reference image is not prepared");
  if (cur.empty()) fail("current image is not prepared");
  if (ref.source_rows != cur.source_rows || ref.source_cols != cur.source_cols)
    fail("reference and current images differ in shape: ", ref.source_rows, " x ",
         ref.source_cols, " vs ", cur.source_rows, " x ", cur.source_cols);
  // Paper mode reads only level 0, so it also measures images prepared with a pyramid (the
  // closed loop's frames, prepared once for an accurate snapshot and the paper-mode flow).
  const int pyramid = params_.coarse_to_fine() ? params_.levels : 0;
  const int fine = params_.coarse_to_fine() ? params_.fine_prefilter : 0;
  if (ref.prefilter != params_.prefilter || cur.prefilter != params_.prefilter ||
      (params_.coarse_to_fine() && (ref.pyramid != pyramid || cur.pyramid != pyramid ||
                           ref.fine_prefilter != fine || cur.fine_prefilter != fine)))
    fail("images were prepared with other settings (prefilter ", ref.prefilter, " / ",
         cur.prefilter, ", pyramid levels ", ref.pyramid, " / ", cur.pyramid, ", fine_prefilter ",
         ref.fine_prefilter, " / ", cur.fine_prefilter, "; this I2A uses prefilter ",
         params_.prefilter, ", pyramid levels ", pyramid, ", fine_prefilter ", fine,
         "): prepare them with this I2A");
  i2a_detail::check_image(ref.source_rows, ref.source_cols, params_);
}

}  // namespace snaphover
