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
  py::class_<HeightFilterParams>(m, "HeightFilterParams", R"doc(Settings of the 3D snapshot height filter (:ref:`model-loom`, paper eq 11-15).

Parameters
----------
alpha : float, default 0.1
    Eq 14 weight of the loom climb rate, [0, 1].
beta : float, default 0.1
    Eq 15 weight of the snapshot range, [0, 1].
loom_scale_by_estimate : bool, default False
    Scale the loom by the current height estimate instead of the snapshot height Z0.

Raises
------
ValueError
    For a weight outside [0, 1], naming it.
)doc")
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
      .def_readwrite("alpha", &HeightFilterParams::alpha, "Eq 14 weight of the loom climb rate, [0, 1]; default 0.1.")
      .def_readwrite("beta", &HeightFilterParams::beta, "Eq 15 weight of the snapshot range, [0, 1]; default 0.1.")
      .def_readwrite("loom_scale_by_estimate", &HeightFilterParams::loom_scale_by_estimate,
                     "Scale the loom by the current height estimate instead of Z0; default False.")
      .def("validate", &HeightFilterParams::validate, "Raise ValueError naming a weight outside [0, 1].")
      .def("__repr__", [](const HeightFilterParams& p) {
        return "HeightFilterParams(alpha=" + std::to_string(p.alpha) + ", beta=" + std::to_string(p.beta) + ")";
      });

  py::class_<VelocityFilterParams>(m, "VelocityFilterParams", R"doc(IMU-aided optic-flow velocity for the outer loop, beyond the paper.

The accelerometer's horizontal acceleration integrated at the IMU rate, pulled towards the
flow velocity by ``gain`` each frame: a complementary filter with time constant about
frame period / gain.

Parameters
----------
gain : float, default 0
    Per-frame weight of the flow velocity, [0, 1]; 0: off (the raw flow velocity, as in the
    paper).

Raises
------
ValueError
    For a gain outside [0, 1].
)doc")
      .def(py::init([](double gain) {
             VelocityFilterParams p;
             p.gain = gain;
             p.validate();
             return p;
           }),
           py::arg("gain") = VelocityFilterParams{}.gain)
      .def_readwrite("gain", &VelocityFilterParams::gain, "Per-frame weight of the flow velocity, [0, 1]; 0 (default): off.")
      .def("validate", &VelocityFilterParams::validate, "Raise ValueError for a gain outside [0, 1].")
      .def("__repr__", [](const VelocityFilterParams& p) { return "VelocityFilterParams(gain=" + std::to_string(p.gain) + ")"; });

  py::class_<FlowVelocityFilter>(m, "FlowVelocityFilter", R"doc(Horizontal velocity (north, east; m/s) from the accelerometer and the optic-flow velocity.

Parameters
----------
params : VelocityFilterParams, default VelocityFilterParams()
)doc")
      .def(py::init<const VelocityFilterParams&>(), py::arg("params") = VelocityFilterParams{})
      .def("reset", &FlowVelocityFilter::reset, "Forget the estimate (the next correction sets it).")
      .def("predict", &FlowVelocityFilter::predict, py::arg("acceleration_ne"), py::arg("dt"),
           "One IMU step of ``dt`` s (> 0) with the horizontal acceleration (north, east), m/s^2.")
      .def("correct", &FlowVelocityFilter::correct, py::arg("flow_velocity_ne"),
           "One frame with the flow velocity (north, east), m/s: the mean velocity since the last frame; the "
           "first call sets the estimate, a non-finite one is skipped.")
      .def_property_readonly("velocity", &FlowVelocityFilter::velocity, "The estimate (north, east), m/s (2,).")
      .def_property_readonly("initialised", &FlowVelocityFilter::initialised, "Whether a correction has set the estimate.");

  py::class_<SnapshotHeightFilter>(m, "SnapshotHeightFilter", R"doc(The 3D snapshot height filter (:ref:`model-loom`, paper eq 11-15).

Height Z (m, up) and climb rate w (m/s, up), predicted from the vertical accelerometer at the
IMU rate and corrected at the camera rate by the frame-to-frame loom and by the range from the
snapshot scale change.

Parameters
----------
params : HeightFilterParams, default HeightFilterParams()
gravity : float, default 9.80665
    The vehicle's gravity, m/s^2 (> 0).
)doc")
      .def(py::init<const HeightFilterParams&, double>(), py::arg("params") = HeightFilterParams{},
           py::arg("gravity") = kStandardGravity)
      .def_property_readonly("gravity", &SnapshotHeightFilter::gravity, "The vehicle's gravity, m/s^2.")
      .def("reset", &SnapshotHeightFilter::reset, py::arg("z0"), py::arg("climb_rate") = 0.0,
           "Start at the snapshot with the scale height ``z0`` (m, > 0) and ``climb_rate`` (m/s, up).")
      .def("predict", &SnapshotHeightFilter::predict, py::arg("specific_force_down"), py::arg("dt"),
           "Eq 11-12: one IMU step of ``dt`` s with the NED-down specific force (m/s^2, -g at rest).")
      .def("correct_climb_rate", &SnapshotHeightFilter::correct_climb_rate, py::arg("loom_per_second"),
           "Eq 14 with the frame-to-frame loom, 1/s (> 0 climbing).")
      .def("correct_height", &SnapshotHeightFilter::correct_height, py::arg("range"),
           "Eq 15 with a range measurement, m.")
      .def_static("range_from_scale_change", &SnapshotHeightFilter::range_from_scale_change,
                  py::arg("z0"), py::arg("scale_change"),
                  "Eq 13: the height z0 / (1 + s), m, of an image scaled by (1 + s) against a snapshot taken at "
                  "``z0`` (m); ValueError for s <= -1.")
      .def_property_readonly("height", &SnapshotHeightFilter::height, "Height estimate Z, m (up).")
      .def_property_readonly("climb_rate", &SnapshotHeightFilter::climb_rate, "Climb rate estimate w, m/s (up).")
      .def_property_readonly("z0", &SnapshotHeightFilter::z0, "The snapshot height that sets the scale, m.")
      .def_property_readonly("initialised", &SnapshotHeightFilter::initialised, "Whether reset() has started it.")
      .def_property_readonly("params", &SnapshotHeightFilter::params, "The HeightFilterParams.");

  py::class_<LoomHeightIntegrator>(m, "LoomHeightIntegrator", R"doc(Bootstrapped take-off: height integrated from frame-to-frame loom (:ref:`model-loom`).

Parameters
----------
initial_height : float, default 1
    The known starting height, m (> 0).
)doc")
      .def(py::init<double>(), py::arg("initial_height") = LoomHeightIntegrator{}.height())
      .def("reset", &LoomHeightIntegrator::reset, py::arg("initial_height"),
           "Start again from ``initial_height`` (m, > 0).")
      .def("update", &LoomHeightIntegrator::update, py::arg("loom_per_frame"),
           "One frame: h <- h / (1 - L_frame); returns the new height, m. ValueError for L_frame >= 1.")
      .def_property_readonly("height", &LoomHeightIntegrator::height, "The height estimate, m.")
      .def_property_readonly("frames", &LoomHeightIntegrator::frames, "Frames integrated since the last reset.");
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
  py::class_<VisionMeasurement>(m, "VisionMeasurement", R"doc(What the vision front end measured in one frame.

Displacements are of image content, +columns and +rows, in px (derotated when configured);
a quantity not measured this frame is NaN. ``VisionMeasurement()`` is the empty measurement.
)doc")
      .def(py::init<>())
      .def_readwrite("frame_dropped", &VisionMeasurement::frame_dropped, "No image this frame (a camera dropout).")
      .def_readwrite("flow_px", &VisionMeasurement::flow_px,
                     "Frame-to-frame flow against the last delivered frame, px per frame (2,).")
      .def_readwrite("flow_valid", &VisionMeasurement::flow_valid, "Whether flow_px is valid.")
      .def_readwrite("loom_frame", &VisionMeasurement::loom_frame,
                     "Loom per frame interval, 1/frame (> 0 climbing), where measured.")
      .def_readwrite("snapshot_px", &VisionMeasurement::snapshot_px, "Displacement against the snapshot, px (2,).")
      .def_readwrite("snapshot_valid", &VisionMeasurement::snapshot_valid, "Whether snapshot_px is valid.")
      .def_readwrite("scale_change", &VisionMeasurement::scale_change,
                     "Image scale change s against the snapshot (> 0: lower than at the snapshot).")
      .def_readwrite("snapshot_correlation", &VisionMeasurement::snapshot_correlation,
                     "NCC of the snapshot registration's overlap, [-1, 1].")
      .def_readwrite("snapshot_lock", &VisionMeasurement::snapshot_lock, "The lock check's :class:`~snaphover.LockState`.");

  py::class_<Estimate>(m, "Estimate", "What the estimators make of a measurement (read-only; NaN where none).")
      .def_readonly("flow_velocity", &Estimate::flow_velocity, "This frame's flow velocity (north, east), m/s (2,).")
      .def_readonly("snapshot_position", &Estimate::snapshot_position,
                    "Position (north, east) from the first snapshot point, m (2,).");

  py::class_<ExternalEstimate>(m, "ExternalEstimate",
                               "The user's estimate the External sources use (``ClosedLoop.set_estimate``; read-only).")
      .def_readonly("position_ne", &ExternalEstimate::position_ne, "Position (north, east), m (2,).")
      .def_readonly("velocity_ne", &ExternalEstimate::velocity_ne, "Velocity (north, east), m/s (2,).")
      .def_readonly("height", &ExternalEstimate::height, "Height, m.")
      .def_readonly("climb_rate", &ExternalEstimate::climb_rate, "Climb rate, m/s (up).");

  py::class_<FrameObservation>(m, "FrameObservation", R"doc(What one camera frame produced (``ClosedLoop.step_frame``; read-only).

The image, the frame's IMU samples, the built-in vision's measurement and estimate, and the
truth kept apart (so that an agent can be denied it).
)doc")
      .def_readonly("t", &FrameObservation::t, "The frame's time t_k, s.")
      .def_readonly("frame", &FrameObservation::frame, "The frame number k.")
      .def_readonly("status", &FrameObservation::status,
                    "The run's status after the frame: 'running', 'ok' (the last frame) or why it stopped.")
      .def_property_readonly(
          "image",
          [](const FrameObservation& o) {
            py::array_t<std::uint8_t> a({static_cast<py::ssize_t>(o.image_rows), static_cast<py::ssize_t>(o.image_cols)});
            if (!o.image.empty()) std::memcpy(a.mutable_data(), o.image.data(), o.image.size());
            return a;
          },
          "The frame the vision saw, uint8 (H, W); shape (0, 0) without a camera.")
      .def_property_readonly(
          "imu",
          [](const FrameObservation& o) {
            py::dict d;
            d["accel"] = o.accel;
            d["gyro"] = o.gyro;
            d["attitude"] = o.attitude;
            return d;
          },
          "The frame's dynamics-rate IMU samples over [t_k, t_k+1), a dict: accel (body, m/s^2), gyro (body, "
          "rad/s), attitude (roll, pitch, yaw, rad), each (steps_per_frame, 3), noise and bias as configured.")
      .def_readonly("vision", &FrameObservation::vision, "The built-in front end's :class:`~snaphover.VisionMeasurement`.")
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
          "The built-in estimators at t_k, a dict: snapshot_position (north, east, m), flow_velocity and velocity "
          "(north, east, m/s; the latter what the outer loop damps with), height (m) and climb_rate (m/s up; NaN "
          "with a truth height).")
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
          "The true state at t_k, a dict: position (NED, m), velocity (NED, m/s), euler (rad), rates (body, rad/s).")
      .def("__repr__", [](const FrameObservation& o) {
        return "FrameObservation(frame=" + std::to_string(o.frame) + ", t=" + std::to_string(o.t) + ", status='" +
               o.status + "')";
      });
}

void bind_closed_loop(py::module_& m) {
  py::enum_<HorizontalSource>(m, "HorizontalSource", R"doc(Source of the outer loop's position and velocity.

``truth``; ``vision`` (the snapshot and the optic flow); ``external`` (``ClosedLoop.set_estimate``).
)doc")
      .value("truth", HorizontalSource::Truth)
      .value("vision", HorizontalSource::Vision)
      .value("external", HorizontalSource::External);
  py::enum_<HeightSource>(m, "HeightSource", R"doc(Source of the height loop's height and climb rate.

``truth`` (the height sensor, 2D); ``snapshot`` (the 3D snapshot filter, :ref:`model-loom`);
``bootstrap`` (loom integration, then the 3D filter: take-off); ``external``
(``ClosedLoop.set_estimate``).
)doc")
      .value("truth", HeightSource::Truth)
      .value("snapshot", HeightSource::Snapshot)
      .value("bootstrap", HeightSource::Bootstrap)
      .value("external", HeightSource::External);
  py::enum_<ScaleMode>(m, "ScaleMode", R"doc(The height converting image angles to metres.

``fixed``: assumed_height, or Z0 once a vision snapshot sets it; ``estimate``: the current
height estimate.
)doc")
      .value("fixed", ScaleMode::Fixed)
      .value("estimate", ScaleMode::Estimate);
  py::enum_<SnapshotLostAction>(m, "SnapshotLostAction", R"doc(What follows a lost snapshot (:ref:`model-snapshot`).

``hold_velocity``: position feedback pauses and every frame re-acquires against the same
snapshot; ``resnapshot``: the frame becomes the snapshot, its offset the last trusted position
carried on by the velocity estimate.
)doc")
      .value("hold_velocity", SnapshotLostAction::HoldVelocity)
      .value("resnapshot", SnapshotLostAction::Resnapshot);
  py::enum_<VisionLostAction>(m, "VisionLostAction", R"doc(What follows a vision loss (no valid measurement for max_vision_gap).

``stop``: the run ends; ``continue``: it flies on (the estimators on the IMU) and the final
status reports the loss. ``continue`` is a Python keyword: use
``VisionLostAction.__members__["continue"]``.
)doc")
      .value("stop", VisionLostAction::Stop)
      .value("continue", VisionLostAction::Continue);
  py::enum_<SnapshotTrigger>(m, "SnapshotTrigger", R"doc(When the snapshot is taken.

``never`` (only events or ``take_snapshot``); ``time`` (the first frame with t >=
snapshot_time); ``speed_below`` (the first frame with flow speed below snapshot_threshold,
after snapshot_time); ``takeoff_complete`` (the height reference at its target for
snapshot_delay).
)doc")
      .value("never", SnapshotTrigger::Never)
      .value("time", SnapshotTrigger::Time)
      .value("speed_below", SnapshotTrigger::SpeedBelow)
      .value("takeoff_complete", SnapshotTrigger::TakeoffComplete);
  py::enum_<EventKind>(m, "EventKind", R"doc(What an Event does with its value.

``take_snapshot`` (value ignored); ``position_feedback``, ``velocity_feedback`` (value != 0:
on); ``horizontal_source`` (0: truth, 1: vision); ``height_target`` (a new target height, m);
``yaw_reference`` (rad); ``camera_dropout`` (s of dropped frames from the event's time).
``height_reference`` is the deprecated name of ``height_target``.
)doc")
      .value("take_snapshot", EventKind::TakeSnapshot)
      .value("position_feedback", EventKind::PositionFeedback)
      .value("velocity_feedback", EventKind::VelocityFeedback)
      .value("horizontal_source", EventKind::HorizontalSource)
      .value("height_target", EventKind::HeightTarget, "a new target height (m); the reference moves to it")
      // The old name of height_target, kept for one release: the name a member reports is the first.
      .value("height_reference", EventKind::HeightTarget, "deprecated: height_target")
      .value("yaw_reference", EventKind::YawReference, "a new heading reference (rad)")
      .value("camera_dropout", EventKind::CameraDropout, "seconds of dropped camera frames from the event's time");

  py::class_<Event>(m, "Event", R"doc(A scheduled change of a run, applied at the first frame with t >= time.

Parameters
----------
time : float
    When, s (>= 0).
kind : snaphover.EventKind
    What it does.
value : float, default 0
    Its value, in the unit the kind says (see :class:`~snaphover.EventKind`).

Examples
--------
>>> import snaphover as sh
>>> sh.Event(2.0, sh.EventKind.height_target, 1.5)
Event(time=2.000000, kind=EventKind.height_target, value=1.500000)
)doc")
      .def(py::init([](double time, EventKind kind, double value) { return Event{time, kind, value}; }),
           py::arg("time"), py::arg("kind"), py::arg("value") = 0.0)
      .def_readwrite("time", &Event::time, "When, s (>= 0): the first frame with t_k >= time.")
      .def_readwrite("kind", &Event::kind, "The :class:`~snaphover.EventKind`.")
      .def_readwrite("value", &Event::value, "Its value (finite), in the unit of its kind.")
      .def("__repr__", [](const Event& e) {
        return "Event(time=" + std::to_string(e.time) + ", kind=" +
               std::string(py::str(py::cast(e.kind))) + ", value=" + std::to_string(e.value) + ")";
      });

  py::class_<ImuParams>(m, "ImuParams", R"doc(The inertial sensors: truth plus bias plus seeded white noise (standard deviation per sample).

``ClosedLoopConfig.imu``; all zeros by default (ideal sensors). :meth:`validate` raises
ValueError naming a bad field.
)doc")
      .def(py::init<>())
      .def_readwrite("attitude_noise", &ImuParams::attitude_noise, "Attitude noise, rad, >= 0; default 0.")
      .def_readwrite("gyro_noise", &ImuParams::gyro_noise, "Gyro noise, rad/s, >= 0; default 0.")
      .def_readwrite("accel_noise", &ImuParams::accel_noise, "Accelerometer noise, m/s^2, >= 0; default 0.")
      .def_readwrite("attitude_bias", &ImuParams::attitude_bias, "Attitude bias (roll, pitch, yaw), rad, finite (3,).")
      .def_readwrite("gyro_bias", &ImuParams::gyro_bias, "Gyro bias (p, q, r), rad/s, finite (3,).")
      .def_readwrite("accel_bias", &ImuParams::accel_bias, "Accelerometer bias, body axes, m/s^2, finite (3,).")
      .def_readwrite("seed", &ImuParams::seed, "Seed of the noise, 0 to 2^64 - 1; default 0.")
      .def("validate", &ImuParams::validate, "Raise ValueError naming a bad field (``imu.<field>``).");

  py::class_<RenderSettings>(m, "RenderSettings", "How the camera's images are rendered (``ClosedLoopConfig.render``).")
      .def(py::init<>())
      .def_readwrite("backend", &RenderSettings::backend,
                     "'auto', 'cpu', 'osmesa', 'egl' or 'egl-gpu'; '' (default): $SNAPHOVER_GL, else auto "
                     "(a hardware EGL device where there is one, else cpu).")
      .def_readwrite("threads", &RenderSettings::threads,
                     "The cpu backend's threads per frame, 1 to 64 (default 1; any count gives the same image).")
      .def("__repr__", [](const RenderSettings& r) {
        return "RenderSettings(backend='" + r.backend + "', threads=" + std::to_string(r.threads) + ")";
      });

  using C = ClosedLoopConfig;
  py::class_<C>(m, "ClosedLoopConfig", R"doc(Everything one closed-loop run needs (:ref:`model-scenarios`).

Timing, vehicle and initial condition, disturbances and sensors, camera and ground, vision,
estimation, events, references, control and divergence limits; plain data, checked as a
whole by :meth:`validate` (and by ``ClosedLoop``), which raises ValueError naming the bad
field. ``ClosedLoopConfig()`` holds the C++ defaults; the scenarios (``snaphover.Scenario``)
build configurations from named settings.
)doc")
      .def(py::init<>())
      .def_readwrite("duration", &C::duration, "Simulated time, s, > 0 and at most 86400; default 10.")
      .def_readwrite("dt", &C::dt, "Dynamics step, s, > 0; default 0.001.")
      .def_readwrite("frame_rate", &C::frame_rate,
                     "Camera frames per second, > 0 and at most 1000, with 1 / (dt frame_rate) whole; default 50.")
      .def_readwrite("helicopter", &C::helicopter, "The vehicle, a :class:`~snaphover.HelicopterParams`.")
      .def_readwrite("initial_height", &C::initial_height,
                     "Height of the initial hover trim, m, > min_height; default 1.")
      .def_readwrite("initial_yaw", &C::initial_yaw, "Heading of the initial trim, rad, finite; default 0.")
      .def_readwrite("initial_velocity_ned", &C::initial_velocity_ned,
                     "Initial ground velocity, NED, m/s, finite (3,); default zero.")
      .def_readwrite("initial_position_ne", &C::initial_position_ne,
                     "Initial (north, east) position, m, finite (2,); default zero.")
      .def_readwrite("wind_enabled", &C::wind_enabled, "Fly in the Dryden turbulence of ``wind``; default True.")
      .def_readwrite("wind", &C::wind,
                     "The turbulence, a DrydenParams (height <= 0: initial_height; span <= 0: the rotor diameter).")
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
          "Wind added to the mean wind and the gusts, NED, m/s, finite: (0, 3) none, (1, 3) constant, or at least "
          "one row per dynamics step; set from (3,) or (n, 3), or None.")
      .def_readwrite("vibration_enabled", &C::vibration_enabled, "Vibrate the camera pose as ``vibration`` says; default True.")
      .def_readwrite("vibration", &C::vibration, "The rotor vibration, a VibrationParams (frequency 0: the trim rotor speed).")
      .def_readwrite("imu", &C::imu, "The inertial sensors, an ImuParams.")
      .def_readwrite("camera_enabled", &C::camera_enabled,
                     "Render and run the vision; False: truth feedback only, the vision telemetry NaN; default True.")
      .def_readwrite("camera_width", &C::camera_width, "Image width, px, >= 16; default 400.")
      .def_readwrite("camera_height", &C::camera_height, "Image height, px, >= 16; default 400.")
      .def_readwrite("camera_fov", &C::camera_fov, "Horizontal field of view, rad, 1 to 150 deg; default 60 deg.")
      .def_readwrite("render", &C::render, "How the images are rendered, a RenderSettings (backend, threads).")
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
          &set_texture, "Ground texture, uint8 (rows, cols) or (rows, cols, 3); needed when the camera is on.")
      .def_readwrite("metres_per_texel", &C::metres_per_texel, "Texel size on the ground, m, > 0; default 0.002.")
      .def_readwrite("flow", &C::flow, "I2A settings of the frame-to-frame flow (I2AParams; default the paper's).")
      .def_readwrite("snapshot", &C::snapshot, "I2A settings of the snapshot (I2AParams; default the paper's).")
      .def_readwrite("derotate", &C::derotate,
                     "Subtract the IMU attitude change from flow and snapshot (not in the paper); default False.")
      .def_readwrite("use_similarity", &C::use_similarity,
                     "Register the snapshot as a tracked I2A similarity (centre shift, scale, rotation); default False.")
      .def_readwrite("flow_similarity", &C::flow_similarity,
                     "Vision heights: loom from one I2A similarity fit per frame pair instead of a flow field; default "
                     "False.")
      .def_readwrite("flow_field_level", &C::flow_field_level,
                     "Vision heights: pyramid level of the frame-to-frame flow field, 0 (full resolution, the default) "
                     "to flow.levels, or -1 (auto).")
      .def("resolved_flow_field_level", &C::resolved_flow_field_level,
           "flow_field_level with auto (-1) resolved for this camera and flow I2A (0 for a paper-mode flow).")
      .def_readwrite("horizontal_source", &C::horizontal_source,
                     "Source of the outer loop's position and velocity, a :class:`~snaphover.HorizontalSource`; "
                     "default vision.")
      .def_readwrite("height_source", &C::height_source,
                     "Source of the height loop's height, a :class:`~snaphover.HeightSource`; default truth.")
      .def_readwrite("scale_mode", &C::scale_mode,
                     "The height converting angles to metres, a :class:`~snaphover.ScaleMode`; default fixed.")
      .def_readwrite("assumed_height", &C::assumed_height,
                     "The fixed scale height (2D) and Z0 of the 3D snapshot, m, > 0; default 1.")
      .def_readwrite("height_filter", &C::height_filter, "The 3D snapshot height filter's HeightFilterParams.")
      .def_readwrite("velocity_filter", &C::velocity_filter,
                     "The IMU-aided flow velocity's VelocityFilterParams (gain 0: the raw flow velocity).")
      .def_readwrite("velocity_feedback_time", &C::velocity_feedback_time,
                     "Optic-flow damping on from this time, s, >= 0; default 0.")
      .def_readwrite("snapshot_trigger", &C::snapshot_trigger,
                     "When the snapshot is taken, a :class:`~snaphover.SnapshotTrigger`; default time.")
      .def_readwrite("snapshot_time", &C::snapshot_time,
                     "Snapshot time (trigger time; the earliest for speed_below), s, >= 0; default 3.")
      .def_readwrite("snapshot_threshold", &C::snapshot_threshold,
                     "Flow speed below which speed_below takes the snapshot, m/s, > 0; default 0.1.")
      .def_readwrite("snapshot_delay", &C::snapshot_delay,
                     "Time at the target height before takeoff_complete takes the snapshot, s, >= 0; default 0.5.")
      .def_readwrite("position_feedback_after_snapshot", &C::position_feedback_after_snapshot,
                     "Switch position feedback on when the snapshot is taken; default True.")
      .def_readwrite("resnapshot_px", &C::resnapshot_px,
                     "Re-take the snapshot beyond this displacement, px, >= 0 (0, the default: never).")
      .def_readwrite("resnapshot_scale", &C::resnapshot_scale,
                     "Re-take the snapshot beyond this abs(image scale change), in [0, 1) (0, the default: never).")
      .def_readwrite("snapshot_lock", &C::snapshot_lock,
                     "Lock check of the snapshot registration, a :class:`~snaphover.vision.LockParams`.")
      .def_readwrite("snapshot_lost_action", &C::snapshot_lost_action,
                     "What follows a lost snapshot, a :class:`~snaphover.SnapshotLostAction`; default hold_velocity.")
      .def_readwrite("events", &C::events, "The scheduled :class:`~snaphover.Event` list (a copy: assign a new list).")
      .def_readwrite("height_target", &C::height_target,
                     "Target height, m, > 0; the reference moves there from initial_height at climb_rate; default 1.")
      .def_readwrite("climb_rate", &C::climb_rate,
                     "Rate the height reference moves at, m/s, >= 0 (0, the default: it jumps).")
      .def_readwrite("controller", &C::controller, "The gains, a :class:`~snaphover.ControllerConfig`.")
      .def_readwrite("controller_trim_from_model", &C::controller_trim_from_model,
                     "Set the controller's trim from the model's hover trim (ControllerTrim.from_trim); default True.")
      .def_readwrite("max_vision_gap", &C::max_vision_gap,
                     "A vision-fed loop with no valid flow or snapshot this long has lost vision, s, > 0; default 0.5.")
      .def_readwrite("vision_lost_action", &C::vision_lost_action,
                     "What follows a vision loss, a :class:`~snaphover.VisionLostAction`: stop (the default) or continue.")
      .def_readwrite("min_height", &C::min_height, "Ground contact below this height, m, >= 0; default 0.02.")
      .def_readwrite("max_attitude", &C::max_attitude,
                     "Divergence beyond this abs(roll) or abs(pitch), rad, in (0, 1.5); default 1.")
      .def_readwrite("max_distance", &C::max_distance,
                     "Fly-away beyond this horizontal distance from the start, m, > 0; default 20.")
      .def_readwrite("overlap_render", &C::overlap_render,
                     "Render the next frame on a worker thread while the vision runs; default True.")
      .def_readwrite("record_dynamics", &C::record_dynamics, "Record the dyn_* telemetry at the dynamics rate; default True.")
      .def_readwrite("record_dynamics_every", &C::record_dynamics_every,
                     "A dyn_* row every k-th dynamics step (steps 0, k, 2k, ...), >= 1; default 1 (every step). "
                     "Nothing else of the run changes.")
      .def_readwrite("max_telemetry_bytes", &C::max_telemetry_bytes,
                     "The most the recorded telemetry may take, bytes: a loop whose whole run would record more is "
                     "refused when built (:class:`~snaphover.TelemetryTooLarge`); 0: no limit; -1 (default): half "
                     "the memory available then (telemetry_limit()).")
      .def("telemetry_estimate", &telemetry_estimate_dict, R"doc(The telemetry the whole run records.

Returns
-------
dict
    Bytes per table (``camera``, ``dynamics``, ``images``, ``states``) and their ``total``, and
    the rows of each (``camera_rows``, ...): the estimate ``max_telemetry_bytes`` is checked
    against.
)doc")
      .def("telemetry_limit", &telemetry_limit, R"doc(The limit ``max_telemetry_bytes`` sets now.

Returns
-------
int
    Bytes (0: no limit; for -1, half the memory available now).
)doc")
      .def_readwrite("record_states", &C::record_states,
                     "Record the full helicopter state (Helicopter.record rows) at every step; default False.")
      .def_readwrite("record_frames", &C::record_frames,
                     "Keep the camera image of every n-th frame in the telemetry (image_t, image_frame, image_pixels), "
                     ">= 0 (0, the default: none).")
      .def("validate", &C::validate, R"doc(Check the whole configuration.

Raises
------
ValueError
    Naming the first bad field (``render.backend``, ``imu.gyro_noise``, ``events[2].time``, ...).
)doc")
      .def("__copy__", [](const C& c) { return C(c); })
      .def("__deepcopy__", [](const C& c, py::dict) { return C(c); }, py::arg("memo"))
      .def_property_readonly("steps_per_frame", &C::steps_per_frame, "Dynamics steps per camera frame, 1 / (dt frame_rate).")
      .def_property_readonly("total_frames", &C::total_frames, "Camera frames in the run.");

  py::class_<ClosedLoop>(m, "ClosedLoop", R"doc(The multi-rate vision-in-the-loop simulation (:ref:`model-scenarios`).

Every camera frame: render the view, run the vision, update the estimators and the outer
loop; every dynamics step in between: the IMU, the inner loops and the nonlinear helicopter in
the wind. Construction trims the helicopter and builds the stages (GIL released). ``run`` and
``step_frame`` run on one thread at a time; a second call, or a command, meanwhile raises
RuntimeError ("busy"); ``telemetry``, ``status``, ``finished``, ``diverged``, ``time`` and
``frame`` may be read from any thread. ``snaphover.Scenario.run`` drives one and returns a
``snaphover.SimResult``.

Parameters
----------
config : snaphover.ClosedLoopConfig
    The run (copied; validated).

Raises
------
ValueError
    For a bad configuration, naming the field.
RuntimeError
    When the renderer cannot start or the vehicle has no hover trim.
)doc")
      .def(py::init<const ClosedLoopConfig&>(), py::arg("config"), py::call_guard<py::gil_scoped_release>())
      .def("run", &ClosedLoop::run, py::arg("n_frames") = -1, py::call_guard<py::gil_scoped_release>(),
           R"doc(Advance up to ``n_frames`` camera frames (GIL released).

Parameters
----------
n_frames : int, default -1
    Frames to run; -1: to the end of the duration.

Returns
-------
int
    The number of frames run (fewer when the run stops: see ``status``).
)doc")
      .def_property_readonly("finished", &ClosedLoop::finished, "Whether the run has ended (its duration, or a stop).")
      .def_property_readonly("running", &ClosedLoop::running, "True while run() or step_frame() is in progress (on any thread).")
      .def_property_readonly("status", &ClosedLoop::status, "'running', 'ok', or why the run stopped.")
      .def_property_readonly("diverged", &ClosedLoop::diverged,
                             "Whether the run stopped early (ground contact, tilt, fly-away, non-finite state, vision lost).")
      .def_property_readonly("vision_losses", &ClosedLoop::vision_losses,
                             "Gaps without a valid flow or snapshot that outlasted max_vision_gap.")
      .def_property_readonly("vision_lost_at", &ClosedLoop::vision_lost_at, "When the first vision loss began, s (NaN: none).")
      .def_property_readonly("vision_lost_time", &ClosedLoop::vision_lost_time,
                             "Time without a vision estimate in the losses (from each gap's last valid frame), s.")
      .def_property_readonly("time", &ClosedLoop::time, "Simulated time, s.")
      .def_property_readonly("frame", &ClosedLoop::frame, "Frames run so far.")
      .def_property_readonly("snapshot_time", &ClosedLoop::snapshot_time, "When the snapshot was taken, s (NaN: not yet).")
      .def_property_readonly("has_snapshot", &ClosedLoop::has_snapshot, "Whether a snapshot has been taken.")
      .def_property_readonly("focal_px", &ClosedLoop::focal_px, "The camera's focal length, px.")
      .def_property_readonly("config", &ClosedLoop::config, "The run's ClosedLoopConfig.")
      .def("take_snapshot", &ClosedLoop::take_snapshot, "Take the snapshot at the next frame.")
      .def("set_position_feedback", &ClosedLoop::set_position_feedback, py::arg("on"),
           "Position feedback on or off from the next frame.")
      .def("set_velocity_feedback", &ClosedLoop::set_velocity_feedback, py::arg("on"),
           "Optic-flow velocity damping on or off from the next frame.")
      .def("set_horizontal_source", &ClosedLoop::set_horizontal_source, py::arg("source"),
           "The outer loop's :class:`~snaphover.HorizontalSource` from the next frame.")
      .def("set_height_target", &ClosedLoop::set_height_target, py::arg("height"),
           "A new target height, m (> 0); the reference moves to it at climb_rate.")
      .def("set_estimate",
           [](ClosedLoop& s, const py::object& position_ne, const py::object& velocity_ne, std::optional<double> height,
              std::optional<double> climb_rate) {
             s.set_estimate(optional_vector2(position_ne, "position_ne"), optional_vector2(velocity_ne, "velocity_ne"),
                            height, climb_rate);
           },
           py::arg("position_ne") = py::none(),
           py::arg("velocity_ne") = py::none(), py::arg("height") = py::none(), py::arg("climb_rate") = py::none(),
           R"doc(A user estimate for the external sources, used from the next frame.

A part not given keeps its last value (before the first: the initial position, at rest, at
the initial height).

Parameters
----------
position_ne : (2,) float, optional
    Position (north, east), m.
velocity_ne : (2,) float, optional
    Velocity (north, east), m/s.
height : float, optional
    Height, m (> 0).
climb_rate : float, optional
    Climb rate, m/s (up).

Raises
------
ValueError
    For a bad value (nothing changes).
)doc")
      .def("set_attitude_command", &ClosedLoop::set_attitude_command, py::arg("roll"), py::arg("pitch"),
           py::arg("yaw"), py::arg("height") = py::none(),
           "A user outer loop from the next frame on: roll and pitch command (rad, abs < max_attitude) and heading "
           "reference (rad), height reference (m) if given; the built-in attitude, heading and height loops fly it. "
           "Holds until replaced or cleared.")
      .def("clear_attitude_command", &ClosedLoop::clear_attitude_command, "Back to the built-in outer loop.")
      .def("set_controls",
           [](ClosedLoop& s, double d_lon, double d_lat, double rotor_speed, double tail_thrust) {
             s.set_controls(Controls{d_lon, d_lat, rotor_speed, tail_thrust});
           },
           py::arg("d_lon"), py::arg("d_lat"), py::arg("rotor_speed"), py::arg("tail_thrust"),
           "Raw servo commands from the next frame on (rad, rad, rad/s, N; within the servo limits), instead of "
           "the controller; they hold until replaced or cleared.")
      .def("clear_controls", &ClosedLoop::clear_controls, "Back to the built-in controller.")
      .def_property_readonly("external_estimate", &ClosedLoop::external_estimate,
                             "The :class:`~snaphover.ExternalEstimate` the external sources use now.")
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
          R"doc(Advance exactly one camera frame (the same telemetry as run(), bit for bit).

Returns
-------
snaphover.FrameObservation

Raises
------
RuntimeError
    With the status, once the run has finished or diverged.
)doc")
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
      }, R"doc(All telemetry channels so far, consistent even while run() goes on in another thread.

The arrays are read-only views of the loop's own rows (no copy), which stay valid and unchanged
after the loop runs on or is gone.

Returns
-------
dict
    ``{name: numpy.ndarray}``: the camera-rate channels, ``dyn_*`` at the dynamics rate (with
    ``config.record_dynamics``, every ``config.record_dynamics_every``-th step), and with
    ``config.record_frames`` the kept images: ``image_t`` (s), ``image_frame``,
    ``image_pixels`` (n, rows, cols) uint8.
)doc")
      .def_property_readonly("timing", [](const ClosedLoop& s) {
        const ClosedLoopTiming& t = s.timing();
        py::dict d;
        ClosedLoopTiming::for_each_field([&d, &t](const char* name, auto member) { d[name] = t.*member; });
        return d;
      }, "Wall-clock split of the time spent in run(), a dict of s (render, vision, dynamics, ...) and counts.")
      .def_property_readonly("image", [](const ClosedLoop& s) {
        const auto& img = s.image();
        const auto& c = s.config();
        if (img.empty()) return py::array_t<std::uint8_t>(0);
        py::array_t<std::uint8_t> a({c.camera_height, c.camera_width});
        std::memcpy(a.mutable_data(), img.data(), img.size());
        return a;
      }, "The latest camera frame, uint8 (rows, cols); empty without a camera.")
      .def_property_readonly("dynamics_steps", &ClosedLoop::dynamics_steps, "Dynamics steps done.")
      .def_property_readonly("gl_info", [](const ClosedLoop& s) -> py::object {
        const GlInfo* info = s.gl_info();
        if (info == nullptr) return py::none();
        py::dict d;
        d["backend"] = info->backend;
        d["vendor"] = info->vendor;
        d["renderer"] = info->renderer;
        d["version"] = info->version;
        return std::move(d);
      }, "The camera's renderer: a dict of str (backend, vendor, renderer, version); None without a camera.")
      .def_property_readonly("state_history", [](py::object self) {
        // A read-only view (no copy) that keeps the loop alive: the rows are reserved for the
        // whole run at construction, so they never move, and rows written never change.
        const auto& h = self.cast<const ClosedLoop&>().state_history();
        const auto rows = static_cast<py::ssize_t>(h.size() / kNumRecorded);
        py::array_t<double> a({rows, static_cast<py::ssize_t>(kNumRecorded)}, h.data(), self);
        py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
        return a;
      }, "(rows, 20) Helicopter.record rows (config.record_states), a read-only view: the initial "
         "state, then one row per dynamics step.")
      .def_property_readonly("trim_controls", [](const ClosedLoop& s) { return s.trim().controls.vector(); },
                             "The initial trim's controls (d_lon, d_lat, rotor_speed, tail_thrust), rad, rad, rad/s, N.")
      .def_property_readonly("trim_euler", [](const ClosedLoop& s) { return s.trim().state.euler; },
                             "The initial trim's (roll, pitch, yaw), rad.");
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
