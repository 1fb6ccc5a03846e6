// Srinivasan's Image Interpolation Algorithm (I2A) for optic flow, snapshot displacement and
// loom (docs/model.md § I2A: the paper's single step and coarse-to-fine), in two modes:
//  - paper: boxcar prefilter, per-pixel 2x2 solve with reference shift D over a P x P box
//    window (integral images, O(1) per pixel), G x G grid, mean translation. Single step,
//    so biased: on a sinusoid of wavenumber k it returns D sin(k s) / sin(k D) for a shift s.
//  - accurate: the same prefiltered images, registered coarse to fine on a 2x2-block pyramid
//    (an exhaustive integer search at the coarsest level, then Gauss-Newton iterations that
//    warp the current image bilinearly by the estimate and re-solve the residual with a
//    +-1 px reference shift over the whole overlap). The fixed point is where the warped
//    image matches the reference, so the finite-difference bias of the single step is gone.
//    translation() does its last iterations on a lighter (fine_prefilter, 8 px) boxcar of the
//    source instead of pyramid level 0: precise on sharp-edged, piecewise-flat scenes too.
//
// Conventions: images are row-major, origin top-left; a displacement (dx, dy) is the motion of
// image content from the reference to the current image, +dx = columns right, +dy = rows down,
// in pixels of the source image. Pixel (r, c) is centred at image coordinates (c + 0.5, r + 0.5).
#pragma once

#include <cstddef>
#include <cstdint>
#include <new>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace snaphover {

// Which registration an I2A runs: the paper's single step, or the coarse-to-fine iterative
// registration of accurate mode (I2AParams::accurate() also tunes row_stride and fine_prefilter).
enum class I2AMode { Paper, Accurate };

struct I2AParams {
  int prefilter = 32;  // N: width of the N x N boxcar prefilter (px); 1 = none
  int patch = 128;     // P: width of the P x P box window of the per-pixel solve (px)
  int shift = 32;      // D: reference shift of the per-pixel solve (px)
  int grid = 16;       // G: the flow field is sampled on a G x G grid of patch centres
  // Validity of a 2x2 solve: the smaller eigenvalue of the gradient matrix, expressed as an rms
  // gradient of the prefiltered image (intensity units per px), must reach min_gradient, and
  // the eigenvalue ratio (smaller / larger) must reach min_eigen_ratio (aperture problem).
  double min_gradient = 1e-4;
  double min_eigen_ratio = 1e-3;

  // Accurate mode (mode = Accurate). translation() registers coarse to fine; flow_field() fits a
  // global similarity (translation, scale, rotation) the same way and adds the per-pixel
  // residual solved with refine_shift as the reference shift.
  I2AMode mode = I2AMode::Paper;
  int levels = 4;           // pyramid levels above the prefiltered image (each halves the size)
  int search_radius = 5;    // exhaustive integer search radius at the coarsest level (its px)
  int finest_level = 0;     // level the iterations stop at (0 = full resolution)
  int max_iterations = 8;   // Gauss-Newton iterations per level
  // A level stops when the update is below tolerance, in source px (tolerance / 2^k in px of
  // level k). The last update is applied, so the error left is far below the tolerance.
  double tolerance = 0.02;
  int refine_shift = 2;     // reference shift of the residual per-pixel solve (px)
  int row_stride = 1;       // full-resolution iterations use every row_stride-th row (accurate: 4)
  // Width of a lighter boxcar (px) on which translation() does its final full-resolution
  // iterations, instead of level 0 of the prefilter pyramid (0 = none; accurate: 8). The
  // 32 px boxcar spreads each sharp edge over 32 px, and there the quantisation of a
  // sub-pixel-shifted edge (its ringing, rounded to whole gray levels) biases the fixed point
  // by up to ~0.1 px on piecewise-flat scenes; on an 8 px boxcar it stays near 0.01 px. The
  // pyramid above it (capture range, coarse search) still comes from the prefilter image.
  int fine_prefilter = 0;

  // Exactly the paper's snapshot settings: 32 prefilter, 128 patch, D = 32, 16 x 16 grid,
  // single step.
  static I2AParams paper();
  // Paper prefilter and grid, iterative coarse-to-fine registration.
  static I2AParams accurate();
  bool coarse_to_fine() const { return mode == I2AMode::Accurate; }
  // Throws std::invalid_argument naming the bad field.
  void validate() const;
  // Smallest image (rows = cols) these settings accept.
  int min_image_size() const;

  /// f(name, member) for every field, in order: the one list of them (bindings, Python).
  template <typename F>
  static void for_each_field(F&& f) {
    f("prefilter", &I2AParams::prefilter);
    f("patch", &I2AParams::patch);
    f("shift", &I2AParams::shift);
    f("grid", &I2AParams::grid);
    f("min_gradient", &I2AParams::min_gradient);
    f("min_eigen_ratio", &I2AParams::min_eigen_ratio);
    f("mode", &I2AParams::mode);
    f("levels", &I2AParams::levels);
    f("search_radius", &I2AParams::search_radius);
    f("finest_level", &I2AParams::finest_level);
    f("max_iterations", &I2AParams::max_iterations);
    f("tolerance", &I2AParams::tolerance);
    f("refine_shift", &I2AParams::refine_shift);
    f("row_stride", &I2AParams::row_stride);
    f("fine_prefilter", &I2AParams::fine_prefilter);
  }
};

// Image buffers come from a small cache of freed blocks of the same size: every frame's
// prepared image is as large as the last one, and without the cache glibc returns the
// freed ~1.3 MB to the system after each frame and page-faults it back in on the next,
// which costs more than computing the images (thread-safe; at most 16 MB cached). Measured
// without it: the accurate prepare ~0.55-0.7 ms instead of ~0.16 ms (400 x 400).
void* image_buffer_allocate(std::size_t bytes);
void image_buffer_free(void* block, std::size_t bytes) noexcept;

template <typename T>
struct ImageBufferAllocator {
  using value_type = T;
  ImageBufferAllocator() = default;
  template <typename U>
  ImageBufferAllocator(const ImageBufferAllocator<U>&) {}
  T* allocate(std::size_t n) { return static_cast<T*>(image_buffer_allocate(n * sizeof(T))); }
  void deallocate(T* p, std::size_t n) noexcept { image_buffer_free(p, n * sizeof(T)); }
  // resize() default-initialises (no zero fill: every pixel is written before it is read)
  template <typename U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
  template <typename U>
  bool operator==(const ImageBufferAllocator<U>&) const { return true; }
  template <typename U>
  bool operator!=(const ImageBufferAllocator<U>&) const { return false; }
};

// A single-channel image, row-major.
template <typename T>
struct Image {
  int rows = 0;
  int cols = 0;
  std::vector<T, ImageBufferAllocator<T>> data;
  const T* row(int r) const { return data.data() + static_cast<std::size_t>(r) * cols; }
  T* row(int r) { return data.data() + static_cast<std::size_t>(r) * cols; }
};
using ImageF = Image<float>;
using ImageU16 = Image<std::uint16_t>;

// An image prefiltered once; reusable as the reference of the next frame's flow and against
// the snapshot. levels[0] is the boxcar-filtered image: (rows - N + 1) x (cols - N + 1), its
// pixel (i, j) is the mean of source rows i..i+N-1, columns j..j+N-1, centred at source image
// coordinates (j + N/2, i + N/2). levels[k] averages 2x2 blocks of levels[k-1].
struct PreparedImage {
  int source_rows = 0;
  int source_cols = 0;
  int prefilter = 0;
  int pyramid = 0;  // pyramid levels requested by the I2A that prepared it (0 in paper mode)
  std::vector<ImageF> levels;
  // Accurate mode with fine_prefilter > 0: the source boxcar-filtered with that width,
  // (rows - n + 1) x (cols - n + 1), pixel (i, j) centred at (j + n/2, i + n/2).
  // The fine image is kept one of two ways: fine_sums, the exact n x n box sums of a uint8
  // frame (n^2 * 255 fits 16 bits up to n = 16; fine_sums / n^2 is the mean), half the memory
  // of floats, which the fine iterations' speed is bound by; or fine, the means as floats
  // (float frames, wider boxes). The other one is empty.
  int fine_prefilter = 0;
  ImageF fine;
  ImageU16 fine_sums;
  // The fine image as float means, whichever way it is kept (a copy; empty without one).
  ImageF fine_image() const;
  bool empty() const { return levels.empty(); }
  double offset() const { return 0.5 * prefilter; }  // source coordinate of filtered index 0
};

struct Translation {
  double dx = 0.0;  // content displacement, +columns (px)
  double dy = 0.0;  // content displacement, +rows (px)
  bool valid = false;
  int iterations = 0;  // Gauss-Newton iterations summed over levels (0 in paper mode)
};

// Flow sampled on a grid of patch centres (or dense: every patch position); arrays are
// grid_rows x grid_cols, row-major.
struct FlowField {
  int grid_rows = 0;
  int grid_cols = 0;
  std::vector<double> x;  // patch centre, source image coordinates (px)
  std::vector<double> y;
  std::vector<double> u;  // content displacement, +columns (px); NaN where invalid
  std::vector<double> v;  // content displacement, +rows (px); NaN where invalid
  std::vector<std::uint8_t> valid;
  double centre_x = 0.0;  // image centre, source image coordinates
  double centre_y = 0.0;
  int count_valid() const;
};

// Global similarity between two images: content at image point x in the reference appears at
// c + t + (1 + scale) R(rotation) (x - c) in the current image, c = image centre.
struct Similarity {
  double dx = 0.0;        // translation of the image centre, +columns (px)
  double dy = 0.0;        // +rows (px)
  double scale = 0.0;     // magnification - 1: the scale change s (> 0 = closer), -loom
  double rotation = 0.0;  // rad, from +columns towards +rows (clockwise on screen)
  bool valid = false;
};

class I2A {
 public:
  explicit I2A(const I2AParams& params = I2AParams::paper());
  const I2AParams& params() const { return params_; }

  PreparedImage prepare(const std::uint8_t* pixels, int rows, int cols) const;
  PreparedImage prepare(const float* pixels, int rows, int cols) const;

  // Mean content displacement from ref to cur. guess: a prior estimate (px), used to centre
  // the coarse search and as the starting point (accurate mode); ignored in paper mode.
  // A textureless pair gives NaN with valid = false (not an error).
  Translation translation(const PreparedImage& ref, const PreparedImage& cur,
                          const Eigen::Vector2d& guess = Eigen::Vector2d::Zero()) const;
  // Tracking: the same registration started from guess at pyramid level start_level, without
  // the coarse search at the top (translation() searches +-search_radius coarsest px around its
  // guess). For a guess within that level's capture range, e.g. the last frame's flow: with
  // accurate mode's 32 px prefilter, from level 2 every guess up to 24 px off converged on the
  // test textures (grass, pink, brown, band, blobs; some fail from 28-40 px). From farther it
  // can fail or land in a wrong minimum. Paper mode: translation().
  Translation translation_from(const PreparedImage& ref, const PreparedImage& cur,
                               const Eigen::Vector2d& guess, int start_level) const;

  // Per-pixel solve sampled on the G x G grid (paper mode: single step with D; accurate mode:
  // global similarity plus the residual solved with refine_shift). dense = true returns every
  // pixel whose patch fits instead of the grid (same O(1)-per-pixel running sums). guess: as
  // for translation() (accurate mode's global fit starts from it).
  // level (accurate mode; 0 in paper mode): the pyramid level the field is computed at. The
  // similarity is fitted down to level + 1 (level 1 at full resolution), the residual is solved
  // on level `level` with a patch of patch / 2^level and a reference shift of
  // max(1, refine_shift / 2^level) px of that level, on the same G x G grid of patch positions;
  // centres and vectors are returned in source px as at level 0. Level 2 costs ~1/12 of the
  // full-resolution field (it has 1/16 of the pixels); on the closed loop's rendered frames its
  // mean flow and loom are as unbiased, with ~1.5x the noise (~0.04 px, ~4e-4 per frame).
  FlowField flow_field(const PreparedImage& ref, const PreparedImage& cur, bool dense = false,
                       const Eigen::Vector2d& guess = Eigen::Vector2d::Zero(), int level = 0) const;

  // Global similarity (translation, scale change, rotation). Accurate mode: fitted by the same
  // coarse-to-fine Gauss-Newton iterations down to pyramid level 1 (no dense residual, so much
  // cheaper than flow_field); paper mode: least squares on the single-step grid field.
  Similarity similarity(const PreparedImage& ref, const PreparedImage& cur,
                        const Eigen::Vector2d& guess = Eigen::Vector2d::Zero()) const;
  // Tracking: start from a previous pair's full similarity (translation, scale, rotation), so
  // that scale changes far beyond the cold-start capture range are followed frame by frame.
  // An invalid guess is a cold start (the call above from zero); paper mode uses its dx, dy.
  Similarity similarity(const PreparedImage& ref, const PreparedImage& cur,
                        const Similarity& guess) const;

 private:
  // The one choice of algorithm (params_.mode) for a translation: the paper's single step or
  // coarse to fine (start_level as for coarse_to_fine_translation; the single step has no guess).
  Translation register_translation(const PreparedImage& ref, const PreparedImage& cur,
                                   const Eigen::Vector2d& guess, int start_level) const;
  // Paper mode's translation: the mean of the valid per-pixel solves (shift D, patch P) on the
  // G x G grid of level 0.
  Translation single_step_translation(const PreparedImage& ref, const PreparedImage& cur) const;
  // Accurate mode's translation, coarse to fine down to pyramid level finest_level (on the
  // fine image at the end when that is 0 and there is one); source px. start_level < 0: from
  // the coarse search at the top around guess; else from guess at that level, no search.
  Translation coarse_to_fine_translation(const PreparedImage& ref, const PreparedImage& cur,
                                         const Eigen::Vector2d& guess, int finest_level,
                                         int start_level = -1) const;
  // The one choice of algorithm for a similarity; start_from: a tracked start (coarse to fine
  // only), or null.
  Similarity register_similarity(const PreparedImage& ref, const PreparedImage& cur,
                                 const Eigen::Vector2d& guess, const Similarity* start_from) const;
  // Paper mode's similarity: least squares on the single-step grid field.
  Similarity single_step_similarity(const PreparedImage& ref, const PreparedImage& cur) const;
  // Accurate mode's similarity: fit_similarity from guess, or from start_from (checked) when
  // not null.
  Similarity coarse_to_fine_similarity(const PreparedImage& ref, const PreparedImage& cur,
                                       const Eigen::Vector2d& guess, const Similarity* start_from) const;
  // The coarse-to-fine similarity fit itself, down to stop_level, into model (tx, ty, a, b):
  // also the global part of accurate mode's flow_field.
  bool fit_similarity(const PreparedImage& ref, const PreparedImage& cur,
                      const Eigen::Vector2d& guess, double* model,
                      const Similarity* start_from = nullptr, int stop_level = 1) const;
  static Similarity similarity_from_model(bool ok, const double* model);
  void check_pair(const PreparedImage& ref, const PreparedImage& cur) const;
  I2AParams params_;
};

}  // namespace snaphover
