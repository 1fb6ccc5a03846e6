// Everything one closed-loop run needs (sim/closed_loop.hpp runs it): timing, vehicle and
// initial condition, disturbances and sensors, camera and ground, vision, estimation, events,
// references, control and divergence limits. Plain data with one validate(); the defaults
// here are the C++ defaults (the scenarios' settings are in python/snaphover/scenarios.py).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "common/constants.hpp"
#include "control/cascaded.hpp"
#include "control/estimators.hpp"
#include "env/dryden.hpp"
#include "env/vibration.hpp"
#include "model/helicopter.hpp"
#include "render/camera.hpp"
#include "render/ground.hpp"
#include "sim/imu.hpp"
#include "vision/i2a.hpp"
#include "vision/snapshot.hpp"

namespace snaphover {

// Where the outer loop's horizontal position and velocity come from. External: the user's
// estimator (ClosedLoop::set_estimate; the initial condition until the first one).
enum class HorizontalSource { Truth, Vision, External };
// Where the height loop's height and climb rate come from: the height sensor (truth, 2D),
// the 3D snapshot filter (eq 11-15), loom integration then the 3D filter (take-off), or the
// user's estimator (External, as above).
enum class HeightSource { Truth, Snapshot, Bootstrap, External };
// The built-in vision height filter runs (Snapshot, Bootstrap).
inline bool is_vision_height(HeightSource s) { return s == HeightSource::Snapshot || s == HeightSource::Bootstrap; }
// The height that converts angles to metres: fixed (assumed_height, or Z0 once a vision
// snapshot sets it) or the current height estimate.
enum class ScaleMode { Fixed, Estimate };
// What follows a lost snapshot (the registration failed its lock check and no re-acquisition
// passed it; vision/snapshot.hpp).
enum class SnapshotLostAction {
  HoldVelocity,  // position feedback pauses (damping on the IMU-aided flow velocity holds the
                 // vehicle); every frame re-acquires against the same snapshot, from zero
  Resnapshot,    // this frame becomes the snapshot; its offset is the last trusted position
                 // estimate carried on by the velocity estimate since
};
// What follows a vision loss (a vision-fed horizontal loop with no valid flow or snapshot
// measurement for longer than max_vision_gap).
enum class VisionLostAction {
  Stop,      // the run ends: "vision lost at t = ...: <cause>; ..."
  Continue,  // the run flies on (the estimators on the IMU); at its end the status says
             // "ok; vision lost at t = ... s (<cause>) ..." and summary() has vision_lost_time
};
enum class SnapshotTrigger {
  Never,            // only events or take_snapshot()
  Time,             // first frame with t >= snapshot_time
  SpeedBelow,       // first frame with |flow velocity| < snapshot_threshold (after snapshot_time)
  TakeoffComplete,  // height reference at its target for snapshot_delay seconds
};
enum class EventKind {
  TakeSnapshot,       // value ignored
  PositionFeedback,   // value != 0: on
  VelocityFeedback,   // value != 0: on
  HorizontalSource,   // 0: truth, 1: vision
  HeightTarget,       // new target height (m); the height reference moves to it at climb_rate
  YawReference,       // rad
  CameraDropout,      // value: seconds of dropped camera frames from the event time (no vision;
                      // the estimators predict on the IMU; the frame after sees the jump)
};
struct Event {
  double time = 0.0;  // s: fires at the first frame with t_k >= time
  EventKind kind = EventKind::TakeSnapshot;
  double value = 0.0;
};

// A wind series, NED m/s, one row per dynamics step (or one row: constant).
using WindSeries = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

// How the camera's images are rendered (render/backend.hpp).
struct RenderSettings {
  // "auto", "cpu", "osmesa", "egl" or "egl-gpu"; "" (default): $SNAPHOVER_GL, else auto (a
  // hardware EGL device where there is one, else cpu). Each backend is deterministic; they
  // agree within a gray level or two (render/renderer.hpp).
  std::string backend;
  // The cpu backend's threads per frame, 1 to Renderer::kMaxThreads (any count gives the same
  // image). One by default: the loop renders on a worker beside the vision on its own thread.
  int threads = 1;
};
// Throws unless every value of the series is finite (the row count is checked against the run
// by ClosedLoopConfig::validate).
void validate_wind_series(const WindSeries& series);

struct ClosedLoopConfig {
  static constexpr double kMaxDuration = 86400.0;  // s: the longest run validate() accepts

  // Timing.
  double duration = 10.0;    // s
  double dt = kDefaultDynamicsStep;  // dynamics step, s
  double frame_rate = 50.0;  // camera frames per second; 1 / (dt frame_rate) must be whole

  // Vehicle and initial condition: hover trim at initial_height and initial_yaw, then the
  // NED ground velocity replaced by initial_velocity_ned.
  HelicopterParams helicopter;
  double initial_height = kHoverHeight;  // m
  double initial_yaw = 0.0;     // rad
  Eigen::Vector3d initial_velocity_ned = Eigen::Vector3d::Zero();
  Eigen::Vector2d initial_position_ne = Eigen::Vector2d::Zero();

  // Disturbances and sensors.
  bool wind_enabled = true;
  DrydenParams wind;            // height <= 0: initial_height; span <= 0: the rotor diameter 2R
  // A given wind series (NED, m/s), added to the mean wind and the Dryden gusts: no rows
  // (none), one row (constant), or at least one row per dynamics step of the run
  // (total_frames() * steps_per_frame(); row i acts over step i).
  WindSeries wind_series;
  // Sets wind_series after validate_wind_series: a series that is not finite throws and leaves
  // the config as it was (the row count is checked by validate(), against the run).
  void set_wind_series(WindSeries series);
  bool vibration_enabled = true;
  VibrationParams vibration;    // frequency 0: the trimmed rotor speed
  ImuParams imu;

  // Camera and ground (render/). camera_enabled = false: no rendering and no vision (truth
  // feedback only); the vision telemetry stays NaN.
  bool camera_enabled = true;
  int camera_width = Camera::kDefaultWidth;
  int camera_height = Camera::kDefaultHeight;
  double camera_fov = Camera::kDefaultFov;  // horizontal, rad (as Camera's fov)
  Texture texture;                         // empty: a texture must be given when the camera is on
  double metres_per_texel = Ground::kDefaultMetresPerTexel;
  RenderSettings render;

  // Vision (vision/).
  I2AParams flow = I2AParams::paper();      // frame-to-frame optic flow and loom
  I2AParams snapshot = I2AParams::paper();  // displacement and scale change against the snapshot
  bool derotate = false;  // subtract the IMU attitude change from flow and snapshot (not in the paper)
  // Register the snapshot with one global similarity fit (I2A::similarity, tracked: translation
  // of the image centre, scale change, rotation) instead of a translation alone (plus a flow
  // field for the scale change where a vision height needs it). A translation-only fit is
  // pulled off the image centre's displacement by the scale change and the rotation since the
  // snapshot (several px at 10-25 % scale).
  bool use_similarity = false;
  // Where loom is needed, measure it (and the frame-to-frame flow) with one similarity fit per
  // frame pair instead of a flow field (~0.4 of a full-resolution field). Its loom is good
  // enough (4e-4 per frame rms, the field's 3e-4), but its centre translation moves with an
  // attitude change by f dtheta (1 + <x^2>/f^2) weighted over the whole overlap, 11 % beyond
  // the f dtheta that derotation removes (a field's mean, over its patch centres: 5 %): the
  // velocity error doubles, the pitch swings grow by a third, and the snapshot scale (whose
  // error grows with the tilt since the snapshot) loses the 3D height acceptance (seed 3:
  // 2.9 cm rms). See flow_field_level for the cheap measurement the scenarios use.
  bool flow_similarity = false;
  // Where loom is needed (and flow_similarity is off): the pyramid level of the flow I2A at
  // which the frame-to-frame flow field, whose mean flow and loom the loop measures, is
  // computed (I2A::flow_field's level; 0 = full resolution; an accurate flow I2A may use up
  // to flow.levels), or kAutoFlowFieldLevel (-1, the scenarios): the coarsest level whose
  // image keeps at least kAutoFieldMinSide px a side and on which the prefilter still spans at
  // least kAutoFieldMinBoxcar px (resolved_flow_field_level(); 400 px camera: level 2, ~1/12
  // of the full field's cost with its acceptance; 200 px: 1; 800 px: 2). Smaller, or less
  // smoothed, the level's loom picks up a bias (200 px at level 2: 1e-4 a frame, 4 mm/s).
  int flow_field_level = 0;
  static constexpr int kAutoFlowFieldLevel = -1;
  static constexpr int kAutoFieldMinSide = 80;
  static constexpr int kAutoFieldMinBoxcar = 8;
  // flow_field_level with auto resolved for this camera and flow I2A (0 for a paper-mode flow).
  int resolved_flow_field_level() const;

  // Estimation.
  HorizontalSource horizontal_source = HorizontalSource::Vision;
  HeightSource height_source = HeightSource::Truth;
  ScaleMode scale_mode = ScaleMode::Fixed;
  double assumed_height = kHoverHeight;  // m: the fixed scale (2D) and Z0 of the 3D snapshot
  HeightFilterParams height_filter;
  // IMU-aided flow velocity for the outer loop (control/estimators.hpp; gain 0: the raw flow
  // velocity, as in the paper).
  VelocityFilterParams velocity_filter;

  // Events.
  double velocity_feedback_time = 0.0;  // s: optic-flow damping on from this time
  SnapshotTrigger snapshot_trigger = SnapshotTrigger::Time;
  double snapshot_time = 3.0;           // s (Time; earliest time for SpeedBelow)
  double snapshot_threshold = 0.1;      // m/s (SpeedBelow)
  double snapshot_delay = 0.5;          // s (TakeoffComplete)
  bool position_feedback_after_snapshot = true;
  // Re-take the snapshot when its displacement exceeds this many pixels (0: never; beyond
  // the paper): the position estimate continues from the accumulated offset, and with a
  // vision height the current height estimate becomes the new Z0.
  double resnapshot_px = 0.0;
  // Likewise when the image scale change against the snapshot exceeds this in magnitude
  // (0: never): the height has moved by about that fraction since the snapshot, and the
  // scale registration of a larger change is no longer reliable (3D: it loses lock near 12 %).
  double resnapshot_scale = 0.0;
  // Lock check of every snapshot registration and what follows a loss.
  LockParams snapshot_lock;
  SnapshotLostAction snapshot_lost_action = SnapshotLostAction::HoldVelocity;
  std::vector<Event> events;

  // References: the height reference starts at initial_height and moves to height_target at
  // climb_rate (m/s; 0: jumps). Position reference: the snapshot point (vision) or the
  // NED origin (truth; initial_position_ne offsets the start from it).
  double height_target = kHoverHeight;  // m
  double climb_rate = 0.0;

  // Control: the controller's trim is set from the model's hover trim unless told otherwise
  // (ControllerTrim::from_model: attitude, cyclic, rotor speed, tail thrust and the yaw
  // feedforward that fits the vehicle's drivetrain).
  ControllerConfig controller;
  bool controller_trim_from_model = true;

  // Divergence: the run stops with a readable status.
  // A vision-fed horizontal loop with neither a valid flow nor a valid snapshot measurement
  // for longer than this (s, > 0) has lost vision: the run stops ("vision lost at t = ...")
  // or, with vision_lost_action = Continue, flies on and reports the loss in its final status
  // (telemetry vision_gap: s since the last valid measurement).
  double max_vision_gap = 0.5;
  VisionLostAction vision_lost_action = VisionLostAction::Stop;
  double min_height = 0.02;     // m: ground contact below this
  double max_attitude = 1.0;    // rad: |roll| or |pitch| beyond this
  double max_distance = 20.0;   // m from the start, horizontally (fly-away)

  // Performance and output.
  bool overlap_render = true;
  // The dynamics-rate telemetry (dyn_*): a row every record_dynamics_every-th dynamics step
  // (steps 0, k, 2k, ... of the run; 1: every step). What is recorded changes nothing else.
  bool record_dynamics = true;
  int record_dynamics_every = 1;
  // The helicopter's full recorded state (Helicopter::record, kNumRecorded doubles a row):
  // the initial state, then one row after every dynamics step.
  bool record_states = false;
  // Keep the camera image of every n-th frame (frames 0, n, 2n, ...) for videos and
  // inspection: 0 (default) keeps none. Each costs width * height bytes.
  int record_frames = 0;
  // The most the recorded telemetry (the tables above and state_history; sim/telemetry_budget.hpp
  // estimates it from these settings) may take, in bytes: a ClosedLoop whose run would record
  // more is refused when it is built, before the first frame (TelemetryTooLarge). 0: no limit;
  // kAutoTelemetryLimit (-1, default): half the memory available when the loop is built.
  static constexpr std::int64_t kAutoTelemetryLimit = -1;
  std::int64_t max_telemetry_bytes = kAutoTelemetryLimit;

  void validate() const;
  // The part of validate() that total_frames() and steps_per_frame() need (duration, dt,
  // frame_rate: counts far from wrapping, a whole number of steps a frame).
  void validate_timing() const;
  // This configuration, validated (throws as validate()): the stages take their configuration
  // through it, so that a stage built on its own refuses what the closed loop would.
  const ClosedLoopConfig& validated() const {
    validate();
    return *this;
  }
  // The wind settings the run uses: wind with height <= 0 set to initial_height and span <= 0
  // to the vehicle's rotor diameter 2R.
  DrydenParams wind_params() const;
  int steps_per_frame() const;
  int total_frames() const;
};

// Wall-clock time split of a run (s).
struct ClosedLoopTiming {
  double render = 0.0;    // rendering (on the worker thread when overlapped)
  double vision = 0.0;    // prepare + flow + snapshot (the vision front end)
  double vision_prepare = 0.0;   // of which: prefilter and pyramid
  double vision_flow = 0.0;      //   frame-to-frame flow (and loom)
  double vision_snapshot = 0.0;  //   registration against the snapshot, lock check, re-take
  double dynamics = 0.0;  // dynamics steps incl. IMU, inner loop, wind
  double other = 0.0;     // estimators, outer loop, telemetry
  double estimation = 0.0;  // of the vision step's time: the camera-rate estimators and re-take
  double telemetry = 0.0;   // of `other`: the camera-rate record
  double wall = 0.0;      // total inside run()
  double render_wait = 0.0;  // time the loop waited for the overlapped render
  double predict = 0.0;      // worker: advancing the helicopter copies (overlap)
  long frames = 0;
  long serial_renders = 0;   // frames rendered on the loop's thread (the first, fallbacks)

  // f(name, member) for every field, in order: the one list of them.
  template <typename F>
  static void for_each_field(F&& f) {
    f("render", &ClosedLoopTiming::render);
    f("vision", &ClosedLoopTiming::vision);
    f("vision_prepare", &ClosedLoopTiming::vision_prepare);
    f("vision_flow", &ClosedLoopTiming::vision_flow);
    f("vision_snapshot", &ClosedLoopTiming::vision_snapshot);
    f("dynamics", &ClosedLoopTiming::dynamics);
    f("other", &ClosedLoopTiming::other);
    f("estimation", &ClosedLoopTiming::estimation);
    f("telemetry", &ClosedLoopTiming::telemetry);
    f("wall", &ClosedLoopTiming::wall);
    f("render_wait", &ClosedLoopTiming::render_wait);
    f("predict", &ClosedLoopTiming::predict);
    f("frames", &ClosedLoopTiming::frames);
    f("serial_renders", &ClosedLoopTiming::serial_renders);
  }
};

}  // namespace snaphover
