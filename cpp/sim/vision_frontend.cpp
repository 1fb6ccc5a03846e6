#include "sim/vision_frontend.hpp"

#include <chrono>
#include <cmath>

#include "vision/geometry.hpp"
#include "vision/loom.hpp"

namespace snaphover {

namespace {
// The frame-to-frame translation's warm start (measure()): the level it starts at, and how far
// from its start a result is still taken (px; else it is registered again from zero).
constexpr int kWarmFlowLevel = 2;
constexpr double kWarmFlowReach = 4.0;

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }
}  // namespace

VisionFrontEnd::VisionFrontEnd(const ClosedLoopConfig& config, double focal_px)
    : config_(config),
      focal_px_(focal_px),
      need_loom_(is_vision_height(config.height_source)),
      flow_field_level_(config.resolved_flow_field_level()),
      flow_i2a_(config.flow),
      snapshot_i2a_(config.snapshot),
      tracker_(config.snapshot, config.snapshot_lock, config.use_similarity) {
  // A paper-mode flow reads only level 0, so with the same prefilter it also measures the
  // accurate snapshot's prepared image (one prefilter per frame, no copy).
  share_ = config.flow.prefilter == config.snapshot.prefilter &&
           (!config.flow.coarse_to_fine() || (config.snapshot.coarse_to_fine() && config.flow.levels == config.snapshot.levels));
}

void VisionFrontEnd::prepare(const std::vector<std::uint8_t>& image) {
  const Clock::time_point t0 = Clock::now();
  current_ = snapshot_i2a_.prepare(image.data(), config_.camera_height, config_.camera_width);
  if (!share_) current_flow_ = flow_i2a_.prepare(image.data(), config_.camera_height, config_.camera_width);
  timing_.prepare += seconds_since(t0);
}

void VisionFrontEnd::capture_snapshot(const Eigen::Vector3d& euler) {
  const Clock::time_point t0 = Clock::now();
  tracker_.capture(current_);
  timing_.snapshot += seconds_since(t0);
  last_scale_change_ = 0.0;
  snapshot_euler_ = euler;
  ++snapshot_count_;
}

VisionMeasurement VisionFrontEnd::measure(const Eigen::Vector3d& euler) {
  VisionMeasurement m;
  delivered_ = true;
  const double f = focal_px_;
  if (last_flow_px_.allFinite()) flow_guess_ = last_flow_px_;

  // Frame-to-frame flow (and loom where a vision height needs it).
  Eigen::Vector2d motion = Eigen::Vector2d::Constant(kMissing);  // as measured, before derotation
  Clock::time_point t0 = Clock::now();
  if (has_previous_) {
    const PreparedImage& prev = share_ ? previous_ : previous_flow_;
    const PreparedImage& cur = share_ ? current_ : current_flow_;
    if (need_loom_ && config_.flow_similarity) {
      const Similarity sim = flow_i2a_.similarity(prev, cur, flow_guess_);
      if (sim.valid) {
        m.flow_px << sim.dx, sim.dy;
        m.loom_frame = -sim.scale;
      }
    } else if (need_loom_) {
      const FlowField field = flow_i2a_.flow_field(prev, cur, false, Eigen::Vector2d::Zero(), flow_field_level_);
      m.flow_px = mean_flow(field);
      m.loom_frame = loom(field);
    } else {
      // Warm from the last frame's flow: registered from it at pyramid level 2, without the
      // coarse search and the two levels above (~15 % of the flow's cost). The content's
      // motion changes little from frame to frame (below 1 px after the first frames of the
      // 2D runs, 3.5 px at most), well inside level 2's capture range (24 px). From zero,
      // with the coarse search at the top of the pyramid: when there is no last flow (the
      // first pair, after a dropout), or the warm start fails or lands more than
      // kWarmFlowReach px from its start (a jolt it may not have captured).
      Translation tr;
      if (last_motion_.allFinite()) {
        tr = flow_i2a_.translation_from(prev, cur, last_motion_, kWarmFlowLevel);
        if (tr.valid && std::hypot(tr.dx - last_motion_.x(), tr.dy - last_motion_.y()) > kWarmFlowReach)
          tr.valid = false;
      }
      if (!tr.valid) tr = flow_i2a_.translation(prev, cur, Eigen::Vector2d::Zero());
      if (tr.valid) m.flow_px << tr.dx, tr.dy;
    }
    m.flow_valid = m.flow_px.allFinite();
    motion = m.flow_px;
    if (m.flow_valid && config_.derotate) m.flow_px -= attitude_shift_px(euler, previous_euler_, f);
  }
  last_flow_px_ = m.flow_px;
  last_motion_ = motion;
  timing_.flow += seconds_since(t0);

  // Displacement (and scale change) against the snapshot.
  t0 = Clock::now();
  if (has_snapshot()) {
    // Tracked from the last trusted match (a similarity also from its scale and rotation, so
    // that height swings far beyond the cold-start capture range are followed), checked by
    // the correlation of the registered overlap, re-acquired from zero when the check fails.
    // (Translation mode: the check assumes the last frame's scale change and the image
    // rotation of the heading change since the snapshot, -dpsi.) The flow since the last frame
    // moves the warm start: a flow is measured only when the last frame was delivered, and
    // then it was matched too (or the snapshot is new, and the match starts from zero anyway).
    const SnapshotMatch match =
        tracker_.match(current_, last_scale_change_, -(euler[2] - snapshot_euler_[2]), motion);
    m.snapshot_correlation = match.correlation;
    m.snapshot_lock = match.state;
    if (match.valid()) {
      m.snapshot_px << match.fit.dx, match.fit.dy;
      if (config_.use_similarity) {
        m.scale_change = match.fit.scale;
      } else if (need_loom_) {
        const FlowField field = snapshot_i2a_.flow_field(tracker_.reference(), current_);
        m.scale_change = scale_change(field);
      }
    }
    m.snapshot_valid = m.snapshot_px.allFinite();
    if (m.snapshot_valid && config_.derotate) m.snapshot_px -= attitude_shift_px(euler, snapshot_euler_, f);
    if (std::isfinite(m.scale_change) && m.scale_change > -0.5) last_scale_change_ = m.scale_change;
  }
  timing_.snapshot += seconds_since(t0);
  return m;
}

VisionMeasurement VisionFrontEnd::dropped() {
  VisionMeasurement m;
  m.frame_dropped = true;
  delivered_ = false;
  has_previous_ = false;
  last_flow_px_ = m.flow_px;
  last_motion_ = m.flow_px;
  return m;
}

void VisionFrontEnd::end_frame(const Eigen::Vector3d& euler) {
  if (!delivered_) return;
  if (share_) {
    std::swap(previous_, current_);
  } else {
    std::swap(previous_flow_, current_flow_);
  }
  has_previous_ = true;
  previous_euler_ = euler;
}

}  // namespace snaphover
