// Bindings of cpp/sim/ (the closed loop) and of the vision height estimators in
// cpp/control/estimators.hpp. Types only: no logic here.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cstring>
#include <memory>
#include <type_traits>
#include <variant>
#include <vector>

#include "bindings/bindings.hpp"
#include "common/check.hpp"
#include "control/estimators.hpp"
#include "sim/closed_loop.hpp"
#include "sim/telemetry_budget.hpp"

namespace py = pybind11;

namespace snaphover::bindings {
namespace {

void bind_estimators(py::module_& m) {
  py::class_<HeightFilterParams>(m, "HeightFilterParams",
                                 "Settings of the 3D snapshot height filter (SPEC eq 11-15).")
      .def(py::init<>())
      .def(py::init([](double alpha, double beta, bool loom_scale_by_estimate) {
             HeightFilterParams p;
             p.alpha = alpha;
             p.beta = beta;
             p.loom_scale_by_estimate = loom_scale_by_estimate;
             p.validate();
             return p;
           }),
           py::arg("alpha") = HeightFilterParams{}.alpha, py::arg("beta") = HeightFilterParams{}.beta,
           py::arg("loom_scale_by_estimate") = HeightFilterParams{}.loom_scale_by_estimate)
      .def_readwrite("alpha", &HeightFilterParams::alpha, "eq 14 weight of the loom climb rate")
      .def_readwrite("beta", &HeightFilterParams::beta, "eq 15 weight of the snapshot range")
      .def_readwrite("loom_scale_by_estimate", &HeightFilterParams::loom_scale_by_estimate,
                     "scale the loom by the current height estimate instead of Z0")
      .def("validate", &HeightFilterParams::validate)
      .def("__repr__", [](const HeightFilterParams& p) {
        return "HeightFilterParams(alpha=" + std::to_string(p.alpha) + ", beta=" + std::to_string(p.beta) + ")";
      });

  py::class_<VelocityFilterParams>(m, "VelocityFilterParams",
                                   "IMU-aided optic-flow velocity for the outer loop (beyond the paper): the "
                                   "accelerometer's horizontal acceleration integrated at the IMU rate, pulled "
                                   "towards the flow velocity by `gain` each frame (0: off, the raw flow).")
      .def(py::init([](double gain) {
             VelocityFilterParams p;
             p.gain = gain;
             p.validate();
             return p;
           }),
           py::arg("gain") = VelocityFilterParams{}.gain)
      .def_readwrite("gain", &VelocityFilterParams::gain, "per-frame weight of the flow velocity, [0, 1]; 0: off")
      .def("validate", &VelocityFilterParams::validate)
      .def("__repr__", [](const VelocityFilterParams& p) { return "VelocityFilterParams(gain=" + std::to_string(p.gain) + ")"; });

  py::class_<FlowVelocityFilter>(m, "FlowVelocityFilter",
                                 "Horizontal velocity (NED north, east; m/s) from the accelerometer and the "
                                 "optic-flow velocity (control/estimators.hpp).")
      .def(py::init<const VelocityFilterParams&>(), py::arg("params") = VelocityFilterParams{})
      .def("reset", &FlowVelocityFilter::reset)
      .def("predict", &FlowVelocityFilter::predict, py::arg("acceleration_ne"), py::arg("dt"),
           "One IMU step with the horizontal NED acceleration (m/s^2).")
      .def("correct", &FlowVelocityFilter::correct, py::arg("flow_velocity_ne"),
           "One frame with the flow velocity, the mean velocity since the last frame (m/s).")
      .def_property_readonly("velocity", &FlowVelocityFilter::velocity)
      .def_property_readonly("initialised", &FlowVelocityFilter::initialised);

  py::class_<SnapshotHeightFilter>(m, "SnapshotHeightFilter",
                                   "Height Z (m, up) and climb rate w (m/s, up) from the vertical "
                                   "accelerometer, frame-to-frame loom and the snapshot scale change "
                                   "(SPEC eq 11-15).")
      .def(py::init<const HeightFilterParams&, double>(), py::arg("params") = HeightFilterParams{},
           py::arg("gravity") = kStandardGravity, "gravity: the vehicle's, m/s^2")
      .def_property_readonly("gravity", &SnapshotHeightFilter::gravity, "the vehicle's gravity, m/s^2")
      .def("reset", &SnapshotHeightFilter::reset, py::arg("z0"), py::arg("climb_rate") = 0.0,
           "Start at the snapshot with the scale height z0 (m).")
      .def("predict", &SnapshotHeightFilter::predict, py::arg("specific_force_down"), py::arg("dt"),
           "Eq 11-12: one IMU step with the NED-down specific force (m/s^2, -g at rest).")
      .def("correct_climb_rate", &SnapshotHeightFilter::correct_climb_rate, py::arg("loom_per_second"),
           "Eq 14 with the frame-to-frame loom (1/s, > 0 climbing).")
      .def("correct_height", &SnapshotHeightFilter::correct_height, py::arg("range"),
           "Eq 15 with a range measurement (m).")
      .def_static("range_from_scale_change", &SnapshotHeightFilter::range_from_scale_change,
                  py::arg("z0"), py::arg("scale_change"),
                  "Eq 13: z0 / (1 + s) for an image scaled by (1 + s) against the snapshot.")
      .def_property_readonly("height", &SnapshotHeightFilter::height)
      .def_property_readonly("climb_rate", &SnapshotHeightFilter::climb_rate)
      .def_property_readonly("z0", &SnapshotHeightFilter::z0)
      .def_property_readonly("initialised", &SnapshotHeightFilter::initialised)
      .def_property_readonly("params", &SnapshotHeightFilter::params);

  py::class_<LoomHeightIntegrator>(m, "LoomHeightIntegrator",
                                   "Bootstrapped take-off: height integrated from frame-to-frame loom.")
      .def(py::init<double>(), py::arg("initial_height") = LoomHeightIntegrator{}.height())
      .def("reset", &LoomHeightIntegrator::reset, py::arg("initial_height"))
      .def("update", &LoomHeightIntegrator::update, py::arg("loom_per_frame"),
           "One frame: h <- h / (1 - L_frame); returns the new height (m).")
      .def_property_readonly("height", &LoomHeightIntegrator::height)
      .def_property_readonly("frames", &LoomHeightIntegrator::frames);
}

// Each shared channel as a read-only array of its element type, shaped (rows, *channel shape),
// over the table's own rows (no copy): the array keeps them alive (a capsule owning the share),
// so it outlives the loop, and the loop appending on does not change it.
void shared_to_dict(const std::vector<TelemetryTable::SharedChannel>& channels, py::dict& out) {
  using Owner = std::shared_ptr<const TelemetryTable::Channel>;
  for (const auto& c : channels) {
    std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(c.rows)};
    shape.insert(shape.end(), c.owner->shape.begin(), c.owner->shape.end());
    py::capsule base(new Owner(c.owner), [](void* owner) { delete static_cast<Owner*>(owner); });
    py::array a = std::visit(
        [&](const auto& values) -> py::array {
          using T = typename std::decay_t<decltype(values)>::value_type;
          return py::array_t<T>(shape, static_cast<const T*>(c.data), base);
        },
        c.owner->values);  // (only the element type is read: the values may be growing)
    py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
    out[py::str(c.owner->name)] = a;
  }
}

py::dict telemetry_estimate_dict(const ClosedLoopConfig& config) {
  const TelemetryEstimate e = estimate_telemetry(config);
  py::dict d;
  d["camera"] = e.camera;
  d["dynamics"] = e.dynamics;
  d["images"] = e.images;
  d["states"] = e.states;
  d["total"] = e.total();
  d["camera_rows"] = e.camera_rows;
  d["dynamics_rows"] = e.dynamics_rows;
  d["image_rows"] = e.image_rows;
  d["state_rows"] = e.state_rows;
  return d;
}

void set_texture(ClosedLoopConfig& config, const py::object& image) {
  config.texture = texture_from_array(image, "texture");
}

// None, or a 2-vector of floats; anything else raises ValueError naming the argument.
std::optional<Eigen::Vector2d> optional_vector2(const py::object& value, const char* name) {
  if (value.is_none()) return std::nullopt;
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!a || a.ndim() != 1 || a.shape(0) != 2)
    fail(name, " must be 2 floats (north, east), got ", std::string(py::str(py::repr(value))));
  return Eigen::Vector2d(a.data()[0], a.data()[1]);
}

void bind_frame_observation(py::module_& m) {
  py::class_<VisionMeasurement>(m, "VisionMeasurement", "What the vision front end measured in one frame.")
      .def(py::init<>())
      .def_readwrite("frame_dropped", &VisionMeasurement::frame_dropped)
      .def_readwrite("flow_px", &VisionMeasurement::flow_px)
      .def_readwrite("flow_valid", &VisionMeasurement::flow_valid)
      .def_readwrite("loom_frame", &VisionMeasurement::loom_frame)
      .def_readwrite("snapshot_px", &VisionMeasurement::snapshot_px)
      .def_readwrite("snapshot_valid", &VisionMeasurement::snapshot_valid)
      .def_readwrite("scale_change", &VisionMeasurement::scale_change)
      .def_readwrite("snapshot_correlation", &VisionMeasurement::snapshot_correlation)
      .def_readwrite("snapshot_lock", &VisionMeasurement::snapshot_lock);

  py::class_<Estimate>(m, "Estimate", "What the estimators make of a measurement (NED, m and m/s).")
      .def_readonly("flow_velocity", &Estimate::flow_velocity)
      .def_readonly("snapshot_position", &Estimate::snapshot_position);

  py::class_<ExternalEstimate>(m, "ExternalEstimate", "The user's estimate the External sources use.")
      .def_readonly("position_ne", &ExternalEstimate::position_ne, "NED m")
      .def_readonly("velocity_ne", &ExternalEstimate::velocity_ne, "NED m/s")
      .def_readonly("height", &ExternalEstimate::height, "m")
      .def_readonly("climb_rate", &ExternalEstimate::climb_rate, "m/s up");

  py::class_<FrameObservation>(m, "FrameObservation",
                               "What one camera frame produced (ClosedLoop.step_frame): the image, the frame's IMU "
                               "samples, the built-in vision's measurement and estimate, and the truth apart.")
      .def_readonly("t", &FrameObservation::t, "s: the frame's time t_k")
      .def_readonly("frame", &FrameObservation::frame)
      .def_readonly("status", &FrameObservation::status, "the run's status after the frame")
      .def_property_readonly(
          "image",
          [](const FrameObservation& o) {
            py::array_t<std::uint8_t> a({static_cast<py::ssize_t>(o.image_rows), static_cast<py::ssize_t>(o.image_cols)});
            if (!o.image.empty()) std::memcpy(a.mutable_data(), o.image.data(), o.image.size());
            return a;
          },
          "(H, W) uint8: the frame the vision saw ((0, 0) without a camera)")
      .def_property_readonly(
          "imu",
          [](const FrameObservation& o) {
            py::dict d;
            d["accel"] = o.accel;
            d["gyro"] = o.gyro;
            d["attitude"] = o.attitude;
            return d;
          },
          "the frame's dynamics-rate IMU samples, [t_k, t_{k+1}): accel (body m/s^2), gyro (body rad/s), "
          "attitude (roll, pitch, yaw rad), each (steps_per_frame, 3), noise and bias as configured")
      .def_readonly("vision", &FrameObservation::vision, "the built-in front end's VisionMeasurement")
      .def_property_readonly(
          "estimate",
          [](const FrameObservation& o) {
            py::dict d;
            d["snapshot_position"] = o.estimate.snapshot_position;
            d["flow_velocity"] = o.estimate.flow_velocity;
            d["velocity"] = o.velocity_estimate;
            d["height"] = o.height_estimate;
            d["climb_rate"] = o.climb_rate_estimate;
            return d;
          },
          "the built-in estimators at t_k: snapshot_position (NED m), flow_velocity and velocity (NED m/s, the "
          "latter what the outer loop damps with), height (m) and climb_rate (m/s up; NaN with a truth height)")
      .def_property_readonly(
          "truth",
          [](const FrameObservation& o) {
            py::dict d;
            d["position"] = o.position;
            d["velocity"] = o.velocity;
            d["euler"] = o.euler;
            d["rates"] = o.rates;
            return d;
          },
          "the true state at t_k: position (NED m), velocity (NED m/s), euler (rad), rates (body rad/s)")
      .def("__repr__", [](const FrameObservation& o) {
        return "FrameObservation(frame=" + std::to_string(o.frame) + ", t=" + std::to_string(o.t) + ", status='" +
               o.status + "')";
      });
}

void bind_closed_loop(py::module_& m) {
  py::enum_<HorizontalSource>(m, "HorizontalSource", "Source of the outer loop's position and velocity.")
      .value("truth", HorizontalSource::Truth)
      .value("vision", HorizontalSource::Vision)
      .value("external", HorizontalSource::External);
  py::enum_<HeightSource>(m, "HeightSource", "Source of the height loop's height and climb rate.")
      .value("truth", HeightSource::Truth)
      .value("snapshot", HeightSource::Snapshot)
      .value("bootstrap", HeightSource::Bootstrap)
      .value("external", HeightSource::External);
  py::enum_<ScaleMode>(m, "ScaleMode", "Height converting image angles to metres.")
      .value("fixed", ScaleMode::Fixed)
      .value("estimate", ScaleMode::Estimate);
  py::enum_<SnapshotLostAction>(m, "SnapshotLostAction", "What follows a lost snapshot.")
      .value("hold_velocity", SnapshotLostAction::HoldVelocity)
      .value("resnapshot", SnapshotLostAction::Resnapshot);
  py::enum_<VisionLostAction>(m, "VisionLostAction", "What follows a vision loss (max_vision_gap).")
      .value("stop", VisionLostAction::Stop)
      .value("continue", VisionLostAction::Continue);
  py::enum_<SnapshotTrigger>(m, "SnapshotTrigger", "When the snapshot is taken.")
      .value("never", SnapshotTrigger::Never)
      .value("time", SnapshotTrigger::Time)
      .value("speed_below", SnapshotTrigger::SpeedBelow)
      .value("takeoff_complete", SnapshotTrigger::TakeoffComplete);
  py::enum_<EventKind>(m, "EventKind", "What an Event does.")
      .value("take_snapshot", EventKind::TakeSnapshot)
      .value("position_feedback", EventKind::PositionFeedback)
      .value("velocity_feedback", EventKind::VelocityFeedback)
      .value("horizontal_source", EventKind::HorizontalSource)
      .value("height_target", EventKind::HeightTarget, "a new target height (m); the reference moves to it")
      // The old name of height_target, kept for one release: the name a member reports is the first.
      .value("height_reference", EventKind::HeightTarget, "deprecated: height_target")
      .value("yaw_reference", EventKind::YawReference)
      .value("camera_dropout", EventKind::CameraDropout);

  py::class_<Event>(m, "Event", "A scheduled change, applied at the first frame with t >= time.")
      .def(py::init([](double time, EventKind kind, double value) { return Event{time, kind, value}; }),
           py::arg("time"), py::arg("kind"), py::arg("value") = 0.0)
      .def_readwrite("time", &Event::time)
      .def_readwrite("kind", &Event::kind)
      .def_readwrite("value", &Event::value)
      .def("__repr__", [](const Event& e) {
        return "Event(time=" + std::to_string(e.time) + ", kind=" +
               std::string(py::str(py::cast(e.kind))) + ", value=" + std::to_string(e.value) + ")";
      });

  py::class_<ImuParams>(m, "ImuParams", "Inertial sensors: truth + bias + white noise (std per sample).")
      .def(py::init<>())
      .def_readwrite("attitude_noise", &ImuParams::attitude_noise, "rad")
      .def_readwrite("gyro_noise", &ImuParams::gyro_noise, "rad/s")
      .def_readwrite("accel_noise", &ImuParams::accel_noise, "m/s^2")
      .def_readwrite("attitude_bias", &ImuParams::attitude_bias, "rad (3,)")
      .def_readwrite("gyro_bias", &ImuParams::gyro_bias, "rad/s (3,)")
      .def_readwrite("accel_bias", &ImuParams::accel_bias, "m/s^2 (3,)")
      .def_readwrite("seed", &ImuParams::seed)
      .def("validate", &ImuParams::validate);

  py::class_<RenderSettings>(m, "RenderSettings", "How the camera's images are rendered.")
      .def(py::init<>())
      .def_readwrite("backend", &RenderSettings::backend,
                     "'auto', 'cpu', 'osmesa', 'egl' or 'egl-gpu'; '' (default): $SNAPHOVER_GL, else auto "
                     "(a hardware EGL device where there is one, else cpu)")
      .def_readwrite("threads", &RenderSettings::threads,
                     "the cpu backend's threads per frame, 1 to 64 (default 1; any count gives the same image)")
      .def("__repr__", [](const RenderSettings& r) {
        return "RenderSettings(backend='" + r.backend + "', threads=" + std::to_string(r.threads) + ")";
      });

  using C = ClosedLoopConfig;
  py::class_<C>(m, "ClosedLoopConfig", "Everything one closed-loop run needs (see cpp/sim/closed_loop.hpp).")
      .def(py::init<>())
      .def_readwrite("duration", &C::duration, "s")
      .def_readwrite("dt", &C::dt, "dynamics step, s")
      .def_readwrite("frame_rate", &C::frame_rate, "camera frames per second")
      .def_readwrite("helicopter", &C::helicopter)
      .def_readwrite("initial_height", &C::initial_height, "m")
      .def_readwrite("initial_yaw", &C::initial_yaw, "rad")
      .def_readwrite("initial_velocity_ned", &C::initial_velocity_ned, "m/s (3,)")
      .def_readwrite("initial_position_ne", &C::initial_position_ne, "m (2,)")
      .def_readwrite("wind_enabled", &C::wind_enabled)
      .def_readwrite("wind", &C::wind)
      .def_property(
          "wind_series", [](const C& c) { return c.wind_series; },
          [](C& c, py::object value) {
            if (value.is_none()) {
              c.set_wind_series(WindSeries(0, 3));
              return;
            }
            auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
            if (!a) fail("wind_series must be a float array of shape (3,) or (n, 3)");
            WindSeries series;
            if (a.ndim() == 1 && a.shape(0) == 3) {
              series = Eigen::Map<const Eigen::Matrix<double, 1, 3>>(a.data());
            } else if (a.ndim() == 2 && a.shape(1) == 3) {
              series = Eigen::Map<const WindSeries>(a.data(), a.shape(0), 3);
            } else {
              fail("wind_series must have shape (3,) or (n, 3), got ", std::string(py::str(a.attr("shape"))));
            }
            c.set_wind_series(std::move(series));  // a bad series leaves the config as it was
          },
          "wind added to the mean and the gusts, NED m/s: (0, 3) none, (1, 3) constant, or one row per "
          "dynamics step; set from (3,) or (n, 3), or None")
      .def_readwrite("vibration_enabled", &C::vibration_enabled)
      .def_readwrite("vibration", &C::vibration)
      .def_readwrite("imu", &C::imu)
      .def_readwrite("camera_enabled", &C::camera_enabled)
      .def_readwrite("camera_width", &C::camera_width, "px")
      .def_readwrite("camera_height", &C::camera_height, "px")
      .def_readwrite("camera_fov", &C::camera_fov, "horizontal field of view, rad")
      .def_readwrite("render", &C::render, "how the images are rendered (RenderSettings: backend, threads)")
      .def_property(
          "texture",
          [](const C& c) {
            if (c.texture.texels.empty()) return py::array_t<std::uint8_t>(0);
            std::vector<py::ssize_t> shape{c.texture.height, c.texture.width};
            if (c.texture.channels == 3) shape.push_back(3);
            py::array_t<std::uint8_t> a(shape);
            std::memcpy(a.mutable_data(), c.texture.texels.data(), c.texture.texels.size());
            return a;
          },
          &set_texture, "ground texture, uint8 (rows, cols) or (rows, cols, 3)")
      .def_readwrite("metres_per_texel", &C::metres_per_texel, "m")
      .def_readwrite("flow", &C::flow, "I2A settings of the frame-to-frame flow")
      .def_readwrite("snapshot", &C::snapshot, "I2A settings of the snapshot")
      .def_readwrite("derotate", &C::derotate)
      .def_readwrite("use_similarity", &C::use_similarity,
                     "register the snapshot as a tracked I2A similarity (centre shift, scale, rotation)")
      .def_readwrite("flow_similarity", &C::flow_similarity,
                     "vision heights: loom from one I2A similarity fit per frame pair instead of a flow field")
      .def_readwrite("flow_field_level", &C::flow_field_level,
                     "vision heights: pyramid level of the frame-to-frame flow field (0 = full resolution, -1 = auto)")
      .def("resolved_flow_field_level", &C::resolved_flow_field_level,
           "flow_field_level with auto (-1) resolved for this camera and flow I2A")
      .def_readwrite("horizontal_source", &C::horizontal_source)
      .def_readwrite("height_source", &C::height_source)
      .def_readwrite("scale_mode", &C::scale_mode)
      .def_readwrite("assumed_height", &C::assumed_height, "m")
      .def_readwrite("height_filter", &C::height_filter)
      .def_readwrite("velocity_filter", &C::velocity_filter)
      .def_readwrite("velocity_feedback_time", &C::velocity_feedback_time, "s")
      .def_readwrite("snapshot_trigger", &C::snapshot_trigger)
      .def_readwrite("snapshot_time", &C::snapshot_time, "s")
      .def_readwrite("snapshot_threshold", &C::snapshot_threshold, "m/s")
      .def_readwrite("snapshot_delay", &C::snapshot_delay, "s")
      .def_readwrite("position_feedback_after_snapshot", &C::position_feedback_after_snapshot)
      .def_readwrite("resnapshot_px", &C::resnapshot_px,
                     "re-take the snapshot beyond this displacement (px; 0: never)")
      .def_readwrite("resnapshot_scale", &C::resnapshot_scale,
                     "re-take the snapshot beyond this image scale change |s| (0: never; < 1)")
      .def_readwrite("snapshot_lock", &C::snapshot_lock,
                     "lock check of the snapshot registration (LockParams)")
      .def_readwrite("snapshot_lost_action", &C::snapshot_lost_action,
                     "what follows a lost snapshot: hold_velocity (re-acquire) or resnapshot")
      .def_readwrite("events", &C::events)
      .def_readwrite("height_target", &C::height_target, "m")
      .def_readwrite("climb_rate", &C::climb_rate, "m/s")
      .def_readwrite("controller", &C::controller)
      .def_readwrite("controller_trim_from_model", &C::controller_trim_from_model)
      .def_readwrite("max_vision_gap", &C::max_vision_gap,
                     "s (> 0): a vision-fed loop with no valid flow or snapshot this long has lost vision")
      .def_readwrite("vision_lost_action", &C::vision_lost_action,
                     "stop (the run ends) or continue (flies on; the final status reports the loss)")
      .def_readwrite("min_height", &C::min_height, "m")
      .def_readwrite("max_attitude", &C::max_attitude, "rad")
      .def_readwrite("max_distance", &C::max_distance, "m")
      .def_readwrite("overlap_render", &C::overlap_render)
      .def_readwrite("record_dynamics", &C::record_dynamics, "record the dynamics-rate telemetry (dyn_*)")
      .def_readwrite("record_dynamics_every", &C::record_dynamics_every,
                     "a dyn_* row every k-th dynamics step (steps 0, k, 2k, ...; 1: every step); nothing "
                     "else changes")
      .def_readwrite("max_telemetry_bytes", &C::max_telemetry_bytes,
                     "the most the recorded telemetry may take, bytes: a loop whose whole run would record "
                     "more is refused when built (TelemetryTooLarge); 0: no limit; -1 (default): half the "
                     "memory available then (telemetry_limit())")
      .def("telemetry_estimate", &telemetry_estimate_dict,
           "The telemetry the whole run records, in bytes per table (camera, dynamics, images, states; "
           "total) and rows (camera_rows, ...): the estimate max_telemetry_bytes is checked against.")
      .def("telemetry_limit", &telemetry_limit,
           "The limit max_telemetry_bytes sets now, in bytes (0: none; for -1 half the available memory).")
      .def_readwrite("record_states", &C::record_states,
                     "record the full helicopter state (Helicopter.record rows) at every step")
      .def_readwrite("record_frames", &C::record_frames,
                     "keep the camera image of every n-th frame in the telemetry (image_t, image_frame, "
                     "image_pixels); 0: none")
      .def("validate", &C::validate)
      .def("__copy__", [](const C& c) { return C(c); })
      .def("__deepcopy__", [](const C& c, py::dict) { return C(c); }, py::arg("memo"))
      .def_property_readonly("steps_per_frame", &C::steps_per_frame)
      .def_property_readonly("total_frames", &C::total_frames);

  py::class_<ClosedLoop>(m, "ClosedLoop", "The multi-rate vision-in-the-loop simulation.")
      .def(py::init<const ClosedLoopConfig&>(), py::arg("config"), py::call_guard<py::gil_scoped_release>())
      .def("run", &ClosedLoop::run, py::arg("n_frames") = -1, py::call_guard<py::gil_scoped_release>(),
           "Advance up to n_frames camera frames (-1: to the end); returns the number run.")
      .def_property_readonly("finished", &ClosedLoop::finished)
      .def_property_readonly("running", &ClosedLoop::running, "run() or step_frame() is in progress (on any thread)")
      .def_property_readonly("status", &ClosedLoop::status)
      .def_property_readonly("diverged", &ClosedLoop::diverged)
      .def_property_readonly("vision_losses", &ClosedLoop::vision_losses,
                             "gaps without a valid flow or snapshot that outlasted max_vision_gap")
      .def_property_readonly("vision_lost_at", &ClosedLoop::vision_lost_at, "s: when the first began (NaN: none)")
      .def_property_readonly("vision_lost_time", &ClosedLoop::vision_lost_time,
                             "s without a vision estimate in them (from each gap's last valid frame)")
      .def_property_readonly("time", &ClosedLoop::time)
      .def_property_readonly("frame", &ClosedLoop::frame)
      .def_property_readonly("snapshot_time", &ClosedLoop::snapshot_time)
      .def_property_readonly("has_snapshot", &ClosedLoop::has_snapshot)
      .def_property_readonly("focal_px", &ClosedLoop::focal_px)
      .def_property_readonly("config", &ClosedLoop::config)
      .def("take_snapshot", &ClosedLoop::take_snapshot)
      .def("set_position_feedback", &ClosedLoop::set_position_feedback, py::arg("on"))
      .def("set_velocity_feedback", &ClosedLoop::set_velocity_feedback, py::arg("on"))
      .def("set_horizontal_source", &ClosedLoop::set_horizontal_source, py::arg("source"))
      .def("set_height_target", &ClosedLoop::set_height_target, py::arg("height"))
      .def("set_estimate",
           [](ClosedLoop& s, const py::object& position_ne, const py::object& velocity_ne, std::optional<double> height,
              std::optional<double> climb_rate) {
             s.set_estimate(optional_vector2(position_ne, "position_ne"), optional_vector2(velocity_ne, "velocity_ne"),
                            height, climb_rate);
           },
           py::arg("position_ne") = py::none(),
           py::arg("velocity_ne") = py::none(), py::arg("height") = py::none(), py::arg("climb_rate") = py::none(),
           "A user estimate for the External sources, used from the next frame: position_ne, velocity_ne (NED m, "
           "m/s), height (m), climb_rate (m/s up); a part not given keeps its last value.")
      .def("set_attitude_command", &ClosedLoop::set_attitude_command, py::arg("roll"), py::arg("pitch"),
           py::arg("yaw"), py::arg("height") = py::none(),
           "A user outer loop from the next frame on: roll, pitch command and heading reference (rad), height "
           "reference (m) if given; the built-in attitude, heading and height loops fly it. Holds until replaced "
           "or cleared.")
      .def("clear_attitude_command", &ClosedLoop::clear_attitude_command, "back to the built-in outer loop")
      .def("set_controls",
           [](ClosedLoop& s, double d_lon, double d_lat, double rotor_speed, double tail_thrust) {
             s.set_controls(Controls{d_lon, d_lat, rotor_speed, tail_thrust});
           },
           py::arg("d_lon"), py::arg("d_lat"), py::arg("rotor_speed"), py::arg("tail_thrust"),
           "Raw servo commands from the next frame on (rad, rad, rad/s, N), instead of the controller; hold "
           "until replaced or cleared.")
      .def("clear_controls", &ClosedLoop::clear_controls, "back to the built-in controller")
      .def_property_readonly("external_estimate", &ClosedLoop::external_estimate,
                             "the estimate the External sources use now")
      .def(
          "step_frame",
          [](ClosedLoop& s) {
            FrameObservation copy;
            {
              py::gil_scoped_release release;
              copy = s.step_frame();
            }
            return copy;
          },
          "Advance exactly one camera frame; returns its FrameObservation (the same telemetry as run()). "
          "Raises RuntimeError with the status once the run has finished or diverged.")
      .def("telemetry", [](const ClosedLoop& s) {
        py::dict out;
        ClosedLoop::SharedTelemetry shared;
        {
          py::gil_scoped_release release;  // (the table lock may wait for a frame's record)
          shared = s.share_telemetry();    // consistent even while run() goes on in another thread
        }
        shared_to_dict(shared.camera, out);
        shared_to_dict(shared.dynamics, out);
        shared_to_dict(shared.images, out);
        return out;
      }, "All telemetry channels as {name: ndarray}: camera rate, dyn_* at the dynamics rate (every "
         "config.record_dynamics_every-th step), and with config.record_frames the kept images: image_t (s), "
         "image_frame, image_pixels (n, rows, cols) uint8. The rows so far, consistent even during a run: "
         "read-only arrays over the loop's own rows (no copy), which stay valid and unchanged after the loop "
         "runs on or is gone.")
      .def_property_readonly("timing", [](const ClosedLoop& s) {
        const ClosedLoopTiming& t = s.timing();
        py::dict d;
        ClosedLoopTiming::for_each_field([&d, &t](const char* name, auto member) { d[name] = t.*member; });
        return d;
      }, "Wall-clock split of the time spent in run() (s).")
      .def_property_readonly("image", [](const ClosedLoop& s) {
        const auto& img = s.image();
        const auto& c = s.config();
        if (img.empty()) return py::array_t<std::uint8_t>(0);
        py::array_t<std::uint8_t> a({c.camera_height, c.camera_width});
        std::memcpy(a.mutable_data(), img.data(), img.size());
        return a;
      }, "The frame to be processed next (rows, cols) uint8.")
      .def_property_readonly("dynamics_steps", &ClosedLoop::dynamics_steps, "dynamics steps done")
      .def_property_readonly("gl_info", [](const ClosedLoop& s) -> py::object {
        const GlInfo* info = s.gl_info();
        if (info == nullptr) return py::none();
        py::dict d;
        d["backend"] = info->backend;
        d["vendor"] = info->vendor;
        d["renderer"] = info->renderer;
        d["version"] = info->version;
        return std::move(d);
      }, "The camera's OpenGL backend, vendor, renderer and version ({...}); None without a camera.")
      .def_property_readonly("state_history", [](py::object self) {
        // A read-only view (no copy) that keeps the loop alive: the rows are reserved for the
        // whole run at construction, so they never move, and rows written never change.
        const auto& h = self.cast<const ClosedLoop&>().state_history();
        const auto rows = static_cast<py::ssize_t>(h.size() / kNumRecorded);
        py::array_t<double> a({rows, static_cast<py::ssize_t>(kNumRecorded)}, h.data(), self);
        py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
        return a;
      }, "(rows, 20) Helicopter.record rows (config.record_states), a read-only view: the initial "
         "state, then one row per dynamics step")
      .def_property_readonly("trim_controls", [](const ClosedLoop& s) { return s.trim().controls.vector(); })
      .def_property_readonly("trim_euler", [](const ClosedLoop& s) { return s.trim().state.euler; });
}

}  // namespace

void bind_sim(py::module_& m) {
  // A ValueError that also carries the numbers: estimate and limit (bytes).
  py::dict fields;  // (class-level defaults, so that the stubs and type checkers know them)
  fields["estimate"] = 0;
  fields["limit"] = 0;
  py::object too_large = py::reinterpret_steal<py::object>(
      PyErr_NewExceptionWithDoc("snaphover._core.TelemetryTooLarge",
                                "A run refused before its first frame: its telemetry (estimate, bytes) would "
                                "exceed its limit (limit, bytes; ClosedLoopConfig.max_telemetry_bytes).",
                                PyExc_ValueError, fields.ptr()));
  if (!too_large) throw py::error_already_set();
  m.attr("TelemetryTooLarge") = too_large;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const TelemetryTooLarge& e) {
      py::object type = py::module_::import("snaphover._core").attr("TelemetryTooLarge");
      py::object error = type(e.what());
      error.attr("estimate") = e.estimate();
      error.attr("limit") = e.limit();
      PyErr_SetObject(type.ptr(), error.ptr());
    }
  });
  m.def("available_memory", &available_memory,
        "The bytes of memory this process may still take (Linux: MemAvailable, or what is left of a "
        "container's cgroup limit if less); 0 if unknown.");
  bind_estimators(m);
  bind_frame_observation(m);
  bind_closed_loop(m);
}

}  // namespace snaphover::bindings
