// The multi-rate vision-in-the-loop closed loop (docs/model.md § The control cascade,
// § The scenarios and what the paper reports): the orchestration of the stages below, with
// plain data between them (sim/frame_data.hpp).
//
//   every frame (50 Hz), at t_k = k / frame_rate:
//     1. camera        (sim/camera_stage.hpp)    the image from the vibrated pose at t_k,
//                                                 rendered ahead on a worker where the servo
//                                                 delay allows it (sim/render_ahead.hpp)
//     2. vision        (sim/vision_frontend.hpp) prepare the image once
//     3. mission       (sim/mission.hpp)         events and the snapshot trigger due at t_k
//                                                 (a snapshot taken now is this frame)
//     4. vision        (sim/vision_frontend.hpp) flow and loom against frame k-1, displacement
//                                                 and scale change against the snapshot,
//                                                 derotated -> VisionMeasurement
//     5. estimation    (sim/estimation.hpp)      camera-rate corrections, px -> m, re-take
//                                                 of the snapshot -> Estimate
//     6. vision loss   (sim/vision_monitor.hpp)  the gap since the last valid measurement;
//                                                 a loss stops the run or is counted
//     7. controller    (sim/controller_stage.hpp) the outer loop on the feed that
//                                                 sim/estimate_selection.hpp chooses
//                                                 -> attitude command
//     8. telemetry     (sim/recorders.hpp)       one CameraRecord (sim/records.hpp)
//   every dynamics step (1 kHz), steps_per_frame of them:
//     9. IMU (sim/imu.hpp), the reference ramp (mission), the inner loop (controller) on the
//        height feed (estimate selection), one DynamicsRecord, the estimators' prediction, one
//        RK4 step in the step's wind (sim/wind_schedule.hpp), the divergence checks
//        (sim/divergence.hpp).
//
// Sign conventions: positions and velocities NED; heights and climb rates up (see
// control/estimators.hpp); image displacements (+columns, +rows) of the image content. A body
// displacement (dx_b, dy_b) at height h moves the content by (-f dy_b / h, +f dx_b / h) px
// (vision/geometry.hpp).
#pragma once

#include <Eigen/Core>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "common/rotation.hpp"
#include "model/helicopter.hpp"
#include "render/backend.hpp"
#include "sim/config.hpp"
#include "sim/frame_data.hpp"
#include "sim/imu.hpp"
#include "sim/telemetry.hpp"

namespace snaphover {

class CameraStage;
class VisionFrontEnd;
class Estimation;
class EstimateSelection;
class Mission;
class ControllerStage;
class WindSchedule;
class VisionMonitor;
class TelemetryRecorder;

class ClosedLoop {
 public:
  explicit ClosedLoop(const ClosedLoopConfig& config);
  ~ClosedLoop();
  ClosedLoop(const ClosedLoop&) = delete;
  ClosedLoop& operator=(const ClosedLoop&) = delete;

  // Thread rules: run() and step_frame() run on one thread at a time; a second call while one
  // runs, or a command (take_snapshot, set_*, clear_*) meanwhile, throws std::runtime_error
  // ("busy"). copy_telemetry(), status(), finished(), diverged(), time() and frame() may be
  // called from any thread at any time: the telemetry is a consistent copy of the rows so far
  // (share_telemetry() the same rows without a copy).
  //
  // Memory: the loop is refused when it is built (TelemetryTooLarge, before the first frame) if
  // the telemetry of the whole run would exceed config.max_telemetry_bytes
  // (sim/telemetry_budget.hpp); otherwise the rows of the whole run are reserved then.

  // Advances up to n frames (n < 0: to the end of the duration). Returns the number of frames
  // run; stops early on divergence (see status()).
  int run(int n_frames = -1);
  bool running() const { return running_; }
  // Advances exactly one frame and returns what it produced (FrameObservation). The same
  // telemetry as run(), bit for bit. Throws std::logic_error with the status if the run has
  // finished or diverged.
  const FrameObservation& step_frame();
  bool finished() const;
  // "ok", "running", or the reason of the stop.
  std::string status() const;
  bool diverged() const { return diverged_; }
  // Vision losses so far (gaps beyond max_vision_gap): how many, when the first began (s, NaN
  // if none), and the seconds without a vision estimate in them (from each gap's last valid frame).
  int vision_losses() const;
  double vision_lost_at() const;
  double vision_lost_time() const;

  // Commands between run() calls (take effect at the next frame).
  void take_snapshot();
  void set_position_feedback(bool on);
  void set_velocity_feedback(bool on);
  void set_horizontal_source(HorizontalSource source);
  void set_height_target(double height);

  // Your own parts in the loop, between frames (each takes effect at the next frame and reaches
  // the rotor through the servo delay like the built-in commands; each holds until replaced;
  // bad input throws std::invalid_argument and changes nothing):
  // - an estimate for the External sources (a missing part keeps its last value; before the
  //   first: the initial position, at rest, at the initial height);
  void set_estimate(const std::optional<Eigen::Vector2d>& position_ne, const std::optional<Eigen::Vector2d>& velocity_ne,
                    std::optional<double> height, std::optional<double> climb_rate);
  // - a user outer loop: the attitude command (rad, |roll|, |pitch| < max_attitude), the heading
  //   reference (rad) and, if given, the height reference (m), with the built-in inner loop;
  void set_attitude_command(double roll, double pitch, double yaw, std::optional<double> height);
  // - raw servo commands instead of the whole controller (within the servo limits).
  void set_controls(const Controls& controls);
  // Back to the built-in outer loop / controller.
  void clear_attitude_command() {
    const auto idle = claim_idle("clear_attitude_command()");
    external_attitude_.reset();
  }
  void clear_controls() {
    const auto idle = claim_idle("clear_controls()");
    external_controls_.reset();
  }
  const ExternalEstimate& external_estimate() const { return external_; }

  double time() const;
  int frame() const { return frame_; }
  double snapshot_time() const { return snapshot_time_; }
  bool has_snapshot() const;
  const ClosedLoopConfig& config() const { return config_; }
  const Trim& trim() const { return trim_; }
  const Helicopter& helicopter() const { return heli_; }
  // Consistent copies of the camera-rate, dynamics-rate and kept-image tables (safe during a
  // run; a null pointer skips that table). The image table has its channels only with
  // config.record_frames > 0, the dynamics table only with config.record_dynamics.
  void copy_telemetry(TelemetryTable* camera, TelemetryTable* dynamics, TelemetryTable* images = nullptr) const;
  // The same rows without a copy (safe during a run): each channel's rows so far, kept, read-only
  // and unchanged, by the shares for as long as they live, the loop's lifetime or not (the rows
  // of the whole run are reserved when the loop is built, so they never move).
  struct SharedTelemetry {
    std::vector<TelemetryTable::SharedChannel> camera, dynamics, images;
  };
  SharedTelemetry share_telemetry() const;
  // The tables themselves: not while a run is in progress on another thread.
  const TelemetryTable& camera_telemetry() const { return cam_; }
  const TelemetryTable& dynamics_telemetry() const { return dyn_; }
  const TelemetryTable& image_telemetry() const { return img_; }
  // The thread rule of the three readers below: not while run() or step_frame() is in progress
  // (std::runtime_error "ClosedLoop is busy: ..."): they are written as the run goes.
  const ClosedLoopTiming& timing() const;
  // Rows of Helicopter::record (kNumRecorded doubles each) when config.record_states is set.
  const std::vector<double>& state_history() const;
  long dynamics_steps() const { return steps_done_; }
  double focal_px() const { return focal_px_; }
  // The latest camera frame (rows x cols intensities), empty without a camera.
  const std::vector<std::uint8_t>& image() const;
  // The images kept by config.record_frames (consistent copies, safe during a run): their
  // times (s), frame numbers and pixels (count x rows x cols, row-major); the image table's
  // channels image_t, image_frame and image_pixels (sim/records.hpp: ImageRecord).
  struct RecordedImages {
    std::vector<double> t;
    std::vector<int> frame;
    std::vector<std::uint8_t> pixels;
  };
  RecordedImages recorded_images() const;
  // The OpenGL backend the camera renders with; null without a camera.
  const GlInfo* gl_info() const;

 private:
  int run_frames(int n_frames);  // run() without the busy check
  // Holds the loop for a command (a setter): throws if run() or step_frame() is in progress in
  // another thread, and keeps one from starting until the command is done (they take busy_ too).
  [[nodiscard]] std::unique_lock<std::mutex> claim_idle(const char* what);
  void check_not_running(const char* what) const;  // throws "ClosedLoop is busy: <what> ..."
  void process_frame();
  void take_snapshot_now(double t);
  void measure_and_estimate(double t);
  void record_camera(double t);  // this frame's CameraRecord into cam_
  void observe_frame(double t);  // step_frame(): the frame's image, measurement, estimate, truth
  void record_state();
  bool step_dynamics(double t_frame);
  void stop(const std::string& why);
  // The vision-loss monitor on this frame; returns false if the run stops for a loss
  // (vision_lost_action).
  bool check_vision(double t);

  ClosedLoopConfig config_;  // first: the stages keep references to it
  int steps_per_frame_;  // config_.steps_per_frame()
  int total_frames_ = 0;
  Helicopter heli_;
  Trim trim_;
  ImuModel imu_model_;
  ImuSample imu_;  // the latest IMU sample
  Controls command_;
  double focal_px_ = 0.0;

  // The stages, in the order a frame flows.
  std::unique_ptr<WindSchedule> winds_;
  std::unique_ptr<CameraStage> camera_;        // null without a camera
  std::unique_ptr<VisionFrontEnd> vision_;     // null without a camera
  std::unique_ptr<Mission> mission_;
  std::unique_ptr<Estimation> estimation_;
  std::unique_ptr<EstimateSelection> selection_;  // which estimate feeds control (both axes)
  std::unique_ptr<ControllerStage> controller_;
  std::unique_ptr<VisionMonitor> vision_monitor_;  // its counters guarded by shared_
  std::unique_ptr<TelemetryRecorder> recorder_;    // the rows of the tables below

  VisionMeasurement measurement_;  // this (or the last) frame's
  std::vector<Eigen::Vector3d> frame_winds_;
  double snapshot_time_;

  std::atomic<int> frame_{0};
  std::string status_ = "running";  // guarded by shared_
  std::atomic<bool> diverged_{false};
  std::atomic<bool> running_{false};
  std::mutex busy_;                  // held by run() / step_frame()
  mutable std::mutex shared_;        // guards the telemetry tables and status_ across threads
  TelemetryTable cam_, dyn_, img_;
  std::vector<double> state_history_;
  long steps_done_ = 0;
  ClosedLoopTiming timing_;
  ExternalEstimate external_;                  // the user's estimate (External sources)
  std::optional<Eigen::Vector2d> external_attitude_;  // the user's roll, pitch command (rad)
  std::optional<Controls> external_controls_;  // the user's raw servo commands
  bool observing_ = false;       // step_frame(): fill observation_ while the frame runs
  FrameObservation observation_;
};

}  // namespace snaphover
