// Registration against a stored snapshot that knows when it is lost.
//
// Tracking warm-starts each frame from the last trusted match, which is fast and follows large
// scale changes, but a frame far from that start (dropped frames, a hard gust) can land in a
// wrong minimum and return a confident wrong answer. Every match is therefore checked from the
// registration itself: the normalised cross-correlation (NCC) of the registered overlap, at a
// coarse pyramid level of the prefiltered images, with the current image warped by the
// estimate. A correct registration of the same ground correlates near 1 (the prefilter makes
// the images smooth); a wrong one correlates like two unrelated patches of texture. A suspect
// match is re-registered from zero (the coarse-to-fine search), then with a wider coarse
// search; if none of them passes the check the match is NaN and the tracker is lost (the next
// frame starts from zero again).
#pragma once

#include <limits>

#include <Eigen/Core>

#include "common/busy.hpp"
#include "vision/i2a.hpp"

namespace snaphover {

struct LockParams {
  bool enabled = true;
  // A match is trusted when the NCC of its registered overlap at pyramid `level` reaches
  // min_correlation and the overlap covers at least min_overlap of that level's image.
  double min_correlation = 0.8;
  double min_overlap = 0.2;
  int level = 3;
  // Coarse search radius (px of the coarsest level) of the last, wide re-acquisition.
  int wide_search_radius = 12;
  void validate() const;  // throws std::invalid_argument naming the field
};

// NCC of ref and cur over their overlap at pyramid `level` when cur is mapped by `fit` (the
// similarity convention of I2A::similarity; a translation is a fit with zero scale and
// rotation). overlap (optional): the overlap as a fraction of the level's image. NaN if the
// overlap is empty or textureless, or the fit is not finite.
double registration_correlation(const PreparedImage& ref, const PreparedImage& cur,
                                const Similarity& fit, int level, double* overlap = nullptr);

enum class LockState {
  Tracking = 0,    // the warm-started match passed the check
  Reacquired = 1,  // it did not; a registration from zero (or the wide search) did
  Lost = 2,        // nothing passed: NaN
};

struct SnapshotMatch {
  Similarity fit;  // dx, dy (px), and scale, rotation when tracking a similarity; NaN when lost
  double correlation = std::numeric_limits<double>::quiet_NaN();
  LockState state = LockState::Lost;
  bool valid() const { return state != LockState::Lost; }
};

class SnapshotTracker {
 public:
  // similarity: register a global similarity (translation, scale, rotation) instead of a
  // translation. The I2A settings must be accurate mode for the warm start and the check to
  // mean anything; paper mode is accepted and is checked the same way.
  SnapshotTracker(const I2AParams& i2a, const LockParams& lock, bool similarity);

  // Thread rule (common/busy.hpp): one call at a time. match() (called without the GIL) and
  // capture() mark the tracker busy; either, or captured() / reference() / last(), from another
  // thread meanwhile throws std::runtime_error ("SnapshotTracker is busy: ...").
  bool running() const { return busy_.busy(); }

  void capture(const PreparedImage& image);  // the new snapshot; forgets the last match
  bool captured() const {
    busy_.check("SnapshotTracker", "captured");
    return !reference_.empty();
  }
  const PreparedImage& reference() const {
    busy_.check("SnapshotTracker", "reference");
    return reference_;
  }
  // Registers cur against the snapshot, warm-started from the last trusted match (a cold
  // start after capture() or a loss). Throws std::logic_error before the first capture().
  // scale_hint, rotation_hint (translation mode): the image scale change and rotation (rad)
  // the check assumes (e.g. the last frame's scale change, measured otherwise, and minus the
  // heading change since the snapshot), so that a height or heading change does not fail a
  // correct match. motion (optional, px): the content displacement from the frame of the last
  // match to cur, e.g. the frame-to-frame flow; the warm start is the last match moved by it,
  // which starts the fit closer (NaN: unknown, the last match as it is). It only moves the
  // start: the check and the re-registration from zero are the same either way.
  SnapshotMatch match(const PreparedImage& cur, double scale_hint = 0.0, double rotation_hint = 0.0,
                      const Eigen::Vector2d& motion = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN()));
  const SnapshotMatch& last() const {
    busy_.check("SnapshotTracker", "last");
    return last_;
  }
  const LockParams& lock() const { return lock_; }

 private:
  Similarity register_pair(const I2A& i2a, const PreparedImage& cur, const Similarity* start,
                           double scale_hint, double rotation_hint) const;
  bool trusted(const PreparedImage& cur, const Similarity& fit, double* correlation) const;

  I2A i2a_;
  I2A wide_;  // the same settings with the wide coarse search
  LockParams lock_;
  bool similarity_;
  PreparedImage reference_;
  SnapshotMatch last_;
  long matches_ = 0;  // since the last capture()
  BusyFlag busy_;
};

}  // namespace snaphover
