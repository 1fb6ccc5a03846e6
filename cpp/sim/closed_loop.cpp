#include "sim/closed_loop.hpp"

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <sstream>
#include <thread>
#include <utility>

#include "common/check.hpp"
#include "render/camera.hpp"
#include "render/renderer.hpp"

namespace snaphover {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string format_time(double t) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.3f", t);
  return buffer;
}

void validate_vector(const Eigen::Vector3d& v, const char* name) {
  if (!v.allFinite()) fail(name, " must be finite, got (", v[0], ", ", v[1], ", ", v[2], ")");
}

// Mean of the valid vectors of a flow field (px); NaN if none is valid.
Eigen::Vector2d mean_flow(const FlowField& field) {
  double su = 0.0, sv = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < field.u.size(); ++i) {
    if (!field.valid[i]) continue;
    su += field.u[i];
    sv += field.v[i];
    ++n;
  }
  if (n == 0) return Eigen::Vector2d::Constant(TelemetryTable::kNaN);
  return {su / n, sv / n};
}

}  // namespace

Eigen::Matrix3d body_to_ned(const Eigen::Vector3d& euler) {
  const double cphi = std::cos(euler[0]), sphi = std::sin(euler[0]);
  const double cth = std::cos(euler[1]), sth = std::sin(euler[1]);
  const double cpsi = std::cos(euler[2]), spsi = std::sin(euler[2]);
  Eigen::Matrix3d R;
  R << cth * cpsi, sphi * sth * cpsi - cphi * spsi, cphi * sth * cpsi + sphi * spsi,
      cth * spsi, sphi * sth * spsi + cphi * cpsi, cphi * sth * spsi - sphi * cpsi,
      -sth, sphi * cth, cphi * cth;
  return R;
}

void ImuParams::validate() const {
  require_non_negative(attitude_noise, "imu.attitude_noise");
  require_non_negative(gyro_noise, "imu.gyro_noise");
  require_non_negative(accel_noise, "imu.accel_noise");
  validate_vector(attitude_bias, "imu.attitude_bias");
  validate_vector(gyro_bias, "imu.gyro_bias");
  validate_vector(accel_bias, "imu.accel_bias");
}

int ClosedLoopConfig::steps_per_frame() const { return static_cast<int>(std::lround(1.0 / (dt * frame_rate))); }

int ClosedLoopConfig::total_frames() const { return static_cast<int>(std::lround(duration * frame_rate)); }

void ClosedLoopConfig::validate() const {
  require_positive(duration, "duration");
  require_positive(dt, "dt");
  require_positive(frame_rate, "frame_rate");
  const double ratio = 1.0 / (dt * frame_rate);
  if (std::abs(ratio - std::round(ratio)) > 1e-6 || std::round(ratio) < 1.0)
    fail("1 / (dt * frame_rate) must be a whole number of dynamics steps per frame, got ", ratio);
  if (total_frames() < 1) fail("duration must cover at least one camera frame, got ", duration);
  helicopter.validate();
  require_positive(initial_height, "initial_height");
  require_finite(initial_yaw, "initial_yaw");
  validate_vector(initial_velocity_ned, "initial_velocity_ned");
  if (!initial_position_ne.allFinite()) fail("initial_position_ne must be finite");
  if (wind_enabled) {
    DrydenParams w = wind;
    if (w.height <= 0.0) w.height = initial_height;
    w.validate();
  }
  validate_vector(wind.mean_wind_ned, "wind.mean_wind_ned");
  if (wind_series.rows() > 1 &&
      wind_series.rows() < static_cast<Eigen::Index>(total_frames()) * steps_per_frame())
    fail("wind_series must have 0, 1 or at least total_frames * steps_per_frame = ",
         static_cast<long>(total_frames()) * steps_per_frame(), " rows, got ", wind_series.rows());
  if (!wind_series.allFinite()) fail("wind_series must be finite");
  if (vibration_enabled) vibration.validate();
  imu.validate();
  if (camera_enabled) {
    if (camera_width < 16 || camera_height < 16)
      fail("camera size must be at least 16 x 16, got ", camera_width, " x ", camera_height);
    if (!(camera_fov > 0.0 && camera_fov < 3.1)) fail("camera_fov must be in (0, 3.1) rad, got ", camera_fov);
    texture.validate();
    require_positive(metres_per_texel, "metres_per_texel");
    flow.validate();
    snapshot.validate();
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
    if (height_source != HeightSource::Truth) fail("a vision height_source needs camera_enabled = true");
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
    if (events[i].kind == EventKind::HeightReference && !(events[i].value > 0.0))
      fail("events[", i, "]: a height reference must be positive, got ", events[i].value);
    if (events[i].kind == EventKind::CameraDropout && !(events[i].value >= 0.0))
      fail("events[", i, "]: a camera dropout lasts a non-negative time (s), got ", events[i].value);
  }
  require_positive(height_target, "height_target");
  require_non_negative(climb_rate, "climb_rate");
  controller.validate();
  require_non_negative(min_height, "min_height");
  if (!(initial_height > min_height))
    fail("initial_height (", initial_height, ") must be above min_height (", min_height, ")");
  if (!(max_attitude > 0.0 && max_attitude < 1.5)) fail("max_attitude must be in (0, 1.5) rad, got ", max_attitude);
  require_positive(max_distance, "max_distance");
}

// Persistent helper thread rendering future frames, in submission order (the overlap). Each
// frame it renders has a slot: the job fills it, the loop reads it once it is marked done.
struct ClosedLoop::Worker {
  struct Slot {
    int frame = -1;  // the frame this slot holds or is rendering; -1: free
    bool done = false;
    bool rendered = false;  // false: the predicted pose could not be rendered (render serially)
    ContinuousState predicted;  // the state the image was rendered from (checked by the loop)
    std::vector<std::uint8_t> image;
    double predict_time = 0.0, render_time = 0.0;
    std::exception_ptr error;
  };

  std::mutex mutex;
  std::condition_variable cv;
  std::deque<std::function<void()>> jobs;
  bool quit = false;
  std::vector<Slot> slots;
  std::thread thread;  // last: started only after the members it uses are constructed

  Worker(int n_slots, std::size_t pixels) : slots(static_cast<std::size_t>(n_slots)) {
    for (Slot& s : slots) s.image.assign(pixels, 0);
    thread = std::thread([this] { loop(); });
  }
  ~Worker() {
    {
      std::lock_guard<std::mutex> lock(mutex);
      quit = true;  // queued jobs are dropped; the running one finishes
    }
    cv.notify_all();
    thread.join();
  }
  Slot& slot(int frame) { return slots[static_cast<std::size_t>(frame) % slots.size()]; }
  void submit(std::function<void()> f) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      jobs.push_back(std::move(f));
    }
    cv.notify_all();
  }
  // Blocks until the job of `s` has run; rethrows its exception.
  void wait(Slot& s) {
    std::unique_lock<std::mutex> lock(mutex);
    cv.wait(lock, [&s] { return s.done; });
    if (s.error) {
      std::exception_ptr e = s.error;
      s.error = nullptr;
      s.frame = -1;
      std::rethrow_exception(e);
    }
  }
  void finish(Slot& s, std::exception_ptr error) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      s.error = error;
      s.done = true;
    }
    cv.notify_all();
  }
  void loop() {
    std::unique_lock<std::mutex> lock(mutex);
    for (;;) {
      cv.wait(lock, [this] { return !jobs.empty() || quit; });
      if (quit) return;
      std::function<void()> f = std::move(jobs.front());
      jobs.pop_front();
      lock.unlock();
      f();  // catches its own exceptions (finish())
      lock.lock();
    }
  }
};

struct ClosedLoop::RenderState {
  Camera camera;
  std::unique_ptr<Renderer> renderer;
  RenderState(const ClosedLoopConfig& c)
      : camera(c.camera_width, c.camera_height, c.camera_fov),
        renderer(std::make_unique<Renderer>(camera, Ground(c.texture, c.metres_per_texel))) {}
};

namespace {
ClosedLoopConfig validated(const ClosedLoopConfig& config) {
  config.validate();
  return config;
}
}  // namespace

ClosedLoop::ClosedLoop(const ClosedLoopConfig& config)
    : config_(validated(config)),
      steps_per_frame_(config_.steps_per_frame()),
      total_frames_(config_.total_frames()),
      heli_(config_.helicopter, config_.dt),
      imu_rng_(config_.imu.seed, 3),
      snapshot_time_(TelemetryTable::kNaN),
      z0_(config_.assumed_height),
      filter_(config_.height_filter),
      velocity_filter_(config_.velocity_filter),
      flow_px_(Eigen::Vector2d::Constant(TelemetryTable::kNaN)),
      flow_velocity_(flow_px_),
      snapshot_px_(flow_px_),
      snapshot_position_(flow_px_),
      loom_frame_(TelemetryTable::kNaN),
      scale_change_(TelemetryTable::kNaN),
      horizontal_source_(config_.horizontal_source),
      event_fired_(config_.events.size(), false),
      height_reference_(config_.initial_height),
      height_target_(config_.height_target),
      target_reached_time_(TelemetryTable::kNaN),
      yaw_reference_(config_.initial_yaw),
      position_reference_ne_(Eigen::Vector2d::Zero()) {
  const ClosedLoopConfig& c = config_;
  trim_ = heli_.trim_hover(c.initial_height, c.initial_yaw, c.wind.mean_wind_ned);
  HelicopterState state = trim_.state;
  state.position << c.initial_position_ne[0], c.initial_position_ne[1], -c.initial_height;
  state.velocity = body_to_ned(state.euler).transpose() * c.initial_velocity_ned;
  heli_.reset(state, trim_.controls);
  command_ = trim_.controls;
  imu_euler_ = state.euler;
  imu_rates_ = state.rates;
  imu_accel_ = heli_.specific_force_body();

  ControllerConfig controller = c.controller;
  if (c.controller_trim_from_model)
    controller.trim = ControllerTrim::from_model(c.helicopter, trim_, heli_.linearize(trim_));
  controller_ = CascadedController(controller, RotorLoadModel(c.helicopter));
  position_feedback_ = horizontal_source_ == HorizontalSource::Truth;
  controller_.set_position_feedback(position_feedback_);
  velocity_feedback_ = c.velocity_feedback_time <= 0.0;
  velocity_feedback_time_passed_ = velocity_feedback_;

  if (c.wind_enabled) {
    DrydenParams w = c.wind;
    if (w.height <= 0.0) w.height = c.initial_height;
    dryden_ = std::make_unique<Dryden>(w, c.dt);
  }
  vibration_ = Vibration(c.vibration, trim_.state.rotor_speed);
  frame_winds_.assign(static_cast<std::size_t>(steps_per_frame_), c.wind.mean_wind_ned);

  if (c.height_source == HeightSource::Snapshot) {
    filter_.reset(c.assumed_height, 0.0);
  } else if (c.height_source == HeightSource::Bootstrap) {
    HeightFilterParams p = c.height_filter;
    p.loom_scale_by_estimate = true;  // no Z0 before the snapshot: w = L Z with the estimate
    filter_ = SnapshotHeightFilter(p);
    filter_.reset(c.initial_height, 0.0);  // the known camera height on the ground
    integrator_.reset(c.initial_height);
  }

  if (c.camera_enabled) {
    render_ = std::make_unique<RenderState>(c);
    focal_px_ = render_->camera.focal_px();
    flow_i2a_ = std::make_unique<I2A>(c.flow);
    snapshot_i2a_ = std::make_unique<I2A>(c.snapshot);
    snapshot_tracker_ = std::make_unique<SnapshotTracker>(c.snapshot, c.snapshot_lock, c.use_similarity);
    // The two prepared images are the same computation when these settings agree; a
    // paper-mode flow reads only level 0, so with the same prefilter it also measures the
    // accurate snapshot's prepared image (one prefilter per frame, no copy).
    share_prefilter_ = c.flow.prefilter == c.snapshot.prefilter &&
                       (!c.flow.iterate || (c.snapshot.iterate && c.flow.levels == c.snapshot.levels));
    const std::size_t pixels = static_cast<std::size_t>(c.camera_width) * static_cast<std::size_t>(c.camera_height);
    image_.assign(pixels, 0);
    // A command reaches the rotor delay_steps steps after it is given, so the pose up to that
    // many steps ahead is already decided: render up to that many whole frames ahead.
    lookahead_ = c.overlap_render ? std::min(heli_.delay_steps() / steps_per_frame_, kMaxLookahead) : 0;
    if (lookahead_ > 0) worker_ = std::make_unique<Worker>(lookahead_ + 1, pixels);
  }
  wind_ahead_.assign(static_cast<std::size_t>(std::max(lookahead_, 1)),
                     std::vector<Eigen::Vector3d>(static_cast<std::size_t>(steps_per_frame_)));
  setup_telemetry();
  if (c.record_states) {
    state_history_.reserve(static_cast<std::size_t>(kNumRecorded) *
                           (static_cast<std::size_t>(total_frames_) * static_cast<std::size_t>(steps_per_frame_) + 1));
    record_state();
  }
}

ClosedLoop::~ClosedLoop() = default;

void ClosedLoop::record_state() {
  const std::size_t at = state_history_.size();
  state_history_.resize(at + static_cast<std::size_t>(kNumRecorded));
  heli_.record(state_history_.data() + at);
}

void ClosedLoop::setup_telemetry() {
  cid_.t = cam_.add("t");
  cid_.position = cam_.add("position", 3);
  cid_.velocity = cam_.add("velocity", 3);
  cid_.euler = cam_.add("euler", 3);
  cid_.rates = cam_.add("rates", 3);
  cid_.camera_position = cam_.add("camera_position", 3);
  cid_.flow_px = cam_.add("flow_px", 2);
  cid_.flow_velocity = cam_.add("flow_velocity", 2);
  cid_.flow_valid = cam_.add("flow_valid");
  cid_.velocity_estimate = cam_.add("velocity_estimate", 2);
  cid_.snapshot_px = cam_.add("snapshot_displacement_px", 2);
  cid_.snapshot_position = cam_.add("snapshot_position", 2);
  cid_.snapshot_valid = cam_.add("snapshot_valid");
  cid_.snapshot_count = cam_.add("snapshot_count");
  cid_.snapshot_correlation = cam_.add("snapshot_correlation");
  cid_.snapshot_lock = cam_.add("snapshot_lock");
  cid_.frame_dropped = cam_.add("frame_dropped");
  cid_.height_estimate = cam_.add("height_estimate");
  cid_.vertical_velocity_estimate = cam_.add("vertical_velocity_estimate");
  cid_.loom = cam_.add("loom");
  cid_.scale_change = cam_.add("scale_change");
  cid_.integrated_height = cam_.add("integrated_height");
  cid_.scale_height = cam_.add("scale_height");
  cid_.rotor_speed = cam_.add("rotor_speed");
  cid_.attitude_command = cam_.add("attitude_command", 2);
  cid_.command = cam_.add("command", 4);
  cid_.wind = cam_.add("wind", 3);
  cid_.height_reference = cam_.add("height_reference");
  cid_.position_feedback = cam_.add("position_feedback");
  cid_.velocity_feedback = cam_.add("velocity_feedback");
  cam_.reserve(static_cast<std::size_t>(total_frames_));

  if (!config_.record_dynamics) return;
  did_.t = dyn_.add("dyn_t");
  did_.position = dyn_.add("dyn_position", 3);
  did_.velocity = dyn_.add("dyn_velocity", 3);
  did_.euler = dyn_.add("dyn_euler", 3);
  did_.rates = dyn_.add("dyn_rates", 3);
  did_.flapping = dyn_.add("dyn_flapping", 2);
  did_.rotor_speed = dyn_.add("dyn_rotor_speed");
  did_.tail_thrust = dyn_.add("dyn_tail_thrust");
  did_.command = dyn_.add("dyn_command", 4);
  did_.servo = dyn_.add("dyn_servo", 4);
  did_.wind = dyn_.add("dyn_wind", 3);
  did_.specific_force = dyn_.add("dyn_specific_force", 3);
  did_.height_estimate = dyn_.add("dyn_height_estimate");
  did_.vertical_velocity_estimate = dyn_.add("dyn_vertical_velocity_estimate");
  dyn_.reserve(static_cast<std::size_t>(total_frames_) * static_cast<std::size_t>(steps_per_frame_));
}

double ClosedLoop::time() const { return static_cast<double>(frame_) / config_.frame_rate; }

bool ClosedLoop::finished() const { return diverged_ || frame_ >= total_frames_; }

void ClosedLoop::set_position_feedback(bool on) {
  if (on != position_feedback_) controller_.set_position_feedback(on);
  position_feedback_ = on;
}

void ClosedLoop::set_height_target(double height) {
  require_positive(height, "height target");
  height_target_ = height;
  target_reached_time_ = TelemetryTable::kNaN;
}

void ClosedLoop::stop(const std::string& why) {
  status_ = why;
  diverged_ = true;
}

int ClosedLoop::run(int n_frames) {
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
  if (!diverged_ && frame_ >= total_frames_) status_ = "ok";
  timing_.wall += seconds_since(start);
  return done;
}

void ClosedLoop::render_pose(const Helicopter& heli, std::uint8_t* out, double t) {
  const HelicopterState s = heli.state();
  Eigen::Vector3d camera = s.position;
  if (config_.vibration_enabled) camera += body_to_ned(s.euler) * vibration_.offset_body(t);
  render_->renderer->render(camera, s.euler, out);
}

void ClosedLoop::draw_winds(int frame, std::vector<Eigen::Vector3d>& winds) {
  const Eigen::Index series_rows = config_.wind_series.rows();
  for (int s = 0; s < steps_per_frame_; ++s) {
    Eigen::Vector3d& w = winds[static_cast<std::size_t>(s)];
    w = config_.wind.mean_wind_ned + (dryden_ ? dryden_->step() : Eigen::Vector3d::Zero());
    if (series_rows == 1) {
      w += config_.wind_series.row(0).transpose();
    } else if (series_rows > 1) {
      w += config_.wind_series.row(static_cast<Eigen::Index>(frame) * steps_per_frame_ + s).transpose();
    }
  }
}

void ClosedLoop::submit_render(int frame) {
  Worker::Slot& slot = worker_->slot(frame);
  slot.frame = frame;
  slot.done = false;
  slot.rendered = false;
  slot.error = nullptr;
  // The helicopter now (t_k), advanced with any finite command over the frames up to `frame`
  // on its own winds: the commands given meanwhile reach the rotor only later.
  auto predictor = std::make_shared<Helicopter>(heli_);
  std::vector<Eigen::Vector3d> winds;
  winds.reserve(static_cast<std::size_t>((frame - frame_) * steps_per_frame_));
  for (int f = frame_; f < frame; ++f) {
    const std::vector<Eigen::Vector3d>& w = wind_ahead_[static_cast<std::size_t>(f) % wind_ahead_.size()];
    winds.insert(winds.end(), w.begin(), w.end());
  }
  const Controls fill = command_;
  const double t = static_cast<double>(frame) / config_.frame_rate;
  worker_->submit([this, &slot, predictor, winds = std::move(winds), fill, t] {
    std::exception_ptr error;
    try {
      const Clock::time_point p0 = Clock::now();
      for (const Eigen::Vector3d& w : winds) predictor->step(fill, w);
      const Clock::time_point r0 = Clock::now();
      slot.predict_time = std::chrono::duration<double>(r0 - p0).count();
      slot.predicted = predictor->state_vector();
      if (predictor->state_is_finite() && -predictor->state().position[2] > 0.0) {
        render_pose(*predictor, slot.image.data(), t);
        slot.rendered = true;
      }
      slot.render_time = seconds_since(r0);
    } catch (...) {
      error = std::current_exception();
    }
    worker_->finish(slot, error);
  });
}

void ClosedLoop::process_frame() {
  const double t = time();
  const bool camera = config_.camera_enabled;

  // The wind does not depend on the state: the series is drawn frame by frame in order (the
  // same stream with or without the overlap), as far ahead as the frames rendered ahead need.
  const int wind_end = std::min(frame_ + std::max(lookahead_, 1), total_frames_);
  for (; winds_drawn_ < wind_end; ++winds_drawn_)
    draw_winds(winds_drawn_, wind_ahead_[static_cast<std::size_t>(winds_drawn_) % wind_ahead_.size()]);
  frame_winds_ = wind_ahead_[static_cast<std::size_t>(frame_) % wind_ahead_.size()];

  // Overlap: queue the frames up to lookahead_ ahead not queued yet (in steady state one, the
  // frame lookahead_ ahead), rendered from copies of the helicopter on the worker thread while
  // this thread runs the vision and the dynamics of this frame.
  Clock::time_point t0 = Clock::now();
  if (worker_) {
    const int last = std::min(frame_ + lookahead_, total_frames_ - 1);
    for (int m = std::max(next_render_frame_, frame_ + 1); m <= last; ++m) submit_render(m);
    next_render_frame_ = std::max(next_render_frame_, last + 1);
  }

  // This frame's image: rendered ahead if its predicted state is the real one bit for bit
  // (always, unless the delay is shorter than assumed), else now.
  if (camera) {
    bool ready = false;
    if (worker_) {
      Worker::Slot& slot = worker_->slot(frame_);
      if (slot.frame == frame_) {
        const Clock::time_point w0 = Clock::now();
        worker_->wait(slot);
        timing_.render_wait += seconds_since(w0);
        timing_.render += slot.render_time;
        timing_.predict += slot.predict_time;
        if (slot.rendered && slot.predicted == heli_.state_vector()) {
          std::swap(image_, slot.image);
          ready = true;
        }
        slot.frame = -1;
      }
    }
    if (!ready) {
      t0 = Clock::now();
      render_pose(heli_, image_.data(), t);
      timing_.render += seconds_since(t0);
      ++timing_.serial_renders;
    }
  }

  Eigen::Vector3d frame_euler = imu_euler_;
  if (camera) {
    t0 = Clock::now();
    current_ = snapshot_i2a_->prepare(image_.data(), config_.camera_height, config_.camera_width);
    if (!share_prefilter_) {
      current_flow_ = flow_i2a_->prepare(image_.data(), config_.camera_height, config_.camera_width);
    }
    timing_.vision += seconds_since(t0);
  }
  fire_events(t);
  if (camera && !frame_dropped_) {
    vision_and_estimators(t);
  } else if (camera) {
    // A dropped frame: no measurement at all (the estimators run on the IMU alone). The first
    // delivered frame after has no flow either: its pair with the last delivered frame spans
    // the dropout, not one frame interval, and would read as a velocity spike.
    has_previous_ = false;
    flow_valid_ = snapshot_valid_ = false;
    flow_px_.setConstant(TelemetryTable::kNaN);
    snapshot_px_.setConstant(TelemetryTable::kNaN);
    snapshot_position_.setConstant(TelemetryTable::kNaN);
    flow_velocity_.setConstant(TelemetryTable::kNaN);
    snapshot_correlation_ = scale_change_ = loom_frame_ = TelemetryTable::kNaN;
  }
  t0 = Clock::now();
  outer_loop(t);
  record_camera(t);
  timing_.other += seconds_since(t0);
  frame_euler = imu_euler_;
  t0 = Clock::now();
  step_dynamics(t);
  timing_.dynamics += seconds_since(t0);

  if (camera && !frame_dropped_) {
    if (share_prefilter_) {
      std::swap(previous_, current_);
    } else {
      std::swap(previous_flow_, current_flow_);
    }
    has_previous_ = true;
    previous_euler_ = frame_euler;
  }
  ++frame_;
  ++timing_.frames;
}

void ClosedLoop::fire_events(double t) {
  const double eps = 1e-9;
  for (std::size_t i = 0; i < config_.events.size(); ++i) {
    const Event& e = config_.events[i];
    if (event_fired_[i] || t + eps < e.time) continue;
    event_fired_[i] = true;
    switch (e.kind) {
      case EventKind::TakeSnapshot: snapshot_requested_ = true; break;
      case EventKind::PositionFeedback: set_position_feedback(e.value != 0.0); break;
      case EventKind::VelocityFeedback: velocity_feedback_ = e.value != 0.0; break;
      case EventKind::HorizontalSource:
        horizontal_source_ = e.value != 0.0 ? HorizontalSource::Vision : HorizontalSource::Truth;
        if (horizontal_source_ == HorizontalSource::Truth) set_position_feedback(true);  // truth: always a position
        break;
      case EventKind::HeightReference: set_height_target(e.value); break;
      case EventKind::YawReference: yaw_reference_ = e.value; break;
      case EventKind::CameraDropout: dropout_until_ = std::max(dropout_until_, e.time + e.value); break;
    }
  }
  frame_dropped_ = config_.camera_enabled && t + eps < dropout_until_;
  // velocity_feedback_time switches the damping on once, at the first frame at or after it
  // (a time between frames waits for the next one); an event may turn it off again later.
  if (!velocity_feedback_time_passed_ && t + eps >= config_.velocity_feedback_time) {
    velocity_feedback_time_passed_ = true;
    velocity_feedback_ = true;
  }

  if (!has_snapshot_ && config_.camera_enabled && !frame_dropped_) {
    bool trigger = snapshot_requested_;
    switch (config_.snapshot_trigger) {
      case SnapshotTrigger::Never: break;
      case SnapshotTrigger::Time: trigger |= t + eps >= config_.snapshot_time; break;
      case SnapshotTrigger::SpeedBelow:
        trigger |= t + eps >= config_.snapshot_time && flow_valid_ && flow_velocity_.norm() < config_.snapshot_threshold;
        break;
      case SnapshotTrigger::TakeoffComplete:
        trigger |= std::isfinite(target_reached_time_) && t + eps >= target_reached_time_ + config_.snapshot_delay;
        break;
    }
    if (trigger) take_snapshot_now(t);
  }
  if (!frame_dropped_) snapshot_requested_ = false;  // a request waits for a delivered frame
}

void ClosedLoop::take_snapshot_now(double t) {
  snapshot_tracker_->capture(current_);
  last_scale_change_ = 0.0;
  has_snapshot_ = true;
  snapshot_time_ = t;
  snapshot_euler_ = imu_euler_;
  snapshot_offset_ne_.setZero();
  last_trusted_position_.setZero();
  last_trusted_time_ = t;
  snapshot_count_ = 1;
  position_reference_ne_.setZero();  // hold the snapshot point: the estimate is relative to it
  if (config_.height_source == HeightSource::Bootstrap) {
    // The integrated height becomes the scale from now on (paper section 7).
    z0_ = integrator_.height();
    const double climb = filter_.climb_rate();
    filter_ = SnapshotHeightFilter(config_.height_filter);
    filter_.reset(z0_, climb);
  }
  if (config_.position_feedback_after_snapshot) set_position_feedback(true);
}

double ClosedLoop::scale_height() const {
  const bool estimate = config_.scale_mode == ScaleMode::Estimate ||
                        (config_.height_source == HeightSource::Bootstrap && !has_snapshot_);
  switch (config_.height_source) {
    case HeightSource::Truth: return estimate ? -heli_.state_vector()[kZ] : config_.assumed_height;
    case HeightSource::Snapshot:
    case HeightSource::Bootstrap: return estimate ? filter_.height() : z0_;
  }
  return config_.assumed_height;
}

void ClosedLoop::vision_and_estimators(double t) {
  const Clock::time_point t0 = Clock::now();
  const double f = focal_px_;
  const double fps = config_.frame_rate;
  const bool need_loom = config_.height_source != HeightSource::Truth;
  const Eigen::Vector3d euler = imu_euler_;

  // Frame-to-frame flow (and loom when a vision height needs it).
  if (flow_px_.allFinite()) previous_flow_px_ = flow_px_;
  flow_valid_ = false;
  flow_px_.setConstant(TelemetryTable::kNaN);
  loom_frame_ = TelemetryTable::kNaN;
  if (has_previous_) {
    const PreparedImage& prev = share_prefilter_ ? previous_ : previous_flow_;
    const PreparedImage& cur = share_prefilter_ ? current_ : current_flow_;
    if (need_loom && config_.flow_similarity) {
      const Similarity sim = flow_i2a_->similarity(prev, cur, previous_flow_px_);
      if (sim.valid) {
        flow_px_ << sim.dx, sim.dy;
        loom_frame_ = -sim.scale;
      }
    } else if (need_loom) {
      const FlowField field = flow_i2a_->flow_field(prev, cur);
      flow_px_ = mean_flow(field);
      loom_frame_ = loom(field);
    } else {
      const Translation tr = flow_i2a_->translation(prev, cur, flow_px_.allFinite() ? flow_px_ : Eigen::Vector2d::Zero());
      if (tr.valid) flow_px_ << tr.dx, tr.dy;
    }
    flow_valid_ = flow_px_.allFinite();
    if (flow_valid_ && config_.derotate) flow_px_ -= attitude_shift_px(euler, previous_euler_, f);
  }

  // Displacement (and scale change) against the snapshot, warm-started from the last one.
  snapshot_valid_ = false;
  snapshot_px_.setConstant(TelemetryTable::kNaN);
  scale_change_ = TelemetryTable::kNaN;
  snapshot_correlation_ = TelemetryTable::kNaN;
  if (has_snapshot_) {
    // Tracked from the last trusted match (a similarity also from its scale and rotation, so
    // that height swings far beyond the cold-start capture range are followed), checked by
    // the correlation of the registered overlap, re-acquired from zero when the check fails.
    // (Translation mode: the check assumes the last frame's scale change and the image
    // rotation of the heading change since the snapshot, -dpsi.)
    const SnapshotMatch match =
        snapshot_tracker_->match(current_, last_scale_change_, -(euler[2] - snapshot_euler_[2]));
    snapshot_correlation_ = match.correlation;
    snapshot_lock_ = match.state;
    if (match.valid()) {
      snapshot_px_ << match.fit.dx, match.fit.dy;
      if (config_.use_similarity) {
        scale_change_ = match.fit.scale;
      } else if (need_loom) {
        const FlowField field = snapshot_i2a_->flow_field(snapshot_tracker_->reference(), current_);
        scale_change_ = scale_change(field);
      }
    }
    snapshot_valid_ = snapshot_px_.allFinite();
    if (snapshot_valid_ && config_.derotate) snapshot_px_ -= attitude_shift_px(euler, snapshot_euler_, f);
    if (std::isfinite(scale_change_) && scale_change_ > -0.5) last_scale_change_ = scale_change_;
  }
  timing_.vision += seconds_since(t0);

  // Height estimators: the camera-rate corrections (eq 13-15, bootstrap integration).
  if (config_.height_source == HeightSource::Bootstrap && !has_snapshot_) {
    if (std::isfinite(loom_frame_) && loom_frame_ < 1.0) {
      integrator_.update(loom_frame_);
      filter_.correct_climb_rate(loom_frame_ * fps);
      filter_.correct_height(integrator_.height());
    }
  } else if (config_.height_source != HeightSource::Truth) {
    if (std::isfinite(loom_frame_)) filter_.correct_climb_rate(loom_frame_ * fps);
    if (std::isfinite(scale_change_) && scale_change_ > -1.0)
      filter_.correct_height(SnapshotHeightFilter::range_from_scale_change(z0_, scale_change_));
  }

  // Angles to metres: content (+cols, +rows) = (-f dy_b / h, +f dx_b / h), then yaw to NED.
  const double h = scale_height();
  const double cpsi = std::cos(euler[2]), spsi = std::sin(euler[2]);
  auto to_ned = [&](const Eigen::Vector2d& px) {
    const double xb = px[1] * h / f, yb = -px[0] * h / f;
    return Eigen::Vector2d(cpsi * xb - spsi * yb, spsi * xb + cpsi * yb);
  };
  flow_velocity_ = flow_valid_ ? Eigen::Vector2d(to_ned(flow_px_) * fps) : Eigen::Vector2d::Constant(TelemetryTable::kNaN);
  if (config_.velocity_filter.enabled() && flow_valid_) velocity_filter_.correct(flow_velocity_);
  snapshot_position_ = snapshot_valid_ ? Eigen::Vector2d(snapshot_offset_ne_ + to_ned(snapshot_px_))
                                       : Eigen::Vector2d::Constant(TelemetryTable::kNaN);

  // Re-take the snapshot before the overlap runs low: this frame becomes the reference, the
  // estimate so far its offset (and, with a vision height, the height estimate its Z0).
  const bool displaced = config_.resnapshot_px > 0.0 && snapshot_px_.norm() > config_.resnapshot_px;
  const bool scaled = config_.resnapshot_scale > 0.0 && std::isfinite(scale_change_) &&
                      std::abs(scale_change_) > config_.resnapshot_scale;
  if (snapshot_valid_) {
    last_trusted_position_ = snapshot_position_;
    last_trusted_time_ = t;
  }
  if (snapshot_valid_ && (displaced || scaled)) {
    retake_snapshot(snapshot_position_, euler);
  } else if (has_snapshot_ && !snapshot_valid_ &&
             config_.snapshot_lost_action == SnapshotLostAction::Resnapshot) {
    // Lost: this frame becomes the snapshot, offset by the last trusted estimate carried on by
    // the velocity estimate since (this frame's estimate stays missing; the next one is new).
    const Eigen::Vector2d v = velocity_estimate();
    const Eigen::Vector2d carried = v.allFinite() ? Eigen::Vector2d(last_trusted_position_ + v * (t - last_trusted_time_))
                                                  : last_trusted_position_;
    retake_snapshot(carried, euler);
    last_trusted_position_ = carried;
    last_trusted_time_ = t;
  }
}

void ClosedLoop::retake_snapshot(const Eigen::Vector2d& offset_ne, const Eigen::Vector3d& euler) {
  snapshot_offset_ne_ = offset_ne;
  snapshot_tracker_->capture(current_);
  last_scale_change_ = 0.0;
  snapshot_euler_ = euler;
  ++snapshot_count_;
  if (config_.height_source != HeightSource::Truth) {
    filter_.reset(filter_.height(), filter_.climb_rate());
    // The new Z0: this frame's measured range against the old snapshot when there is one, not
    // the filtered estimate: the filter lags the measurement while climbing, and a lag taken as
    // Z0 stays in every later estimate (re-takes then add up the lags of a gusty climb).
    const bool measured = std::isfinite(scale_change_) && scale_change_ > -1.0;
    z0_ = measured ? SnapshotHeightFilter::range_from_scale_change(z0_, scale_change_) : filter_.height();
  }
}

Eigen::Vector2d ClosedLoop::velocity_estimate() const {
  if (config_.velocity_filter.enabled() && velocity_filter_.initialised()) return velocity_filter_.velocity();
  return flow_velocity_;
}

void ClosedLoop::outer_loop(double t) {
  (void)t;
  const double dt_frame = 1.0 / config_.frame_rate;
  const Eigen::Vector3d euler = imu_euler_;
  if (horizontal_source_ == HorizontalSource::Truth) {
    const ContinuousState x = heli_.state_vector();
    const Eigen::Vector3d v = body_to_ned(x.segment<3>(kPhi)) * x.segment<3>(kU);
    // Position feedback as set (on unless an event turned it off: velocity-only hold).
    if (controller_.position_feedback() != position_feedback_) controller_.set_position_feedback(position_feedback_);
    controller_.update_outer(position_reference_ne_ - Eigen::Vector2d(x[kX], x[kY]), v.head<2>(), euler[2], dt_frame);
    return;
  }
  // The velocity the outer loop damps with: the IMU-aided filter once it has a flow
  // measurement, else this frame's flow.
  const bool filtered = config_.velocity_filter.enabled() && velocity_filter_.initialised();
  if (!velocity_feedback_ || !(flow_valid_ || filtered)) {
    if (!velocity_feedback_) controller_.set_attitude_command(AttitudeCommand{controller_.config().trim.roll,
                                                                              controller_.config().trim.pitch});
    return;  // no measurement: hold the last command
  }
  const bool use_position = position_feedback_ && snapshot_valid_;
  if (use_position != controller_.position_feedback()) controller_.set_position_feedback(use_position);
  const Eigen::Vector2d error = use_position ? Eigen::Vector2d(-snapshot_position_) : Eigen::Vector2d::Zero();
  controller_.update_outer(error, velocity_estimate(), euler[2], dt_frame);
}

void ClosedLoop::record_camera(double t) {
  const ContinuousState x = heli_.state_vector();
  const Eigen::Vector3d euler = x.segment<3>(kPhi);
  const Eigen::Matrix3d R = body_to_ned(euler);
  cam_.new_row();
  cam_.set(cid_.t, t);
  cam_.set_vector(cid_.position, x.segment<3>(kX));
  cam_.set_vector(cid_.velocity, R * x.segment<3>(kU));
  cam_.set_vector(cid_.euler, euler);
  cam_.set_vector(cid_.rates, x.segment<3>(kP));
  if (config_.camera_enabled) {
    Eigen::Vector3d camera = x.segment<3>(kX);
    if (config_.vibration_enabled) camera += R * vibration_.offset_body(t);
    cam_.set_vector(cid_.camera_position, camera);
  }
  cam_.set_vector(cid_.flow_px, flow_px_);
  cam_.set_vector(cid_.flow_velocity, flow_velocity_);
  cam_.set_vector(cid_.velocity_estimate, velocity_estimate());
  cam_.set(cid_.flow_valid, flow_valid_ ? 1.0 : 0.0);
  cam_.set_vector(cid_.snapshot_px, snapshot_px_);
  cam_.set_vector(cid_.snapshot_position, snapshot_position_);
  cam_.set(cid_.snapshot_valid, snapshot_valid_ ? 1.0 : 0.0);
  cam_.set(cid_.snapshot_count, snapshot_count_);
  cam_.set(cid_.snapshot_correlation, snapshot_correlation_);
  cam_.set(cid_.snapshot_lock, has_snapshot_ && !frame_dropped_ ? static_cast<double>(snapshot_lock_)
                                                                 : TelemetryTable::kNaN);
  cam_.set(cid_.frame_dropped, frame_dropped_ ? 1.0 : 0.0);
  if (config_.height_source != HeightSource::Truth) {
    cam_.set(cid_.height_estimate, filter_.height());
    cam_.set(cid_.vertical_velocity_estimate, filter_.climb_rate());
  }
  cam_.set(cid_.loom, loom_frame_ * config_.frame_rate);
  cam_.set(cid_.scale_change, scale_change_);
  if (config_.height_source == HeightSource::Bootstrap) cam_.set(cid_.integrated_height, integrator_.height());
  if (config_.camera_enabled) cam_.set(cid_.scale_height, scale_height());
  cam_.set(cid_.rotor_speed, x[kOmega]);
  const AttitudeCommand& a = controller_.attitude_command();
  cam_.set_vector(cid_.attitude_command, Eigen::Vector2d(a.roll, a.pitch));
  cam_.set_vector(cid_.command, command_.vector());
  cam_.set_vector(cid_.wind, frame_winds_[0]);
  cam_.set(cid_.height_reference, height_reference_);
  cam_.set(cid_.position_feedback, position_feedback_ ? 1.0 : 0.0);
  cam_.set(cid_.velocity_feedback, velocity_feedback_ ? 1.0 : 0.0);
}

bool ClosedLoop::step_dynamics(double t_frame) {
  const ClosedLoopConfig& c = config_;
  const ImuParams& imu = c.imu;
  const double dt = c.dt;
  for (int s = 0; s < steps_per_frame_; ++s) {
    const double t = t_frame + static_cast<double>(s) * dt;
    const ContinuousState x = heli_.state_vector();
    const Eigen::Vector3d euler = x.segment<3>(kPhi);
    const Eigen::Matrix3d R = body_to_ned(euler);
    // The accelerometer costs a rotor evaluation: only when the height filter, the gust
    // feedforward or the telemetry reads it (the noise below is drawn regardless, so the
    // stream stays the same).
    const GustFeedforward& gust = c.controller.gust;
    const bool use_velocity_filter = c.velocity_filter.enabled() && horizontal_source_ == HorizontalSource::Vision;
    const bool need_force = c.height_source != HeightSource::Truth || gust.yaw || gust.height || use_velocity_filter ||
                            c.record_dynamics;
    // In this step's wind: the last step's would lag the air by one sample and, at t = 0, see
    // calm air and then a step to the first gust.
    const Eigen::Vector3d& wind = frame_winds_[static_cast<std::size_t>(s)];
    const Eigen::Vector3d force = need_force ? heli_.specific_force_body(wind) : Eigen::Vector3d::Zero();

    // IMU: truth plus bias plus white noise (drawn only when asked for).
    imu_euler_ = euler + imu.attitude_bias;
    imu_rates_ = x.segment<3>(kP) + imu.gyro_bias;
    imu_accel_ = force + imu.accel_bias;
    if (imu.attitude_noise > 0.0)
      for (int i = 0; i < 3; ++i) imu_euler_[i] += imu.attitude_noise * imu_rng_.normal();
    if (imu.gyro_noise > 0.0)
      for (int i = 0; i < 3; ++i) imu_rates_[i] += imu.gyro_noise * imu_rng_.normal();
    if (imu.accel_noise > 0.0)
      for (int i = 0; i < 3; ++i) imu_accel_[i] += imu.accel_noise * imu_rng_.normal();

    // Height reference ramp.
    if (c.climb_rate > 0.0) {
      const double step = c.climb_rate * dt;
      const double gap = height_target_ - height_reference_;
      height_reference_ = std::abs(gap) <= step ? height_target_ : height_reference_ + std::copysign(step, gap);
    } else {
      height_reference_ = height_target_;
    }
    if (height_reference_ == height_target_ && !std::isfinite(target_reached_time_)) target_reached_time_ = t;

    double height, climb;
    if (c.height_source == HeightSource::Truth) {
      height = -x[kZ];
      climb = -(R * x.segment<3>(kU))[2];
    } else {
      height = filter_.height();
      climb = filter_.climb_rate();
    }
    const double yaw_error = yaw_reference_ - imu_euler_[2];
    // The rotor speed is the ESC governor's reading (truth): the gust feedforward's C_T needs it.
    controller_.observe_rotor_load(imu_accel_[2], x[kOmega], climb, dt);
    command_ = controller_.update_inner(imu_euler_, imu_rates_, height_reference_ - height, climb, yaw_error, dt);

    if (c.record_dynamics) {
      dyn_.new_row();
      dyn_.set(did_.t, t);
      dyn_.set_vector(did_.position, x.segment<3>(kX));
      dyn_.set_vector(did_.velocity, R * x.segment<3>(kU));
      dyn_.set_vector(did_.euler, euler);
      dyn_.set_vector(did_.rates, x.segment<3>(kP));
      dyn_.set_vector(did_.flapping, Eigen::Vector2d(x[kFlapA], x[kFlapB]));
      dyn_.set(did_.rotor_speed, x[kOmega]);
      dyn_.set(did_.tail_thrust, x[kTail]);
      dyn_.set_vector(did_.command, command_.vector());
      dyn_.set_vector(did_.servo, heli_.state().servo.vector());
      dyn_.set_vector(did_.wind, wind);
      dyn_.set_vector(did_.specific_force, force);
      if (c.height_source != HeightSource::Truth) {
        dyn_.set(did_.height_estimate, filter_.height());
        dyn_.set(did_.vertical_velocity_estimate, filter_.climb_rate());
      }
    }

    // Eq 11-12 and the flow-velocity filter's prediction, with the accelerometer rotated to NED
    // by the IMU attitude.
    if (c.height_source != HeightSource::Truth || use_velocity_filter) {
      const Eigen::Vector3d accel_ned = body_to_ned(imu_euler_) * imu_accel_;
      if (c.height_source != HeightSource::Truth) filter_.predict(accel_ned[2], dt);
      if (use_velocity_filter) velocity_filter_.predict(accel_ned.head<2>(), dt);
    }

    const bool finite = heli_.step(command_, wind);
    ++steps_done_;
    if (c.record_states) record_state();
    const double t_end = t + dt;
    if (!finite) {
      stop("non-finite state at t = " + format_time(t_end) + " s");
      return false;
    }
    const ContinuousState y = heli_.state_vector();
    const bool grounded = -y[kZ] < c.min_height;
    const bool tilted = std::abs(y[kPhi]) > c.max_attitude || std::abs(y[kTheta]) > c.max_attitude;
    const double dx = y[kX] - c.initial_position_ne[0], dy = y[kY] - c.initial_position_ne[1];
    const bool away = dx * dx + dy * dy > c.max_distance * c.max_distance;
    if (!(grounded || tilted || away)) continue;  // the common case: no message to build
    std::ostringstream why;
    if (grounded) {
      why << "ground contact at t = " << format_time(t_end) << " s (height " << -y[kZ] << " m)";
    } else if (tilted) {
      why << "attitude limit exceeded at t = " << format_time(t_end) << " s (roll " << y[kPhi] * 57.29577951308232
          << " deg, pitch " << y[kTheta] * 57.29577951308232 << " deg, limit " << c.max_attitude * 57.29577951308232
          << " deg)";
    } else {
      why << "fly-away at t = " << format_time(t_end) << " s (more than " << c.max_distance << " m from the start)";
    }
    stop(why.str());
    return false;
  }
  return true;
}

}  // namespace snaphover
