// Bindings of env/ (Dryden turbulence, rotor vibration) and common/random.hpp. Types only.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <sstream>

#include "bindings/bindings.hpp"
#include "common/check.hpp"
#include "common/constants.hpp"
#include "common/random.hpp"
#include "env/dryden.hpp"
#include "env/vibration.hpp"

namespace py = pybind11;

namespace snaphover::bindings {
namespace {

void check_count(py::ssize_t n) {
  if (n < 0) fail("n must be non-negative, got ", n);
}

// n draws of `fill` (Rng::fill_uniform or fill_normal) into a new array. The GIL stays held:
// it serialises the calls of one Rng (its thread rule; a draw costs nanoseconds).
py::array_t<double> draw_array(Rng& rng, py::ssize_t n, void (Rng::*fill)(double*, std::size_t)) {
  check_count(n);
  py::array_t<double> out(n);
  (rng.*fill)(out.mutable_data(), static_cast<std::size_t>(n));
  return out;
}

}  // namespace

void bind_env(py::module_& m) {
  py::class_<Rng>(m, "Rng", R"doc(Seeded random stream, bit-identical on every platform.

xoshiro256** seeded by splitmix64; ``stream`` selects a substream 2^128 steps apart (jumps);
normals by Marsaglia's polar method with a portable logarithm. The turbulence, IMU noise and
every other random draw of the simulator come from it.

Parameters
----------
seed : int, default 0
    Seed, 0 to 2^64 - 1.
stream : int, default 0
    Substream number, 0 to 2^64 - 1 (each costs one jump at construction).

Examples
--------
>>> import snaphover as sh
>>> a, b = sh.Rng(seed=1), sh.Rng(seed=1)
>>> bool((a.normal(4) == b.normal(4)).all())
True
)doc")
      .def(py::init<std::uint64_t, std::uint64_t>(), py::arg("seed") = 0, py::arg("stream") = 0)
      .def("reseed", &Rng::reseed, py::arg("seed"), py::arg("stream") = 0,
           "Restart the stream of (``seed``, ``stream``) from its beginning.")
      .def("next_u64", &Rng::next_u64, "The next 64 raw bits, an int in [0, 2^64).")
      .def("jump", &Rng::jump, "Advance by 2^128 steps (to the next substream).")
      .def("uniform", [](Rng& r) { return r.uniform(); }, "One uniform draw on [0, 1) (the top 53 bits).")
      .def("uniform", [](Rng& r, py::ssize_t n) { return draw_array(r, n, &Rng::fill_uniform); },
           py::arg("n"), "``n`` uniform draws on [0, 1) as a float array of shape (n,); ValueError for n < 0.")
      .def("normal", [](Rng& r) { return r.normal(); }, "One standard normal draw.")
      .def("normal", [](Rng& r, py::ssize_t n) { return draw_array(r, n, &Rng::fill_normal); },
           py::arg("n"), "``n`` standard normal draws as a float array of shape (n,); ValueError for n < 0.");
  m.attr("HOVER_HEIGHT") = kHoverHeight;
  m.def("derived_seed", &derived_seed, py::arg("seed"), py::arg("stream"), R"doc(A component's seed from a run's seed and a stream number (one splitmix64 step).

Parameters
----------
seed, stream : int
    0 to 2^64 - 1.

Returns
-------
int
)doc");
  m.def("_deterministic_log", py::vectorize(&deterministic_log),
        "The portable natural logarithm used by Rng.normal (exposed for tests).");

  py::enum_<GustConvection>(m, "GustConvection", R"doc(How the gust field is convected past the vehicle (:ref:`model-dryden`).

``fixed``: at V = max(airspeed, abs(mean wind)) for the whole run (MIL-F-8785C's frozen field);
``airspeed``: at the vehicle's airspeed as it flies, at least ``airspeed_floor``.
)doc")
      .value("fixed", GustConvection::Fixed)
      .value("airspeed", GustConvection::Airspeed);

  py::class_<DrydenParams>(m, "DrydenParams", R"doc(Settings of the MIL-F-8785C low-altitude Dryden turbulence (:ref:`model-dryden`).

The plain settings behind :class:`snaphover.Dryden` and ``ClosedLoopConfig.wind``; SI units.
``DrydenParams()`` has the defaults, except that ``span`` is 0 (not given: the closed loop uses
its vehicle's rotor diameter; a generator of its own needs a positive span).
:meth:`validate` raises ValueError naming a bad field.
)doc")
      .def(py::init<>())
      .def_static(
          "fields",
          [] {
            py::list out;
            DrydenParams::for_each_field([&out](const char* name, auto) { out.append(name); });
            return py::tuple(out);
          },
          "The field names, in order (a tuple of str).")
      .def_readwrite("w20", &DrydenParams::w20,
                     "Wind speed at 20 ft (6.1 m), m/s, >= 0; sets sigma_w = 0.1 w20; default 5.")
      .def_readwrite("height", &DrydenParams::height,
                     "Height above ground, m, 0 to 304.8 (1000 ft); raised to min_model_height in the formulas; default 1.")
      .def_readwrite("airspeed", &DrydenParams::airspeed,
                     "Air speed, m/s, >= 0: the convection speed with abs(mean wind) (with convection 'airspeed', the "
                     "initial one); default 5.")
      .def_readwrite("convection", &DrydenParams::convection,
                     "A :class:`~snaphover.GustConvection`: 'fixed' (at max(airspeed, abs(mean wind))) or 'airspeed' "
                     "(the vehicle's airspeed as it flies, at least airspeed_floor); default 'fixed'.")
      .def_readwrite("airspeed_floor", &DrydenParams::airspeed_floor,
                     "The least convection speed with convection 'airspeed', m/s, in (0, 1000]; default 0.5.")
      .def_readwrite("min_model_height", &DrydenParams::min_model_height,
                     "The height below which the formulas use this one, m, 0 to 304.8 (MIL-F-8785C: 10 ft = 3.048 m, "
                     "the default; 0: the true height).")
      .def_readwrite("vertical_gusts", &DrydenParams::vertical_gusts,
                     "False: no vertical gust (w = 0; the rotor's inflow sees none); default True.")
      .def_readwrite("horizontal_gusts", &DrydenParams::horizontal_gusts,
                     "False: no horizontal gust (u = v = 0); default True.")
      .def_readwrite("seed", &DrydenParams::seed, "Seed of the generator's Rng, 0 to 2^64 - 1; default 0.")
      .def_readwrite("mean_wind_ned", &DrydenParams::mean_wind_ned,
                     "Steady wind (north, east, down), m/s, finite (3,); not part of the gust (the closed loop adds "
                     "it); default zero.")
      .def_readwrite("span", &DrydenParams::span,
                     "Span b of the rotational gusts, m, > 0 (the vehicle's rotor diameter 2R); 0: not given.")
      .def("validate", &DrydenParams::validate, R"doc(Check every field.

Raises
------
ValueError
    Naming the bad field (``DrydenParams.<field>``).
)doc")
      .def("__repr__", [](const DrydenParams& p) {
        std::ostringstream s;
        s << "DrydenParams(w20=" << p.w20 << ", height=" << p.height << ", airspeed=" << p.airspeed
          << ", convection='" << gust_convection_name(p.convection) << "', airspeed_floor=" << p.airspeed_floor
          << ", min_model_height=" << p.min_model_height << ", vertical_gusts=" << (p.vertical_gusts ? "True" : "False")
          << ", horizontal_gusts=" << (p.horizontal_gusts ? "True" : "False")
          << ", seed=" << p.seed << ", mean_wind_ned=(" << p.mean_wind_ned.x() << ", " << p.mean_wind_ned.y()
          << ", " << p.mean_wind_ned.z() << "), span=" << p.span << ")";
        return s.str();
      });

  py::class_<DrydenScales>(m, "DrydenScales", R"doc(The Dryden model's derived numbers for one DrydenParams (read-only).

From ``dryden_scales`` or ``Dryden.scales``: intensities, scale lengths and time
constants of the (u, v, w) gusts in wind axes, and of the rotational gusts (:ref:`model-dryden`).
)doc")
      .def_readonly("model_height", &DrydenScales::model_height,
                    "The height the formulas use, max(height, min_model_height), m.")
      .def_readonly("convection_speed", &DrydenScales::convection_speed,
                    "Convection speed V, m/s: max(airspeed, abs(mean wind)) (convection 'airspeed': the initial one).")
      .def_readonly("sigma", &DrydenScales::sigma, "Intensities (sigma_u, sigma_v, sigma_w), m/s (3,).")
      .def_readonly("scale_length", &DrydenScales::scale_length, "Scale lengths (L_u, L_v, L_w), m (3,).")
      .def_readonly("time_constant", &DrydenScales::time_constant, "Time constants L / V of (u, v, w), s (3,).")
      .def_readonly("u_axis_ne", &DrydenScales::u_axis_ne,
                    "Unit (north, east) direction of the longitudinal gust u (2,): the mean wind's, or north.")
      .def_readonly("rate_time_constant", &DrydenScales::rate_time_constant,
                    "Time constants (4b/(pi V), 4b/(pi V), 3b/(pi V)) of the rotational gusts (p, q, r), s (3,).")
      .def_readonly("sigma_rates", &DrydenScales::sigma_rates,
                    "Stationary standard deviations of the rotational gusts (p, q, r), rad/s (3,).");
  m.def("dryden_scales", &dryden_scales, py::arg("params"), R"doc(The derived intensities, scale lengths and convection speed of ``params``.

Parameters
----------
params : DrydenParams
    Valid settings (a positive span).

Returns
-------
DrydenScales
)doc");
  m.def(
      "dryden_psd", py::overload_cast<const DrydenScales&, const Eigen::VectorXd&>(&dryden_psd),
      py::arg("scales"), py::arg("frequency_hz"), R"doc(Analytic one-sided power spectral densities of the gusts (u, v, w) per Hz.

Parameters
----------
scales : DrydenScales
frequency_hz : (n,) float
    Frequencies, Hz, >= 0.

Returns
-------
numpy.ndarray
    (n, 3), (m/s)^2/Hz, one row per frequency; the integral over [0, inf) is sigma^2.
)doc");
  m.def(
      "dryden_rate_psd", py::overload_cast<const DrydenScales&, const Eigen::VectorXd&>(&dryden_rate_psd),
      py::arg("scales"), py::arg("frequency_hz"), R"doc(Analytic one-sided PSDs of the rotational gusts (p, q, r) per Hz.

Parameters
----------
scales : DrydenScales
frequency_hz : (n,) float
    Frequencies, Hz, >= 0.

Returns
-------
numpy.ndarray
    (n, 3), (rad/s)^2/Hz, one row per frequency.
)doc");

  py::class_<Dryden>(m, "DrydenGenerator", R"doc(Exactly discretised Dryden gust generator with a fixed step (:ref:`model-dryden`).

Each filter is discretised once (matrix exponential, Van Loan's noise covariance), so the
series has the Dryden autocovariance at the sample instants for any step; the initial state is
drawn from the stationary distribution. ``snaphover.Dryden.generator(dt)`` makes one. One call
at a time: a call from another thread while :meth:`sample` runs raises RuntimeError.

Parameters
----------
params : DrydenParams
    Valid settings (a positive span).
dt : float
    The step, s (> 0).

Raises
------
ValueError
    For bad settings or step.
)doc")
      .def(py::init<const DrydenParams&, double>(), py::arg("params"), py::arg("dt"))
      .def("reset", &Dryden::reset, "Restart from the seed: the same series again.")
      .def("step", &Dryden::step, "Advance ``dt``; returns the gust in NED (north, east, down), m/s (3,).")
      .def("step_wind_axes", &Dryden::step_wind_axes, "Advance ``dt``; returns the gust (u, v, w) in wind axes, m/s (3,).")
      .def("set_convection_speed", &Dryden::set_convection_speed, py::arg("speed"), R"doc(Set the convection speed from the next step on (convection 'airspeed' only).

Parameters
----------
speed : float
    m/s, 0 to 1000; raised to ``airspeed_floor``. The filters are re-discretised, the field kept.

Raises
------
ValueError
    With convection 'fixed', or for a speed out of range.
)doc")
      .def_property_readonly("convection_speed", &Dryden::convection_speed, "The convection speed now, m/s.")
      .def("gust_ned", &Dryden::gust_ned, "The current gust in NED, m/s (3,), without advancing.")
      .def("gust_wind_axes", &Dryden::gust_wind_axes, "The current gust (u, v, w) in wind axes, m/s (3,), without advancing.")
      .def("rates_ned", &Dryden::rates_ned, "The current rotational gust about NED axes, rad/s (3,).")
      .def("rates_wind_axes", &Dryden::rates_wind_axes, "The current rotational gust (p, q, r) about the wind axes, rad/s (3,).")
      .def("sample", &Dryden::sample, py::arg("n"), py::arg("ned") = false, py::arg("rates") = false,
           py::call_guard<py::gil_scoped_release>(), R"doc(``n`` consecutive steps (the GIL released).

Parameters
----------
n : int
    Number of steps, >= 0.
ned : bool, default False
    Gusts in NED instead of wind axes.
rates : bool, default False
    Also return the rotational gusts.

Returns
-------
numpy.ndarray
    (n, 3) gusts (u, v, w), m/s, or (n, 6) with the rotational gusts (p, q, r), rad/s.
)doc")
      .def_property_readonly("params", &Dryden::params, "The settings, a :class:`~snaphover.wind.DrydenParams`.")
      .def_property_readonly("scales", &Dryden::scales, "The derived :class:`~snaphover.wind.DrydenScales`.")
      .def_property_readonly("dt", &Dryden::dt, "The step, s.")
      .def_property_readonly("time", &Dryden::time, "Time since the start or the last reset, s.")
      .def_property_readonly("running", &Dryden::running, "True while a call (sample()) is in progress on another thread.");

  py::class_<VibrationParams>(m, "VibrationParams", R"doc(Settings of the once-per-rev rotor vibration of the camera pose (:ref:`model-vibration`).

The plain settings behind :class:`snaphover.Vibration` and ``ClosedLoopConfig.vibration``.
:meth:`validate` raises ValueError naming a bad field.
)doc")
      .def(py::init<>())
      .def_static(
          "fields",
          [] {
            py::list out;
            VibrationParams::for_each_field([&out](const char* name, auto) { out.append(name); });
            return py::tuple(out);
          },
          "The field names, in order (a tuple of str).")
      .def_readwrite("horizontal_accel", &VibrationParams::horizontal_accel,
                     "Amplitude on body x and on body y (in quadrature), m/s^2, >= 0; default 2 g.")
      .def_readwrite("vertical_accel", &VibrationParams::vertical_accel,
                     "Amplitude on body z, m/s^2, >= 0; default 3 g.")
      .def_readwrite("frequency_hz", &VibrationParams::frequency_hz,
                     "Frequency, Hz, >= 0; 0 (the default): the rotor speed / (2 pi).")
      .def_readwrite("horizontal_phase", &VibrationParams::horizontal_phase, "Phase of the horizontal vibration, rad, finite; default 0.")
      .def_readwrite("vertical_phase", &VibrationParams::vertical_phase, "Phase of the vertical vibration, rad, finite; default 0.")
      .def("validate", &VibrationParams::validate, R"doc(Check every field.

Raises
------
ValueError
    Naming the bad field (``VibrationParams.<field>``).
)doc");
  m.attr("STANDARD_GRAVITY") = kStandardGravity;

  py::class_<Vibration>(m, "VibrationModel", R"doc(The once-per-rev camera vibration of one VibrationParams at one rotor speed.

Offsets in body axes, applied only to the pose the camera is rendered from
(:ref:`model-vibration`). ``snaphover.Vibration.model`` makes one.

Parameters
----------
params : VibrationParams
rotor_speed : float
    Rotor speed, rad/s (> 0); sets the frequency when ``params.frequency_hz`` is 0.
)doc")
      .def(py::init<const VibrationParams&, double>(), py::arg("params"), py::arg("rotor_speed"))
      .def_property_readonly("frequency_hz", &Vibration::frequency_hz, "The vibration frequency, Hz.")
      .def_property_readonly("amplitude", &Vibration::amplitude,
                             "Displacement amplitudes (x, y, z), body axes, m (3,): A / (2 pi f)^2.")
      .def_property_readonly("params", &Vibration::params, "The settings, a :class:`~snaphover.wind.VibrationParams`.")
      .def("offset_body", py::overload_cast<const Eigen::VectorXd&>(&Vibration::offset_body, py::const_), py::arg("t"),
           "Camera offsets at the times ``t`` (s, shape (n,)): (n, 3), body axes, m.")
      .def("acceleration_body", py::overload_cast<const Eigen::VectorXd&>(&Vibration::acceleration_body, py::const_),
           py::arg("t"), "Accelerations at the times ``t`` (s, shape (n,)): (n, 3), body axes, m/s^2.");
}

}  // namespace snaphover::bindings
