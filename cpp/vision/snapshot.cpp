#include "vision/snapshot.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/check.hpp"

namespace snaphover {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Level-k coordinate of a level-0 coordinate (2x2-block pyramid: level-k pixel i covers
// level-0 pixels 2^k i .. 2^k i + 2^k - 1).
double to_level(double x0, int k) {
  const double s = std::ldexp(1.0, k);
  return (x0 - 0.5 * (s - 1.0)) / s;
}

Similarity invalid_fit() {
  Similarity s;
  s.dx = s.dy = s.scale = s.rotation = kNaN;
  s.valid = false;
  return s;
}

}  // namespace

void LockParams::validate() const {
  if (!(min_correlation > -1.0 && min_correlation < 1.0))
    fail("lock.min_correlation must be in (-1, 1), got ", min_correlation);
  if (!(min_overlap > 0.0 && min_overlap <= 1.0))
    fail("lock.min_overlap must be in (0, 1], got ", min_overlap);
  if (level < 0 || level > 10) fail("lock.level must be in [0, 10], got ", level);
  if (wide_search_radius < 1) fail("lock.wide_search_radius must be >= 1, got ", wide_search_radius);
}

double registration_correlation(const PreparedImage& ref, const PreparedImage& cur,
                                const Similarity& fit, int level, double* overlap) {
  if (overlap) *overlap = 0.0;
  if (ref.empty() || cur.empty()) throw std::invalid_argument("registration_correlation: empty image");
  if (!(std::isfinite(fit.dx) && std::isfinite(fit.dy) && std::isfinite(fit.scale) &&
        std::isfinite(fit.rotation)))
    return kNaN;
  const int k = std::min({level, static_cast<int>(ref.levels.size()) - 1,
                          static_cast<int>(cur.levels.size()) - 1});
  const ImageF& r = ref.levels[k];
  const ImageF& c = cur.levels[k];
  // The fit maps reference image point x to c0 + t + (1 + s) R (x - c0), c0 the image centre;
  // in level-k pixels the centre is to_level(centre - prefilter offset) and t scales by 2^-k.
  const double cx = to_level(0.5 * ref.source_cols - ref.offset(), k);
  const double cy = to_level(0.5 * ref.source_rows - ref.offset(), k);
  const double tx = std::ldexp(fit.dx, -k), ty = std::ldexp(fit.dy, -k);
  const double a = (1.0 + fit.scale) * std::cos(fit.rotation) - 1.0;
  const double b = (1.0 + fit.scale) * std::sin(fit.rotation);
  // Sums of (u - 128), (v - 128) keep the variances free of cancellation; 4 independent
  // lanes let the compiler vectorise without reassociating (the same result everywhere).
  constexpr int kL = 4;
  double sr[kL] = {}, sc[kL] = {}, srr[kL] = {}, scc[kL] = {}, src[kL] = {};
  long n = 0;
  const double xmax = c.cols - 1, ymax = c.rows - 1;
  for (int y = 0; y < r.rows; ++y) {
    const double Y = y - cy;
    // xs = ax x + bx, ys = ay x + by over x = 0..cols-1; keep 0 <= xs < xmax, 0 <= ys < ymax.
    const double ax = 1.0 + a, bx = tx - a * cx - b * Y;
    const double ay = b, by = y + ty + a * Y - b * cx;
    double lo = 0.0, hi = r.cols - 1;
    auto clip = [&](double slope, double offset, double top) {
      if (slope == 0.0) {
        if (!(offset >= 0.0 && offset < top)) hi = -1.0;
        return;
      }
      double x0 = (0.0 - offset) / slope, x1 = (top - offset) / slope;
      if (slope < 0.0) std::swap(x0, x1);
      lo = std::max(lo, std::ceil(x0));
      hi = std::min(hi, std::ceil(x1) - 1.0);
    };
    clip(ax, bx, xmax);
    clip(ay, by, ymax);
    int x = static_cast<int>(lo);
    const int x_end = static_cast<int>(hi);
    // Guard the rounding at the interval ends.
    while (x <= x_end && !(ax * x + bx >= 0.0 && ay * x + by >= 0.0)) ++x;
    int x_last = x_end;
    while (x_last >= x && !(ax * x_last + bx < xmax && ay * x_last + by < ymax)) --x_last;
    if (x > x_last) continue;
    const float* rr = r.row(y);
    for (int j = 0; x <= x_last; ++x, ++j) {
      const double xs = ax * x + bx, ys = ay * x + by;
      const int xi = static_cast<int>(xs), yi = static_cast<int>(ys);
      const double fx = xs - xi, fy = ys - yi;
      const float* c0 = c.row(yi) + xi;
      const float* c1 = c0 + c.cols;
      const double v = (1 - fy) * ((1 - fx) * c0[0] + fx * c0[1]) + fy * ((1 - fx) * c1[0] + fx * c1[1]) - 128.0;
      const double u = rr[x] - 128.0;
      const int l = j & (kL - 1);
      sr[l] += u;
      sc[l] += v;
      srr[l] += u * u;
      scc[l] += v * v;
      src[l] += u * v;
      ++n;
    }
  }
  if (overlap) *overlap = static_cast<double>(n) / (static_cast<double>(r.rows) * r.cols);
  if (n < 16) return kNaN;
  double Sr = 0, Sc = 0, Srr = 0, Scc = 0, Src = 0;
  for (int l = 0; l < kL; ++l) {
    Sr += sr[l];
    Sc += sc[l];
    Srr += srr[l];
    Scc += scc[l];
    Src += src[l];
  }
  const double N = static_cast<double>(n);
  const double var_r = Srr - Sr * Sr / N, var_c = Scc - Sc * Sc / N;
  if (!(var_r > 0.0 && var_c > 0.0)) return kNaN;
  return (Src - Sr * Sc / N) / std::sqrt(var_r * var_c);
}

SnapshotTracker::SnapshotTracker(const I2AParams& i2a, const LockParams& lock, bool similarity)
    : i2a_(i2a), wide_(i2a), lock_(lock), similarity_(similarity) {
  lock_.validate();
  I2AParams wide = i2a;
  wide.search_radius = std::max(i2a.search_radius, lock.wide_search_radius);
  wide_ = I2A(wide);
  last_.fit = invalid_fit();
}

void SnapshotTracker::capture(const PreparedImage& image) {
  BusyGuard guard(busy_, "SnapshotTracker", "capture()");
  if (image.empty()) throw std::invalid_argument("SnapshotTracker::capture: empty image");
  reference_ = image;
  matches_ = 0;
  last_ = SnapshotMatch{};
  last_.fit = invalid_fit();
}

Similarity SnapshotTracker::register_pair(const I2A& i2a, const PreparedImage& cur,
                                          const Similarity* start, double scale_hint,
                                          double rotation_hint) const {
  const Eigen::Vector2d guess = start ? Eigen::Vector2d(start->dx, start->dy) : Eigen::Vector2d::Zero();
  if (similarity_) return start ? i2a.similarity(reference_, cur, *start) : i2a.similarity(reference_, cur, guess);
  const Translation t = i2a.translation(reference_, cur, guess);
  Similarity s;
  s.dx = t.dx;
  s.dy = t.dy;
  s.scale = scale_hint;  // what the check assumes; a translation fit has no scale of its own
  s.rotation = rotation_hint;
  s.valid = t.valid && std::isfinite(t.dx) && std::isfinite(t.dy);
  return s;
}

bool SnapshotTracker::trusted(const PreparedImage& cur, const Similarity& fit, double* correlation) const {
  *correlation = kNaN;
  if (!fit.valid) return false;
  double overlap = 0.0;
  *correlation = registration_correlation(reference_, cur, fit, lock_.level, &overlap);
  if (!lock_.enabled) return std::isfinite(fit.dx) && std::isfinite(fit.dy);
  return *correlation >= lock_.min_correlation && overlap >= lock_.min_overlap;
}

SnapshotMatch SnapshotTracker::match(const PreparedImage& cur, double scale_hint, double rotation_hint,
                                     const Eigen::Vector2d& motion) {
  BusyGuard guard(busy_, "SnapshotTracker", "match()");
  if (reference_.empty()) throw std::logic_error("SnapshotTracker::match before capture()");
  require_finite(scale_hint, "scale_hint");
  if (scale_hint <= -1.0) fail("scale_hint must be above -1, got ", scale_hint);
  require_finite(rotation_hint, "rotation_hint");
  SnapshotMatch out;
  const bool warm = last_.valid();
  const bool was_lost = matches_ > 0 && !warm;
  // 1. Warm start from the last trusted match (tracking), moved by the motion since it when
  // that is known; a cold start after a loss.
  Similarity start = last_.fit;
  if (motion.allFinite()) {
    start.dx += motion.x();
    start.dy += motion.y();
  }
  out.fit = register_pair(i2a_, cur, warm ? &start : nullptr, scale_hint, rotation_hint);
  if (trusted(cur, out.fit, &out.correlation)) {
    out.state = was_lost ? LockState::Reacquired : LockState::Tracking;
  } else {
    out.state = LockState::Lost;
    // 2. From zero with the normal coarse search (unless that was step 1), 3. the wide search.
    const I2A* attempts[2] = {warm ? &i2a_ : nullptr, &wide_};
    for (const I2A* i2a : attempts) {
      if (i2a == nullptr) continue;
      Similarity fit = register_pair(*i2a, cur, nullptr, scale_hint, rotation_hint);
      double correlation = kNaN;
      if (trusted(cur, fit, &correlation)) {
        out.fit = fit;
        out.correlation = correlation;
        out.state = LockState::Reacquired;
        break;
      }
    }
    if (out.state == LockState::Lost) out.fit = invalid_fit();
  }
  last_ = out;
  ++matches_;  // counted only once the match is done (a call that throws leaves the state)
  return out;
}

}  // namespace snaphover
