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
  py::class_<Rng>(m, "Rng",
                  "Seeded xoshiro256** stream, bit-identical on every platform (splitmix64 seeding,\n"
                  "jump-separated substreams, Marsaglia polar normals with a portable logarithm).")
      .def(py::init<std::uint64_t, std::uint64_t>(), py::arg("seed") = 0, py::arg("stream") = 0)
      .def("reseed", &Rng::reseed, py::arg("seed"), py::arg("stream") = 0)
      .def("next_u64", &Rng::next_u64, "The next 64 raw bits.")
      .def("jump", &Rng::jump, "Advance by 2^128 steps.")
      .def("uniform", [](Rng& r) { return r.uniform(); }, "Uniform on [0, 1) (top 53 bits).")
      .def("uniform", [](Rng& r, py::ssize_t n) { return draw_array(r, n, &Rng::fill_uniform); },
           py::arg("n"), "n uniforms on [0, 1).")
      .def("normal", [](Rng& r) { return r.normal(); }, "Standard normal.")
      .def("normal", [](Rng& r, py::ssize_t n) { return draw_array(r, n, &Rng::fill_normal); },
           py::arg("n"), "n standard normals.");
  m.attr("HOVER_HEIGHT") = kHoverHeight;
  m.def("derived_seed", &derived_seed, py::arg("seed"), py::arg("stream"),
        "A component's seed from a run's seed and a stream number (one splitmix64 step).");
  m.def("_deterministic_log", py::vectorize(&deterministic_log),
        "The portable natural logarithm used by Rng.normal (exposed for tests).");

  py::enum_<GustConvection>(m, "GustConvection", "How the gust field is convected past the vehicle.")
      .value("fixed", GustConvection::Fixed)
      .value("airspeed", GustConvection::Airspeed);

  py::class_<DrydenParams>(m, "DrydenParams", "MIL-F-8785C low-altitude Dryden turbulence settings (SI).")
      .def(py::init<>())
      .def_static(
          "fields",
          [] {
            py::list out;
            DrydenParams::for_each_field([&out](const char* name, auto) { out.append(name); });
            return py::tuple(out);
          },
          "The field names, in order.")
      .def_readwrite("w20", &DrydenParams::w20, "Wind speed at 20 ft, m/s (sigma_w = 0.1 W20).")
      .def_readwrite("height", &DrydenParams::height,
                     "Height above ground, m (raised to min_model_height in the formulas).")
      .def_readwrite("airspeed", &DrydenParams::airspeed,
                     "Air speed, m/s (convection speed with |mean wind|; with convection 'airspeed', the initial one).")
      .def_readwrite("convection", &DrydenParams::convection,
                     "'fixed' (at max(airspeed, |mean wind|)) or 'airspeed' (the vehicle's airspeed as it flies, at "
                     "least airspeed_floor; the closed loop sets it every frame).")
      .def_readwrite("airspeed_floor", &DrydenParams::airspeed_floor,
                     "The least convection speed with convection 'airspeed', m/s.")
      .def_readwrite("min_model_height", &DrydenParams::min_model_height,
                     "The height below which the formulas use this one, m (MIL-F-8785C: 10 ft = 3.048 m; 0: the "
                     "true height).")
      .def_readwrite("vertical_gusts", &DrydenParams::vertical_gusts,
                     "False: no vertical gust (w = 0; the rotor's inflow sees none).")
      .def_readwrite("horizontal_gusts", &DrydenParams::horizontal_gusts, "False: no horizontal gust (u = v = 0).")
      .def_readwrite("seed", &DrydenParams::seed)
      .def_readwrite("mean_wind_ned", &DrydenParams::mean_wind_ned, "Steady wind (N, E, D), m/s.")
      .def_readwrite("span", &DrydenParams::span, "Span b of the rotational gusts, m (rotor diameter).")
      .def("validate", &DrydenParams::validate)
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

  py::class_<DrydenScales>(m, "DrydenScales", "Derived Dryden intensities, scale lengths and convection speed.")
      .def_readonly("model_height", &DrydenScales::model_height)
      .def_readonly("convection_speed", &DrydenScales::convection_speed)
      .def_readonly("sigma", &DrydenScales::sigma)
      .def_readonly("scale_length", &DrydenScales::scale_length)
      .def_readonly("time_constant", &DrydenScales::time_constant)
      .def_readonly("u_axis_ne", &DrydenScales::u_axis_ne)
      .def_readonly("rate_time_constant", &DrydenScales::rate_time_constant)
      .def_readonly("sigma_rates", &DrydenScales::sigma_rates);
  m.def("dryden_scales", &dryden_scales, py::arg("params"));
  m.def(
      "dryden_psd", py::overload_cast<const DrydenScales&, const Eigen::VectorXd&>(&dryden_psd),
      py::arg("scales"), py::arg("frequency_hz"),
      "One-sided PSD of (u, v, w) per Hz, (m/s)^2/Hz, one row per frequency.");
  m.def(
      "dryden_rate_psd", py::overload_cast<const DrydenScales&, const Eigen::VectorXd&>(&dryden_rate_psd),
      py::arg("scales"), py::arg("frequency_hz"),
      "One-sided PSD of the rotational gusts (p, q, r) per Hz, (rad/s)^2/Hz, one row per frequency.");

  py::class_<Dryden>(m, "DrydenGenerator", "Exactly discretised Dryden gust generator with a fixed step dt.")
      .def(py::init<const DrydenParams&, double>(), py::arg("params"), py::arg("dt"))
      .def("reset", &Dryden::reset)
      .def("step", &Dryden::step, "Advance dt; the gust in NED, m/s.")
      .def("step_wind_axes", &Dryden::step_wind_axes, "Advance dt; the gust (u, v, w) in wind axes, m/s.")
      .def("set_convection_speed", &Dryden::set_convection_speed, py::arg("speed"),
           "convection 'airspeed' only: the convection speed from the next step on, m/s (raised to "
           "airspeed_floor); the filters are re-discretised, the field kept.")
      .def_property_readonly("convection_speed", &Dryden::convection_speed, "The convection speed now, m/s.")
      .def("gust_ned", &Dryden::gust_ned)
      .def("gust_wind_axes", &Dryden::gust_wind_axes)
      .def("rates_ned", &Dryden::rates_ned, "The current rotational gust about NED axes, rad/s.")
      .def("rates_wind_axes", &Dryden::rates_wind_axes, "The current rotational gust (p, q, r), rad/s.")
      .def("sample", &Dryden::sample, py::arg("n"), py::arg("ned") = false, py::arg("rates") = false,
           py::call_guard<py::gil_scoped_release>(),
           "n consecutive steps as an (n, 3) array (u, v, w), m/s, or (n, 6) with (p, q, r), rad/s.")
      .def_property_readonly("params", &Dryden::params)
      .def_property_readonly("scales", &Dryden::scales)
      .def_property_readonly("dt", &Dryden::dt)
      .def_property_readonly("time", &Dryden::time)
      .def_property_readonly("running", &Dryden::running, "a call (sample()) is in progress on another thread");

  py::class_<VibrationParams>(m, "VibrationParams", "Rotor vibration of the camera pose.")
      .def(py::init<>())
      .def_static(
          "fields",
          [] {
            py::list out;
            VibrationParams::for_each_field([&out](const char* name, auto) { out.append(name); });
            return py::tuple(out);
          },
          "The field names, in order.")
      .def_readwrite("horizontal_accel", &VibrationParams::horizontal_accel, "m/s^2 on body x and y.")
      .def_readwrite("vertical_accel", &VibrationParams::vertical_accel, "m/s^2 on body z.")
      .def_readwrite("frequency_hz", &VibrationParams::frequency_hz, "Hz; 0 means rotor speed / (2 pi).")
      .def_readwrite("horizontal_phase", &VibrationParams::horizontal_phase, "rad")
      .def_readwrite("vertical_phase", &VibrationParams::vertical_phase, "rad")
      .def("validate", &VibrationParams::validate);
  m.attr("STANDARD_GRAVITY") = kStandardGravity;

  py::class_<Vibration>(m, "VibrationModel", "Once-per-rev camera vibration (offset in body axes).")
      .def(py::init<const VibrationParams&, double>(), py::arg("params"), py::arg("rotor_speed"))
      .def_property_readonly("frequency_hz", &Vibration::frequency_hz)
      .def_property_readonly("amplitude", &Vibration::amplitude)
      .def_property_readonly("params", &Vibration::params)
      .def("offset_body", py::overload_cast<const Eigen::VectorXd&>(&Vibration::offset_body, py::const_), py::arg("t"),
           "Offsets (m, body axes) at the times t (s), one row each.")
      .def("acceleration_body", py::overload_cast<const Eigen::VectorXd&>(&Vibration::acceleration_body, py::const_),
           py::arg("t"), "Accelerations (m/s^2, body axes) at the times t (s), one row each.");
}

}  // namespace snaphover::bindings
