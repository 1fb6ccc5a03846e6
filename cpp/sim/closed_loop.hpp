// The multi-rate vision-in-the-loop closed loop (SPEC sections 7 and 8).
//
//   dynamics, IMU, inner control, height filter prediction:  every dt (1 kHz)
//   camera (vibrated pose), flow, snapshot, loom, estimators, outer loop:  every frame (50 Hz)
//
// One frame k at t_k = k / frame_rate, in this order:
//   1. the image rendered from the pose at t_k (plus the rotor vibration offset) is prepared
//      (prefiltered once; shared by the flow and the snapshot when their prefilters agree);
//   2. events and the snapshot trigger due at t_k fire (a snapshot taken now is this frame);
//   3. frame-to-frame flow and loom against frame k-1, displacement and scale change against
//      the snapshot (warm-started from the last displacement), the estimators;
//   4. the outer loop (position, velocity -> attitude command), and the camera-rate telemetry;
//   5. steps_per_frame dynamics steps, each: IMU sample, height-filter prediction, inner loop,
//      wind, one RK4 step, divergence checks, dynamics-rate telemetry.
// Overlap (overlap_render): the commands of step 5 enter the servo delay line (Td = 40 ms) and
// reach the rotor only after two frames, so the poses at t_{k+1} and t_{k+2} do not depend on
// anything computed from frame k on. At frame k a copy of the helicopter is advanced with the
// same winds (drawn ahead, in the same order) over the frames up to k + L, L = delay / frame
// (at most 2), and renders frame k + L on a worker thread, in a queue, while this thread runs
// steps 1-5; the worker always has a frame to render, so neither thread waits for the other's
// wake-up. The result is bit-identical to the serial order (each prediction is checked
// against the real state; the frame is rendered serially otherwise, and there is no overlap
// if the delay is shorter than a frame).
//
// Sign conventions: positions and velocities NED; heights and climb rates up (see
// control/estimators.hpp); image displacements (+columns, +rows) of the image content. A body
// displacement (dx_b, dy_b) at height h moves the content by (-f dy_b / h, +f dx_b / h) px.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/random.hpp"
#include "control/cascaded.hpp"
#include "control/estimators.hpp"
#include "env/dryden.hpp"
#include "env/vibration.hpp"
#include "model/helicopter.hpp"
#include "render/ground.hpp"
#include "sim/telemetry.hpp"
#include "vision/i2a.hpp"
#include "vision/snapshot.hpp"

namespace snaphover {

// Where the outer loop's horizontal position and velocity come from.
enum class HorizontalSource { Truth, Vision };
// Where the height loop's height and climb rate come from: the height sensor (truth, 2D),
// the 3D snapshot filter (eq 11-15), or loom integration then the 3D filter (take-off).
enum class HeightSource { Truth, Snapshot, Bootstrap };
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
  HeightReference,    // new target height (m); the reference moves to it at climb_rate
  YawReference,       // rad
  CameraDropout,      // value: seconds of dropped camera frames from the event time (no vision;
                      // the estimators predict on the IMU; the frame after sees the jump)
};
struct Event {
  double time = 0.0;  // s: fires at the first frame with t_k >= time
  EventKind kind = EventKind::TakeSnapshot;
  double value = 0.0;
};

// Inertial sensors: truth plus white noise (std per sample) and a constant bias. Noise is
// drawn only when a std is positive, from its own seeded stream.
struct ImuParams {
  double attitude_noise = 0.0;                                 // rad
  double gyro_noise = 0.0;                                     // rad/s
  double accel_noise = 0.0;                                    // m/s^2
  Eigen::Vector3d attitude_bias = Eigen::Vector3d::Zero();     // rad
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();         // rad/s
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();        // m/s^2
  std::uint64_t seed = 0;
  void validate() const;
};

struct ClosedLoopConfig {
  // Timing.
  double duration = 10.0;    // s
  double dt = 1e-3;          // dynamics step, s
  double frame_rate = 50.0;  // camera frames per second; 1 / (dt frame_rate) must be whole

  // Vehicle and initial condition: hover trim at initial_height and initial_yaw, then the
  // NED ground velocity replaced by initial_velocity_ned.
  HelicopterParams helicopter;
  double initial_height = 1.0;  // m
  double initial_yaw = 0.0;     // rad
  Eigen::Vector3d initial_velocity_ned = Eigen::Vector3d::Zero();
  Eigen::Vector2d initial_position_ne = Eigen::Vector2d::Zero();

  // Disturbances and sensors.
  bool wind_enabled = true;
  DrydenParams wind;            // height defaults to initial_height if <= 0
  // A given wind series (NED, m/s), added to the mean wind and the Dryden gusts: no rows
  // (none), one row (constant), or at least one row per dynamics step of the run
  // (total_frames() * steps_per_frame(); row i acts over step i).
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> wind_series;
  bool vibration_enabled = true;
  VibrationParams vibration;    // frequency 0: the trimmed rotor speed
  ImuParams imu;

  // Camera and ground (render/). camera_enabled = false: no rendering and no vision (truth
  // feedback only); the vision telemetry stays NaN.
  bool camera_enabled = true;
  int camera_width = 400;
  int camera_height = 400;
  double camera_fov = 1.0471975511965976;  // horizontal, rad (60 deg)
  Texture texture;                         // empty: a texture must be given when the camera is on
  double metres_per_texel = 0.002;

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
  // frame pair instead of a flow field: cheaper (~0.8 vs ~1.7 ms), but its loom (fitted at
  // half resolution) is noisier: in the 3D gust runs the height estimate error was about 3x.
  bool flow_similarity = false;

  // Estimation.
  HorizontalSource horizontal_source = HorizontalSource::Vision;
  HeightSource height_source = HeightSource::Truth;
  ScaleMode scale_mode = ScaleMode::Fixed;
  double assumed_height = 1.0;  // m: the fixed scale (2D) and Z0 of the 3D snapshot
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
  // Lock check of every snapshot registration and what follows a loss (issue 12).
  LockParams snapshot_lock;
  SnapshotLostAction snapshot_lost_action = SnapshotLostAction::HoldVelocity;
  std::vector<Event> events;

  // References: the height reference starts at initial_height and moves to height_target at
  // climb_rate (m/s; 0: jumps). Position reference: the snapshot point (vision) or the
  // NED origin (truth; initial_position_ne offsets the start from it).
  double height_target = 1.0;
  double climb_rate = 0.0;

  // Control: the controller's trim is set from the model's hover trim unless told otherwise
  // (ControllerTrim::from_model: attitude, cyclic, rotor speed, tail thrust and the yaw
  // feedforward that fits the vehicle's drivetrain).
  ControllerConfig controller;
  bool controller_trim_from_model = true;

  // Divergence: the run stops with a readable status.
  double min_height = 0.02;     // m: ground contact below this
  double max_attitude = 1.0;    // rad: |roll| or |pitch| beyond this
  double max_distance = 20.0;   // m from the start, horizontally (fly-away)

  // Performance and output.
  bool overlap_render = true;
  bool record_dynamics = true;
  // The helicopter's full recorded state (Helicopter::record, kNumRecorded doubles a row):
  // the initial state, then one row after every dynamics step.
  bool record_states = false;

  void validate() const;
  int steps_per_frame() const;
  int total_frames() const;
};

// Wall-clock time split of a run (s).
struct ClosedLoopTiming {
  double render = 0.0;    // rendering (on the worker thread when overlapped)
  double vision = 0.0;    // prepare + flow + snapshot
  double dynamics = 0.0;  // dynamics steps incl. IMU, inner loop, wind
  double other = 0.0;     // estimators, outer loop, telemetry
  double wall = 0.0;      // total inside run()
  double render_wait = 0.0;  // time the loop waited for the overlapped render
  double predict = 0.0;      // worker: advancing the helicopter copies (overlap)
  long frames = 0;
  long serial_renders = 0;   // frames rendered on the loop's thread (the first, fallbacks)
};

class ClosedLoop {
 public:
  explicit ClosedLoop(const ClosedLoopConfig& config);
  ~ClosedLoop();
  ClosedLoop(const ClosedLoop&) = delete;
  ClosedLoop& operator=(const ClosedLoop&) = delete;

  // Advances up to n frames (n < 0: to the end of the duration). Returns the number of frames
  // run; stops early on divergence (see status()).
  int run(int n_frames = -1);
  bool finished() const;
  // "ok", "running", or the reason of the stop.
  const std::string& status() const { return status_; }
  bool diverged() const { return diverged_; }

  // Commands between run() calls (take effect at the next frame).
  void take_snapshot() { snapshot_requested_ = true; }
  void set_position_feedback(bool on);
  void set_velocity_feedback(bool on) { velocity_feedback_ = on; }
  void set_horizontal_source(HorizontalSource source) {
    horizontal_source_ = source;
    if (source == HorizontalSource::Truth) set_position_feedback(true);  // truth: a position to hold
  }
  void set_height_target(double height);

  double time() const;
  int frame() const { return frame_; }
  double snapshot_time() const { return snapshot_time_; }
  bool has_snapshot() const { return has_snapshot_; }
  const ClosedLoopConfig& config() const { return config_; }
  const Trim& trim() const { return trim_; }
  const Helicopter& helicopter() const { return heli_; }
  const TelemetryTable& camera_telemetry() const { return cam_; }
  const TelemetryTable& dynamics_telemetry() const { return dyn_; }
  const ClosedLoopTiming& timing() const { return timing_; }
  // Rows of Helicopter::record (kNumRecorded doubles each) when config.record_states is set.
  const std::vector<double>& state_history() const { return state_history_; }
  long dynamics_steps() const { return steps_done_; }
  double focal_px() const { return focal_px_; }
  // The latest camera frame (rows x cols intensities), empty without a camera.
  const std::vector<std::uint8_t>& image() const { return image_; }

 private:
  struct Worker;

  void setup_telemetry();
  void render_pose(const Helicopter& heli, std::uint8_t* out, double t);
  void draw_winds(int frame, std::vector<Eigen::Vector3d>& winds);
  void submit_render(int frame);
  void process_frame();
  void fire_events(double t);
  void take_snapshot_now(double t);
  void vision_and_estimators(double t);
  // This frame becomes the snapshot, its estimate offset_ne (re-take or a lost snapshot).
  void retake_snapshot(const Eigen::Vector2d& offset_ne, const Eigen::Vector3d& euler);
  void outer_loop(double t);
  Eigen::Vector2d velocity_estimate() const;  // what the outer loop damps with (NED, m/s)
  void record_camera(double t);
  void record_state();
  bool step_dynamics(double t_frame);
  void stop(const std::string& why);
  double scale_height() const;
  Eigen::Vector3d measured_euler() const { return imu_euler_; }

  ClosedLoopConfig config_;
  int steps_per_frame_ = 20;
  int total_frames_ = 0;
  Helicopter heli_;
  Trim trim_;
  CascadedController controller_;
  std::unique_ptr<Dryden> dryden_;
  Vibration vibration_;
  Rng imu_rng_;

  // Camera and vision.
  struct RenderState;
  std::unique_ptr<RenderState> render_;
  std::unique_ptr<I2A> flow_i2a_, snapshot_i2a_;
  bool share_prefilter_ = false;
  double focal_px_ = 0.0;
  std::vector<std::uint8_t> image_;
  static constexpr int kMaxLookahead = 2;  // frames rendered ahead at most (overlap)
  int lookahead_ = 0;                      // frames rendered ahead (0: serial)
  int next_render_frame_ = 0;              // first frame not yet queued for the worker
  PreparedImage previous_, current_, previous_flow_, current_flow_;
  bool has_previous_ = false;

  // Estimation state.
  bool has_snapshot_ = false;
  bool snapshot_requested_ = false;
  double snapshot_time_;
  Eigen::Vector3d snapshot_euler_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d previous_euler_ = Eigen::Vector3d::Zero();
  std::unique_ptr<SnapshotTracker> snapshot_tracker_;  // the snapshot, its lock check, warm start
  double snapshot_correlation_ = std::numeric_limits<double>::quiet_NaN();
  LockState snapshot_lock_ = LockState::Lost;
  Eigen::Vector2d last_trusted_position_ = Eigen::Vector2d::Zero();  // NED, m
  double last_trusted_time_ = 0.0;
  double last_scale_change_ = 0.0;  // the lock check's scale in translation mode
  double dropout_until_ = -1.0;      // s: camera frames before this are dropped (CameraDropout)
  bool frame_dropped_ = false;
  Eigen::Vector2d snapshot_offset_ne_ = Eigen::Vector2d::Zero();  // NED of the current snapshot
  int snapshot_count_ = 0;
  double z0_;
  SnapshotHeightFilter filter_;
  FlowVelocityFilter velocity_filter_;
  LoomHeightIntegrator integrator_;
  Eigen::Vector2d flow_px_, flow_velocity_, snapshot_px_, snapshot_position_;
  Eigen::Vector2d previous_flow_px_ = Eigen::Vector2d::Zero();
  double loom_frame_, scale_change_;
  bool flow_valid_ = false, snapshot_valid_ = false;

  // Modes and references.
  bool velocity_feedback_ = false;
  bool velocity_feedback_time_passed_ = false;  // velocity_feedback_time has switched it on
  bool position_feedback_ = false;
  HorizontalSource horizontal_source_;
  std::vector<bool> event_fired_;
  double height_reference_, height_target_;
  double target_reached_time_;
  double yaw_reference_;
  Eigen::Vector2d position_reference_ne_;

  // Per-step signals.
  Eigen::Vector3d wind_ = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> frame_winds_;
  std::vector<std::vector<Eigen::Vector3d>> wind_ahead_;  // winds of the frames drawn, by frame % size
  int winds_drawn_ = 0;                                   // frames whose winds are drawn
  Controls command_;
  Eigen::Vector3d imu_euler_, imu_rates_, imu_accel_;

  int frame_ = 0;
  std::string status_ = "running";
  bool diverged_ = false;
  TelemetryTable cam_, dyn_;
  std::vector<double> state_history_;
  long steps_done_ = 0;
  ClosedLoopTiming timing_;
  std::unique_ptr<Worker> worker_;

  // Telemetry channel ids.
  struct CamIds {
    int t, position, velocity, euler, rates, flow_px, flow_velocity, flow_valid, snapshot_px,
        snapshot_position, snapshot_valid, height_estimate, vertical_velocity_estimate, loom,
        scale_change, integrated_height, scale_height, rotor_speed, attitude_command, command,
        wind, height_reference, position_feedback, velocity_feedback, camera_position, snapshot_count,
        velocity_estimate, snapshot_correlation, snapshot_lock, frame_dropped;
  } cid_{};
  struct DynIds {
    int t, position, velocity, euler, rates, flapping, rotor_speed, tail_thrust, command, servo,
        wind, specific_force, height_estimate, vertical_velocity_estimate;
  } did_{};
};

// Body-to-NED rotation, 3-2-1 Euler (roll, pitch, yaw).
Eigen::Matrix3d body_to_ned(const Eigen::Vector3d& euler);

}  // namespace snaphover
