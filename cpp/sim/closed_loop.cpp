#include "sim/closed_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "common/check.hpp"
#include "sim/camera_stage.hpp"
#include "sim/controller_stage.hpp"
#include "sim/divergence.hpp"
#include "sim/estimate_selection.hpp"
#include "sim/estimation.hpp"
#include "sim/mission.hpp"
#include "sim/recorders.hpp"
#include "sim/records.hpp"
#include "sim/telemetry_budget.hpp"
#include "sim/vision_frontend.hpp"
#include "sim/vision_monitor.hpp"
#include "sim/wind_schedule.hpp"

namespace snaphover {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// The configuration, validated, of a run whose telemetry fits (checked before anything is built).
ClosedLoopConfig validated(const ClosedLoopConfig& config) {
  config.validate();
  check_telemetry_budget(config);
  return config;
}

}  // namespace

ClosedLoop::ClosedLoop(const ClosedLoopConfig& config)
    : config_(validated(config)),
      steps_per_frame_(config_.steps_per_frame()),
      total_frames_(config_.total_frames()),
      heli_(config_.helicopter, config_.dt),
      imu_model_(config_.imu),
      snapshot_time_(kMissing) {
  const ClosedLoopConfig& c = config_;
  trim_ = heli_.trim_hover(c.initial_height, c.initial_yaw, c.wind.mean_wind_ned);
  HelicopterState state = trim_.state;
  state.position_ned << c.initial_position_ne[0], c.initial_position_ne[1], -c.initial_height;
  state.velocity_body = body_to_ned(state.euler).transpose() * c.initial_velocity_ned;
  heli_.reset(state, trim_.controls);
  command_ = trim_.controls;
  imu_.euler = state.euler;
  imu_.rates = state.rates_body;
  imu_.accel = heli_.specific_force_body();
  external_.position_ne = c.initial_position_ne;
  external_.velocity_ne.setZero();
  external_.height = c.initial_height;
  external_.climb_rate = 0.0;

  controller_ = std::make_unique<ControllerStage>(c, heli_, trim_);
  mission_ = std::make_unique<Mission>(c, [this](bool on) { controller_->set_position_feedback(on); });
  controller_->set_position_feedback(mission_->position_feedback());

  int lookahead = 0;
  if (c.camera_enabled) {
    camera_ = std::make_unique<CameraStage>(c, Vibration(c.vibration, trim_.state.rotor_speed), heli_.common_delay_steps(),
                                            steps_per_frame_);
    focal_px_ = camera_->focal_px();
    lookahead = camera_->lookahead();
    vision_ = std::make_unique<VisionFrontEnd>(c, focal_px_);
  }
  estimation_ = std::make_unique<Estimation>(c, focal_px_);
  selection_ = std::make_unique<EstimateSelection>(c, *estimation_, external_);
  vision_monitor_ = std::make_unique<VisionMonitor>(c);
  // The winds of the frames rendered ahead are drawn ahead (kept until their frame is run).
  // Gusts convected at the airspeed lag it by the most frames the delay lets the loop draw
  // ahead, overlapped or not (the same stream either way).
  const int convection_lag =
      std::max(RenderAhead::lookahead_frames(heli_.common_delay_steps(), steps_per_frame_, CameraStage::kMaxLookahead),
               1) - 1;
  winds_ = std::make_unique<WindSchedule>(c, steps_per_frame_, std::max(lookahead, 1), convection_lag);
  frame_winds_.assign(static_cast<std::size_t>(steps_per_frame_), c.wind.mean_wind_ned);
  recorder_ = std::make_unique<TelemetryRecorder>(c, camera_.get(), vision_.get(), *estimation_, *controller_,
                                                  *mission_, *winds_);

  // Room for every row of the run up front (check_telemetry_budget found that it fits): the
  // tables never grow by reallocation, and the rows a reader shares never move.
  const TelemetryEstimate rows = estimate_telemetry(c);
  cam_.add_channels(CameraRecord{});
  cam_.reserve(rows.camera_rows);
  if (c.record_frames > 0) {
    img_.add_channels(ImageRecord::of_size(c.camera_height, c.camera_width));
    img_.reserve(rows.image_rows);
  }
  if (c.record_dynamics) {
    dyn_.add_channels(DynamicsRecord{});
    dyn_.reserve(rows.dynamics_rows);
  }
  if (c.record_states) {
    state_history_.reserve(static_cast<std::size_t>(kNumRecorded) * rows.state_rows);
    record_state();
  }
}

ClosedLoop::~ClosedLoop() = default;

void ClosedLoop::record_state() {
  const std::size_t at = state_history_.size();
  state_history_.resize(at + static_cast<std::size_t>(kNumRecorded));
  heli_.record(state_history_.data() + at);
}

double ClosedLoop::time() const { return static_cast<double>(frame_) / config_.frame_rate; }

bool ClosedLoop::finished() const { return diverged_ || frame_ >= total_frames_; }

bool ClosedLoop::has_snapshot() const { return vision_ && vision_->has_snapshot(); }

void ClosedLoop::check_not_running(const char* what) const {
  if (running_) throw std::runtime_error(std::string("ClosedLoop is busy: ") + what + " is read after run() returns");
}

const ClosedLoopTiming& ClosedLoop::timing() const {
  check_not_running("timing");
  return timing_;
}

const std::vector<double>& ClosedLoop::state_history() const {
  check_not_running("state_history");
  return state_history_;
}

const std::vector<std::uint8_t>& ClosedLoop::image() const {
  check_not_running("image");
  static const std::vector<std::uint8_t> kNoImage;
  return camera_ ? camera_->image() : kNoImage;
}

std::unique_lock<std::mutex> ClosedLoop::claim_idle(const char* what) {
  std::unique_lock<std::mutex> lock(busy_, std::try_to_lock);
  if (!lock.owns_lock())
    throw std::runtime_error(std::string("ClosedLoop is busy: ") + what +
                             " while run() or step_frame() runs in another thread");
  return lock;
}

std::string ClosedLoop::status() const {
  std::lock_guard<std::mutex> lock(shared_);
  return status_;
}

const GlInfo* ClosedLoop::gl_info() const { return camera_ ? &camera_->gl_info() : nullptr; }

ClosedLoop::RecordedImages ClosedLoop::recorded_images() const {
  RecordedImages out;
  std::lock_guard<std::mutex> lock(shared_);
  if (const TelemetryTable::Channel* c = img_.find("image_t")) out.t = std::get<std::vector<double>>(c->values);
  if (const TelemetryTable::Channel* c = img_.find("image_frame")) out.frame = std::get<std::vector<int>>(c->values);
  if (const TelemetryTable::Channel* c = img_.find("image_pixels"))
    out.pixels = std::get<std::vector<std::uint8_t>>(c->values);
  return out;
}

void ClosedLoop::copy_telemetry(TelemetryTable* camera, TelemetryTable* dynamics, TelemetryTable* images) const {
  std::lock_guard<std::mutex> lock(shared_);
  if (camera) *camera = cam_;
  if (dynamics) *dynamics = dyn_;
  if (images) *images = img_;
}

ClosedLoop::SharedTelemetry ClosedLoop::share_telemetry() const {
  std::lock_guard<std::mutex> lock(shared_);
  return {cam_.share(), dyn_.share(), img_.share()};
}

void ClosedLoop::take_snapshot() {
  const auto idle = claim_idle("take_snapshot()");
  mission_->request_snapshot();
}
void ClosedLoop::set_position_feedback(bool on) {
  const auto idle = claim_idle("set_position_feedback()");
  mission_->set_position_feedback(on);
}
void ClosedLoop::set_velocity_feedback(bool on) {
  const auto idle = claim_idle("set_velocity_feedback()");
  mission_->set_velocity_feedback(on);
}
void ClosedLoop::set_horizontal_source(HorizontalSource source) {
  const auto idle = claim_idle("set_horizontal_source()");
  mission_->set_horizontal_source(source);
}
void ClosedLoop::set_height_target(double height) {
  const auto idle = claim_idle("set_height_target()");
  mission_->set_height_target(height);
}

void ClosedLoop::set_estimate(const std::optional<Eigen::Vector2d>& position_ne,
                              const std::optional<Eigen::Vector2d>& velocity_ne, std::optional<double> height,
                              std::optional<double> climb_rate) {
  const auto idle = claim_idle("set_estimate()");
  if (position_ne && !position_ne->allFinite()) fail("set_estimate: position_ne must be finite");
  if (velocity_ne && !velocity_ne->allFinite()) fail("set_estimate: velocity_ne must be finite");
  if (height) require_positive(*height, "set_estimate: height");
  if (climb_rate) require_finite(*climb_rate, "set_estimate: climb_rate");
  if (position_ne) external_.position_ne = *position_ne;
  if (velocity_ne) external_.velocity_ne = *velocity_ne;
  if (height) external_.height = *height;
  if (climb_rate) external_.climb_rate = *climb_rate;
}

void ClosedLoop::set_attitude_command(double roll, double pitch, double yaw, std::optional<double> height) {
  const auto idle = claim_idle("set_attitude_command()");
  const double limit = config_.max_attitude;
  if (!(std::abs(roll) < limit)) fail("set_attitude_command: |roll| must be below max_attitude = ", limit, " rad, got ", roll);
  if (!(std::abs(pitch) < limit))
    fail("set_attitude_command: |pitch| must be below max_attitude = ", limit, " rad, got ", pitch);
  require_finite(yaw, "set_attitude_command: yaw");
  if (height) require_positive(*height, "set_attitude_command: height");
  mission_->set_yaw_reference(yaw);
  if (height) mission_->set_height_target(*height);
  external_attitude_ = Eigen::Vector2d(roll, pitch);
}

void ClosedLoop::set_controls(const Controls& u) {
  const auto idle = claim_idle("set_controls()");
  const HelicopterParams& p = config_.helicopter;
  if (!u.vector().allFinite()) fail("set_controls: every command must be finite");
  if (std::abs(u.d_lon) > p.cyclic_limit || std::abs(u.d_lat) > p.cyclic_limit)
    fail("set_controls: |d_lon| and |d_lat| must be at most the cyclic limit ", p.cyclic_limit, " rad, got ", u.d_lon,
         ", ", u.d_lat);
  if (u.rotor_speed < p.rotor_speed_min || u.rotor_speed > p.rotor_speed_max)
    fail("set_controls: rotor_speed must be in [", p.rotor_speed_min, ", ", p.rotor_speed_max, "] rad/s, got ",
         u.rotor_speed);
  if (std::abs(u.tail_thrust) > p.tail_thrust_limit)
    fail("set_controls: |tail_thrust| must be at most ", p.tail_thrust_limit, " N, got ", u.tail_thrust);
  external_controls_ = u;
}

void ClosedLoop::stop(const std::string& why) {
  {
    std::lock_guard<std::mutex> lock(shared_);
    status_ = why;
  }
  diverged_ = true;
}

int ClosedLoop::vision_losses() const {
  std::lock_guard<std::mutex> lock(shared_);
  return vision_monitor_->losses();
}
double ClosedLoop::vision_lost_at() const {
  std::lock_guard<std::mutex> lock(shared_);
  return vision_monitor_->lost_at();
}
double ClosedLoop::vision_lost_time() const {
  std::lock_guard<std::mutex> lock(shared_);
  return vision_monitor_->lost_time();
}

bool ClosedLoop::check_vision(double t) {
  static const std::vector<std::uint8_t> kNoImage;
  const bool vision_fed = camera_ && mission_->horizontal_source() == HorizontalSource::Vision;
  std::string why;
  {
    std::lock_guard<std::mutex> lock(shared_);
    why = vision_monitor_->update(t, vision_fed, measurement_, camera_ ? camera_->image() : kNoImage, has_snapshot());
  }
  if (why.empty()) return true;
  stop(why);
  return false;
}

namespace {
// Holds `busy` for a run on this thread, or throws if another thread holds it.
class RunGuard {
 public:
  RunGuard(std::mutex& busy, std::atomic<bool>& running) : lock_(busy, std::try_to_lock), running_(running) {
    if (!lock_.owns_lock())
      throw std::runtime_error("ClosedLoop is busy: run() or step_frame() is already running in another thread");
    running_ = true;
  }
  ~RunGuard() { running_ = false; }
  RunGuard(const RunGuard&) = delete;
  RunGuard& operator=(const RunGuard&) = delete;

 private:
  std::unique_lock<std::mutex> lock_;
  std::atomic<bool>& running_;
};
}  // namespace

int ClosedLoop::run(int n_frames) {
  RunGuard guard(busy_, running_);
  return run_frames(n_frames);
}

int ClosedLoop::run_frames(int n_frames) {
  const Clock::time_point start = Clock::now();
  int done = 0;
  try {
    while (!finished() && (n_frames < 0 || done < n_frames)) {
      process_frame();
      ++done;
    }
  } catch (...) {
    timing_.wall += seconds_since(start);
    throw;
  }
  if (!diverged_ && frame_ >= total_frames_) {
    std::lock_guard<std::mutex> lock(shared_);
    // A run that flew on after losing vision (vision_lost_action = Continue) says so.
    status_ = vision_monitor_->losses() > 0 ? "ok; " + vision_monitor_->summary() : std::string("ok");
  }
  timing_.wall += seconds_since(start);
  return done;
}

const FrameObservation& ClosedLoop::step_frame() {
  RunGuard guard(busy_, running_);
  if (finished())
    throw std::logic_error("the run has ended (" + (diverged_ ? status_ : std::string("finished: ") + status_) +
                           "): build a new loop to step again");
  observing_ = true;
  FrameObservation& o = observation_;
  o.accel.resize(steps_per_frame_, 3);
  o.gyro.resize(steps_per_frame_, 3);
  o.attitude.resize(steps_per_frame_, 3);
  o.accel.setConstant(kMissing);
  o.gyro.setConstant(kMissing);
  o.attitude.setConstant(kMissing);
  try {
    run_frames(1);
  } catch (...) {
    observing_ = false;
    throw;
  }
  observing_ = false;
  o.status = status();
  return o;
}

void ClosedLoop::process_frame() {
  const double t = time();

  // 1. Camera. The winds as far ahead as the frames rendered ahead need; then those frames
  // queued, and this frame's image taken (rendered ahead, or now).
  const int lookahead = camera_ ? camera_->lookahead() : 0;
  {
    const ContinuousState x = heli_.state_vector();
    const Eigen::Vector3d velocity = body_to_ned(x.segment<3>(kPhi)) * x.segment<3>(kU);
    winds_->record_airspeed(frame_, (velocity - config_.wind.mean_wind_ned).norm());
  }
  winds_->draw_until(std::min(frame_ + std::max(lookahead, 1), total_frames_));
  frame_winds_ = winds_->frame(frame_);
  if (camera_) {
    camera_->queue_ahead(frame_, total_frames_ - 1, heli_, command_, *winds_);
    const CameraStage::Cost cost = camera_->capture(frame_, t, heli_);
    timing_.render += cost.render;
    timing_.render_wait += cost.wait;
    timing_.predict += cost.predict;
    if (cost.serial) ++timing_.serial_renders;
    if (config_.record_frames > 0 && frame_ % config_.record_frames == 0) {
      const ImageRecord r = recorder_->image(frame_, t, camera_->image());
      std::lock_guard<std::mutex> lock(shared_);
      img_.append(r);
    }
    // 2. Prepared once for flow and snapshot.
    const Clock::time_point t0 = Clock::now();
    vision_->prepare(camera_->image());
    timing_.vision += seconds_since(t0);
  }

  // 3. Mission: events and the snapshot trigger (on the last frame's flow).
  if (mission_->begin_frame(t, has_snapshot(), measurement_.flow_valid, estimation_->estimate().flow_velocity))
    take_snapshot_now(t);

  // 4-5. Vision and estimators, or nothing from the camera on a dropped frame.
  if (camera_ && !mission_->frame_dropped()) {
    measure_and_estimate(t);
  } else if (camera_) {
    measurement_ = vision_->dropped();
    estimation_->frame_dropped();
  }

  // 6. A vision-fed loop that has seen nothing valid for too long stops, readably (or flies on).
  if (!check_vision(t)) return;

  // 7-8. Outer loop and telemetry.
  Clock::time_point t0 = Clock::now();
  if (external_attitude_) {
    controller_->set_attitude_command((*external_attitude_)[0], (*external_attitude_)[1]);
  } else {
    controller_->update_outer(selection_->horizontal(*mission_, measurement_, heli_.state_vector()), imu_.euler[2],
                              1.0 / config_.frame_rate);
  }
  const Clock::time_point r0 = Clock::now();
  record_camera(t);
  timing_.telemetry += seconds_since(r0);
  timing_.other += seconds_since(t0);

  if (observing_) observe_frame(t);

  // 9. Dynamics.
  const Eigen::Vector3d frame_euler = imu_.euler;
  t0 = Clock::now();
  step_dynamics(t);
  timing_.dynamics += seconds_since(t0);

  if (vision_) {
    vision_->end_frame(frame_euler);
    timing_.vision_prepare = vision_->timing().prepare;
    timing_.vision_flow = vision_->timing().flow;
    timing_.vision_snapshot = vision_->timing().snapshot;
  }
  ++frame_;
  ++timing_.frames;
}

void ClosedLoop::take_snapshot_now(double t) {
  vision_->capture_snapshot(imu_.euler);
  snapshot_time_ = t;
  estimation_->snapshot_taken(t);
  mission_->snapshot_taken();
}

void ClosedLoop::measure_and_estimate(double t) {
  const Eigen::Vector3d euler = imu_.euler;
  const Clock::time_point t0 = Clock::now();
  measurement_ = vision_->measure(euler);
  timing_.vision += seconds_since(t0);

  const Clock::time_point e0 = Clock::now();
  const bool snapshot = has_snapshot();
  estimation_->correct(measurement_, euler, snapshot, selection_->sensor_height(heli_.state_vector()), t);
  // Re-take the snapshot before the overlap runs low, or when it is lost (as configured):
  // this frame becomes the snapshot.
  const Estimation::Retake why = estimation_->retake_due(measurement_, snapshot);
  if (why != Estimation::Retake::None) {
    estimation_->rebase(why, estimation_->retake_offset(why, t), measurement_, t);
    vision_->capture_snapshot(euler);
  }
  timing_.estimation += seconds_since(e0);
}

void ClosedLoop::observe_frame(double t) {
  FrameObservation& o = observation_;
  o.t = t;
  o.frame = frame_;
  if (camera_) {
    o.image = camera_->image();
    o.image_rows = config_.camera_height;
    o.image_cols = config_.camera_width;
  }
  o.vision = measurement_;
  o.estimate = estimation_->estimate();
  o.velocity_estimate = estimation_->velocity();
  const bool vision_height = is_vision_height(config_.height_source);
  o.height_estimate = vision_height ? estimation_->height() : kMissing;
  o.climb_rate_estimate = vision_height ? estimation_->climb_rate() : kMissing;
  const ContinuousState x = heli_.state_vector();
  o.position = x.segment<3>(kX);
  o.velocity = body_to_ned(x.segment<3>(kPhi)) * x.segment<3>(kU);
  o.euler = x.segment<3>(kPhi);
  o.rates = x.segment<3>(kP);
}

void ClosedLoop::record_camera(double t) {
  const CameraRecord r = recorder_->camera(frame_, t, heli_.state_vector(), measurement_, vision_monitor_->gap(),
                                           command_, frame_winds_[0]);
  std::lock_guard<std::mutex> lock(shared_);
  cam_.append(r);
}

bool ClosedLoop::step_dynamics(double t_frame) {
  const ClosedLoopConfig& c = config_;
  const double dt = c.dt;
  for (int s = 0; s < steps_per_frame_; ++s) {
    const double t = t_frame + static_cast<double>(s) * dt;
    const ContinuousState x = heli_.state_vector();
    const Eigen::Vector3d euler = x.segment<3>(kPhi);
    // The accelerometer costs a rotor evaluation: only when the height filter, the gust
    // feedforward or the telemetry reads it (the noise is drawn regardless, so the stream
    // stays the same).
    const GustFeedforward& gust = c.controller.gust;
    const bool velocity_filter_on =
        c.velocity_filter.enabled() && mission_->horizontal_source() == HorizontalSource::Vision;
    const bool need_force =
        is_vision_height(c.height_source) || gust.yaw || gust.height || velocity_filter_on || c.record_dynamics;
    // In this step's wind: the last step's would lag the air by one sample and, at t = 0, see
    // calm air and then a step to the first gust.
    const Eigen::Vector3d& wind = frame_winds_[static_cast<std::size_t>(s)];
    const Eigen::Vector3d force = need_force ? heli_.specific_force_body(wind) : Eigen::Vector3d::Zero();
    imu_ = imu_model_.sample(euler, x.segment<3>(kP), force);
    if (observing_) {
      observation_.accel.row(s) = imu_.accel.transpose();
      observation_.gyro.row(s) = imu_.rates.transpose();
      observation_.attitude.row(s) = imu_.euler.transpose();
    }

    mission_->step_reference(t, dt);
    const HeightFeed h = selection_->height(x);
    const double yaw_error = mission_->yaw_reference() - imu_.euler[2];
    command_ = external_controls_ ? *external_controls_
                                  : controller_->update_inner(imu_, x[kOmega], mission_->height_reference() - h.height,
                                                              h.climb_rate, yaw_error, dt);

    if (c.record_dynamics && steps_done_ % c.record_dynamics_every == 0) {
      const DynamicsRecord d = recorder_->dynamics(t, x, command_, heli_.state().servo, wind, force);
      std::lock_guard<std::mutex> lock(shared_);
      dyn_.append(d);
    }

    estimation_->predict(imu_, dt, velocity_filter_on);
    const bool finite = heli_.step(command_, wind);
    ++steps_done_;
    if (c.record_states) record_state();
    const std::string why = divergence(heli_.state_vector(), finite, c, t + dt);
    if (!why.empty()) {
      stop(why);
      return false;
    }
  }
  return true;
}

}  // namespace snaphover
