// Internals of the I2A shared between its files (vision/prefilter.cpp, per_pixel.cpp,
// registration.cpp); not part of the public API (vision/i2a.hpp is the one entry point).
#pragma once

#include <cstdint>
#include <vector>

#include "vision/i2a.hpp"

namespace snaphover::i2a_detail {

// Throws unless an image of rows x cols suits the settings p.
void check_image(int rows, int cols, const I2AParams& p);

// 2x2 solve of the I2A normal equations; returns false where the gradient matrix is too weak or
// too one-dimensional. grad_scale converts the g images to gradients (g ~ grad_scale * df/dx).
bool solve2(double A, double B, double E, double C, double F, double npix, double grad_scale, const I2AParams& p,
            double shift, double* xh, double* yh);

// The single-step I2A solved on a grid of patches
// (docs/model.md § I2A: the paper's single step and coarse-to-fine).
struct GridSolve {
  int rows = 0, cols = 0;
  std::vector<double> x, y, u, v;  // filtered-image coordinates of the patch centres
  std::vector<std::uint8_t> valid;
};
// Patch positions: a G x G grid, or (G = 0, dense) every position where the patch fits.
// f0 = reference, f = current (same size), D the reference shift, P the patch side. mask
// (optional, 1 = usable pixel of f) excludes patches that touch unusable pixels.
GridSolve per_pixel_grid(const ImageF& f0, const ImageF& f, const std::vector<std::uint8_t>* mask, int D, int P,
                         int G, const I2AParams& p);

// Columns x in [lo, hi) of a row of n for which both sample coordinates a x + b lie in
// [0, limit) (so that the bilinear 2x2 neighbourhood exists).
void sample_range(double ax, double bx, int limit_x, double ay, double by, int limit_y, int n, int* lo, int* hi);

}  // namespace snaphover::i2a_detail
