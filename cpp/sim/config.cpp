#include "sim/config.hpp"

#include <cmath>
#include <utility>

#include "common/check.hpp"
#include "render/backend.hpp"
#include "render/renderer.hpp"

namespace snaphover {

void validate_wind_series(const WindSeries& series) {
  if (!series.allFinite()) fail("wind_series must be finite");
}

void ClosedLoopConfig::set_wind_series(WindSeries series) {
  validate_wind_series(series);
  wind_series = std::move(series);
}

DrydenParams ClosedLoopConfig::wind_params() const {
  DrydenParams w = wind;
  if (w.height <= 0.0) w.height = initial_height;
  if (w.span <= 0.0) w.span = 2.0 * helicopter.rotor_radius;
  return w;
}

int ClosedLoopConfig::steps_per_frame() const { return static_cast<int>(std::lround(1.0 / (dt * frame_rate))); }

int ClosedLoopConfig::total_frames() const { return static_cast<int>(std::lround(duration * frame_rate)); }

int ClosedLoopConfig::resolved_flow_field_level() const {
  if (!flow.coarse_to_fine()) return 0;
  if (flow_field_level != kAutoFlowFieldLevel) return flow_field_level;
  // The coarsest level that keeps the image at least kAutoFieldMinSide px a side and the
  // prefilter at least kAutoFieldMinBoxcar px of the level (its content smooth enough for the
  // bilinear warp), and that fits the level's patch.
  const int side0 = std::min(camera_width, camera_height) - flow.prefilter + 1;
  int level = 0;
  for (int k = 1; k <= flow.levels; ++k) {
    const int side = side0 >> k;
    const int patch = std::max(1, flow.patch >> k), shift = std::max(1, flow.refine_shift >> k);
    if (side < kAutoFieldMinSide || (flow.prefilter >> k) < kAutoFieldMinBoxcar || side < patch + 2 * shift) break;
    level = k;
  }
  return level;
}

void ClosedLoopConfig::validate_timing() const {
  require_positive(duration, "duration");
  require_positive(dt, "dt");
  require_positive(frame_rate, "frame_rate");
  // Counts are ints: keep them far from wrapping (and the telemetry within memory).
  if (!(duration <= kMaxDuration))
    fail("duration must be at most ", kMaxDuration, " s (a day of simulated time), got ", duration);
  if (!(frame_rate <= 1000.0)) fail("frame_rate must be at most 1000 frames/s, got ", frame_rate);
  if (!(1.0 / (dt * frame_rate) <= 1e6)) fail("1 / (dt * frame_rate) must be at most 1e6 steps a frame, got ", 1.0 / (dt * frame_rate));
  const double ratio = 1.0 / (dt * frame_rate);
  if (std::abs(ratio - std::round(ratio)) > 1e-6 || std::round(ratio) < 1.0)
    fail("1 / (dt * frame_rate) must be a whole number of dynamics steps per frame, got ", ratio);
  if (total_frames() < 1) fail("duration must cover at least one camera frame, got ", duration);
}

void ClosedLoopConfig::validate() const {
  validate_timing();
  helicopter.validate();
  require_positive(initial_height, "initial_height");
  require_finite(initial_yaw, "initial_yaw");
  require_finite3(initial_velocity_ned, "initial_velocity_ned");
  if (!initial_position_ne.allFinite()) fail("initial_position_ne must be finite");
  if (wind_enabled) wind_params().validate();
  require_finite3(wind.mean_wind_ned, "wind.mean_wind_ned");
  if (wind_series.rows() > 1 &&
      wind_series.rows() < static_cast<Eigen::Index>(total_frames()) * steps_per_frame())
    fail("wind_series must have 0, 1 or at least total_frames * steps_per_frame = ",
         static_cast<long>(total_frames()) * steps_per_frame(), " rows, got ", wind_series.rows());
  validate_wind_series(wind_series);
  if (vibration_enabled) vibration.validate();
  imu.validate();
  if (record_frames < 0) fail("record_frames must be >= 0 (every n-th frame; 0: none), got ", record_frames);
  if (record_dynamics_every < 1)
    fail("record_dynamics_every must be >= 1 (a dynamics row every k-th step), got ", record_dynamics_every);
  if (max_telemetry_bytes < kAutoTelemetryLimit)
    fail("max_telemetry_bytes must be a number of bytes, 0 (no limit) or ", kAutoTelemetryLimit,
         " (half the available memory), got ", max_telemetry_bytes);
  if (camera_enabled) {
    if (camera_width < 16 || camera_height < 16)
      fail("camera size must be at least 16 x 16, got ", camera_width, " x ", camera_height);
    Camera::validate_fov(camera_fov, "camera_fov");
    if (render.backend.empty()) {
      resolve_gl_backend("");  // an unknown $SNAPHOVER_GL is refused by name
    } else {
      try {
        resolve_gl_backend(render.backend);
      } catch (const std::invalid_argument& e) {
        fail("render.", e.what());  // "render.backend must be one of ..."
      }
    }
    if (render.threads < 1 || render.threads > Renderer::kMaxThreads)
      fail("render.threads must be in [1, ", Renderer::kMaxThreads, "], got ", render.threads);
    texture.validate();
    require_positive(metres_per_texel, "metres_per_texel");
    flow.validate();
    snapshot.validate();
    const int field_levels = flow.coarse_to_fine() ? flow.levels : 0;
    if (flow_field_level != kAutoFlowFieldLevel && (flow_field_level < 0 || flow_field_level > field_levels))
      fail("flow_field_level must be in [0, ", field_levels, "] (", flow.coarse_to_fine() ? "flow.levels" : "0 for a paper-mode flow",
           ") or ", kAutoFlowFieldLevel, " (auto), got ", flow_field_level);
    if (flow_field_level > 0) {
      const int side = (std::min(camera_width, camera_height) - flow.prefilter + 1) >> flow_field_level;
      const int patch = std::max(1, flow.patch >> flow_field_level);
      const int shift = std::max(1, flow.refine_shift >> flow_field_level);
      if (side < patch + 2 * shift)
        fail("flow_field_level ", flow_field_level, ": the level's ", side, " px image is smaller than its patch (",
             patch, " px) and shifts need");
    }
    snapshot_lock.validate();
    const int smallest = std::min(camera_width, camera_height);
    if (smallest < flow.min_image_size())
      fail("camera images of ", smallest, " px are smaller than the flow settings need (", flow.min_image_size(), ")");
    if (smallest < snapshot.min_image_size())
      fail("camera images of ", smallest, " px are smaller than the snapshot settings need (",
           snapshot.min_image_size(), ")");
  } else {
    if (horizontal_source == HorizontalSource::Vision)
      fail("horizontal_source = vision needs camera_enabled = true");
    if (is_vision_height(height_source)) fail("a vision height_source needs camera_enabled = true");
  }
  require_positive(assumed_height, "assumed_height");
  height_filter.validate();
  velocity_filter.validate();
  require_non_negative(velocity_feedback_time, "velocity_feedback_time");
  if (snapshot_trigger == SnapshotTrigger::Time || snapshot_trigger == SnapshotTrigger::SpeedBelow)
    require_non_negative(snapshot_time, "snapshot_time");
  require_positive(snapshot_threshold, "snapshot_threshold");
  require_non_negative(snapshot_delay, "snapshot_delay");
  require_non_negative(resnapshot_px, "resnapshot_px");
  require_non_negative(resnapshot_scale, "resnapshot_scale");
  if (resnapshot_scale >= 1.0) fail("resnapshot_scale must be below 1 (a fraction of the height), got ", resnapshot_scale);
  for (std::size_t i = 0; i < events.size(); ++i) {
    if (!std::isfinite(events[i].time) || events[i].time < 0.0)
      fail("events[", i, "].time must be finite and non-negative, got ", events[i].time);
    require_finite(events[i].value, "event value");
    if (events[i].kind == EventKind::HeightTarget && !(events[i].value > 0.0))
      fail("events[", i, "]: a height reference must be positive, got ", events[i].value);
    if (events[i].kind == EventKind::CameraDropout && !(events[i].value >= 0.0))
      fail("events[", i, "]: a camera dropout lasts a non-negative time (s), got ", events[i].value);
  }
  require_positive(height_target, "height_target");
  require_non_negative(climb_rate, "climb_rate");
  controller.validate();
  if (!(std::isfinite(max_vision_gap) && max_vision_gap > 0.0))
    fail("max_vision_gap must be positive and finite (s), got ", max_vision_gap,
         " (to fly on after a vision loss, set vision_lost_action = continue)");
  if (vision_lost_action != VisionLostAction::Stop && vision_lost_action != VisionLostAction::Continue)
    fail("vision_lost_action must be stop or continue, got ", static_cast<int>(vision_lost_action));
  require_non_negative(min_height, "min_height");
  if (!(initial_height > min_height))
    fail("initial_height (", initial_height, ") must be above min_height (", min_height, ")");
  if (!(max_attitude > 0.0 && max_attitude < 1.5)) fail("max_attitude must be in (0, 1.5) rad, got ", max_attitude);
  require_positive(max_distance, "max_distance");
}

}  // namespace snaphover
