// Bindings of model/: parameters, controls, state, trim, Jacobians and the Helicopter.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "bindings/bindings.hpp"
#include "common/check.hpp"
#include "model/helicopter.hpp"

namespace py = pybind11;

namespace snaphover::bindings {
namespace {

using ParamsClass = py::class_<HelicopterParams>;

std::vector<std::string>& param_fields() {
  static std::vector<std::string> names;
  return names;
}

// A number as the docstrings print it: %g without the exponent's '+' and leading zeros (1e7).
std::string number_text(double value) {
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  std::string s = buffer;
  const auto e = s.find('e');
  if (e == std::string::npos) return s;
  std::string exponent = s.substr(e + 1);
  const bool negative = exponent[0] == '-';
  exponent.erase(0, 1);
  exponent.erase(0, std::min(exponent.find_first_not_of('0'), exponent.size() - 1));
  return s.substr(0, e) + "e" + (negative ? "-" : "") + exponent;
}

// The docstring text of a field's default value.
template <typename T>
std::string default_text(const T& value) {
  if constexpr (std::is_same_v<T, bool>) return value ? "True" : "False";
  else if constexpr (std::is_same_v<T, Drivetrain>) return std::string("'") + drivetrain_name(value) + "'";
  else if constexpr (std::is_same_v<T, int>) return std::to_string(value);
  else return number_text(value);
}

// What validate() accepts for the fields without a plausible range (HelicopterParams::validate,
// restated for the docstrings).
const char* field_rule(const std::string& name) {
  if (name == "blade_pitch") return "finite, abs(blade_pitch) < 0.5 rad";
  if (name == "cyclic_limit" || name == "cyclic_rate_limit" || name == "rotor_speed_max" ||
      name == "rotor_speed_rate_limit" || name == "tail_thrust_limit" || name == "tail_thrust_rate_limit")
    return "> 0; inf: no limit";
  if (name == "rotor_speed_min") return ">= 0 and below rotor_speed_max";
  return "";
}

// One line per field: the core's description and unit, what validate() accepts (the plausible
// range of for_each_range, or the field's rule) and the default.
template <typename T>
const char* field_doc(const char* name, T HelicopterParams::*member, const char* doc) {
  static std::deque<std::string> docs;  // pybind11 keeps the pointer
  std::string text = doc;
  std::string accepted = field_rule(name);
  HelicopterParams::for_each_range([&](const char*, auto listed, auto lo, auto hi, const char* unit) {
    if constexpr (std::is_same_v<decltype(listed), T HelicopterParams::*>) {
      if (listed == member) {
        const std::string u = unit;
        accepted = "in [" + number_text(lo) + ", " + number_text(hi) + "]" +
                   (u.empty() ? "" : " " + u.substr(0, u.find(" (")));
      }
    }
  });
  if (!accepted.empty()) text += "; " + accepted;
  text += "; default " + default_text(HelicopterParams{}.*member) + ".";
  docs.push_back(text);
  return docs.back().c_str();
}

// A field whose setter is HelicopterParams::set: a bad value raises ValueError naming the field
// and leaves the object unchanged (the rule is the core's).
template <typename T>
void add_field(ParamsClass& cls, const char* name, T HelicopterParams::*member, const char* core_doc) {
  param_fields().emplace_back(name);
  const char* doc = field_doc(name, member, core_doc);
  if constexpr (std::is_same_v<T, Drivetrain>) {
    // By name in Python: 'dc_motor' or 'ideal'.
    cls.def_property(
        name, [member](const HelicopterParams& p) { return std::string(drivetrain_name(p.*member)); },
        [member](HelicopterParams& p, const std::string& value) { p.set(member, drivetrain_from_name(value.c_str())); },
        doc);
  } else {
    cls.def_property(
        name, [member](const HelicopterParams& p) { return p.*member; },
        [member](HelicopterParams& p, T value) { p.set(member, value); }, doc);
  }
}

// A field's old name: reads and writes it with a DeprecationWarning naming the new one.
template <typename Class, typename T>
void deprecated_alias(py::class_<Class>& cls, const char* old_name, const char* new_name, T Class::*member) {
  const std::string qualified_old = std::string(cls.attr("__name__").template cast<std::string>()) + "." + old_name;
  cls.def_property(
      old_name,
      [member, qualified_old, new_name](const Class& c) {
        warn_renamed(qualified_old.c_str(), new_name);
        return c.*member;
      },
      [member, qualified_old, new_name](Class& c, const T& value) {
        warn_renamed(qualified_old.c_str(), new_name);
        c.*member = value;
      },
      "deprecated: the old name, without the frame");
}

py::dict params_to_dict(const HelicopterParams& p) {
  py::object self = py::cast(p);
  py::dict d;
  for (const auto& name : param_fields()) d[name.c_str()] = self.attr(name.c_str());
  return d;
}

HelicopterParams params_from_kwargs(const py::kwargs& kwargs) {
  py::object self = py::cast(HelicopterParams());
  const py::object fields = py::cast(param_fields());
  for (const auto& item : kwargs) {
    const std::string key = py::str(item.first);
    bool known = false;
    for (const auto& name : param_fields()) known = known || name == key;
    if (!known) throw py::type_error("HelicopterParams has no field '" + key + "'");
    py::setattr(self, key.c_str(), item.second);
  }
  return self.cast<HelicopterParams>();
}

// A 1-D or 2-D float array as a Helicopter::run input (the shape rules are the core's).
Helicopter::StepInput step_input(const py::array_t<double, py::array::c_style | py::array::forcecast>& a,
                                 const char* name) {
  Helicopter::StepInput in;
  if (a.ndim() != 1 && a.ndim() != 2)
    fail(name, " must be a 1-D or 2-D array, got ", a.ndim(), " dimensions");
  in.data = a.data();
  in.one_dimensional = a.ndim() == 1;
  in.rows = a.ndim() == 1 ? 1 : static_cast<long>(a.shape(0));
  in.cols = static_cast<long>(a.shape(a.ndim() - 1));
  return in;
}

template <typename T>
std::string to_repr(const T& value) {
  std::ostringstream s;
  s.precision(10);
  s << value;
  return s.str();
}

}  // namespace

void bind_model(py::module_& m) {
  // ---- parameters -------------------------------------------------------------------------
  ParamsClass params(m, "HelicopterParams", R"doc(Parameters of the Revolutor H-610 model (:ref:`model-vehicle`).

``HelicopterParams(**fields)`` starts from the defaults (the paper's vehicle, with the values it
does not give assumed) and sets the named fields. Every field is a settable property in SI
units and radians; a value outside the field's range, or one that breaks a rule between fields
(``rotor_speed_max`` above ``rotor_speed_min``, the hover voltage within ``battery_voltage``,
...), raises ValueError naming the field and leaves the object unchanged. :meth:`fields`
lists the fields in order, :meth:`ranges` their plausible ranges.

Parameters
----------
**fields
    Any field by name (see the properties below), e.g. ``mass=0.12``.

Raises
------
TypeError
    For an unknown field name.
ValueError
    For a bad value, naming the field.

Examples
--------
>>> import snaphover as sh
>>> p = sh.HelicopterParams(mass=0.12)
>>> p.mass, p.rotor_radius
(0.12, 0.175)
)doc");
  params.def(py::init([](const py::kwargs& kw) { return params_from_kwargs(kw); }));
  HelicopterParams::for_each_field([&params](const char* name, auto member, const char* doc) {
    add_field(params, name, member, doc);
  });
  params.def("validate", &HelicopterParams::validate, R"doc(Check every field and the rules between them.

Raises
------
ValueError
    Naming the first bad field and its value.
)doc");
  params.def("to_dict", &params_to_dict, R"doc(The fields as a dict, in :meth:`fields` order.

Returns
-------
dict
    ``{name: value}``; ``HelicopterParams(**d)`` rebuilds the object.
)doc");
  params.def_static("fields", [] { return param_fields(); }, R"doc(The names of all fields, in order.

Returns
-------
list of str
)doc");
  params.def_static(
      "ranges",
      [] {
        py::dict d;
        HelicopterParams::for_each_range([&d](const char* name, auto, auto lo, auto hi, const char* unit) {
          d[name] = py::make_tuple(lo, hi, unit);
        });
        return d;
      },
      R"doc(The plausible range of each physical field; validation refuses values outside.

Returns
-------
dict
    ``{name: (min, max, unit)}``. The limits that may be ``inf`` (off) are not listed.
)doc");
  params.def("__repr__", [](const HelicopterParams& p) {
    std::string s = "HelicopterParams(";
    py::dict d = params_to_dict(p);
    bool first = true;
    for (const auto& item : d) {
      s += (first ? "" : ", ") + std::string(py::str(item.first)) + "=" + std::string(py::repr(item.second));
      first = false;
    }
    return s + ")";
  });
  params.def("__eq__", [](const HelicopterParams& a, const HelicopterParams& b) {
    return params_to_dict(a).equal(params_to_dict(b));
  });
  params.def(py::pickle([](const HelicopterParams& p) { return params_to_dict(p); },
                        [](const py::dict& d) { return params_from_kwargs(py::kwargs(d)); }));

  py::class_<RotorConstants>(m, "RotorConstants", R"doc(Constants derived from a :class:`~snaphover.HelicopterParams` (read-only).

The calm-hover numbers are those of uniform inflow at zero advance ratio and zero axial flow
at the rotor speed that carries the weight (:ref:`model-rotor`). ``Helicopter.constants``
returns them.
)doc")
      .def_readonly("disc_area", &RotorConstants::disc_area, "Rotor disc area pi R^2, m^2.")
      .def_readonly("solidity", &RotorConstants::solidity, "Solidity sigma = b c / (pi R), dimensionless.")
      .def_readonly("lock_number", &RotorConstants::lock_number,
                    "Lock number gamma = rho a c R^4 / I_b, dimensionless.")
      .def_readonly("a_sigma", &RotorConstants::a_sigma, "Lift slope times solidity, a sigma, 1/rad.")
      .def_readonly("thrust_scale", &RotorConstants::thrust_scale,
                    "rho pi R^4, kg m: thrust T = C_T thrust_scale Omega^2.")
      .def_readonly("hover_thrust_coefficient", &RotorConstants::hover_thrust_coefficient,
                    "C_T0 of the calm hover, dimensionless.")
      .def_readonly("hover_torque_coefficient", &RotorConstants::hover_torque_coefficient,
                    "C_Q0 = C_T0 lambda0 + sigma Cd0 / 8 of the calm hover, dimensionless.")
      .def_readonly("hover_rotor_speed", &RotorConstants::hover_rotor_speed,
                    "Omega_h = sqrt(m g / (C_T0 thrust_scale)), rad/s: the rotor speed that carries the weight.")
      .def_readonly("hover_torque_per_speed2", &RotorConstants::hover_torque_per_speed2,
                    "Hover torque Q = this Omega^2, N m s^2 (0 without aerodynamics).")
      .def_readonly("motor_resistance", &RotorConstants::motor_resistance,
                    "Winding resistance R_m that gives rotor_speed_tau about the hover, ohm (NaN for the ideal "
                    "drivetrain; :ref:`model-drivetrain`).");

  // ---- controls and state -----------------------------------------------------------------
  py::class_<Controls>(m, "Controls", R"doc(Commands at the servo input, or (as ``HelicopterState.servo``) the servo outputs.

Parameters
----------
d_lon : float, default 0
    Longitudinal cyclic, rad at the rotor (positive tilts the tip-path plane aft).
d_lat : float, default 0
    Lateral cyclic, rad at the rotor (positive tilts the tip-path plane right).
rotor_speed : float, default 0
    Main-rotor speed setpoint, rad/s (>= 0).
tail_thrust : float, default 0
    Tail-rotor thrust setpoint, N along body +y.

Examples
--------
>>> import snaphover as sh
>>> sh.Controls(rotor_speed=300.0, tail_thrust=0.06)
Controls(d_lon=0, d_lat=0, rotor_speed=300, tail_thrust=0.06)
>>> sh.Controls(0.01, 0.0, 300.0, 0.06).to_array().tolist()
[0.01, 0.0, 300.0, 0.06]
)doc")
      .def(py::init([](double d_lon, double d_lat, double rotor_speed, double tail_thrust) {
             return Controls{d_lon, d_lat, rotor_speed, tail_thrust};
           }),
           py::arg("d_lon") = 0.0, py::arg("d_lat") = 0.0, py::arg("rotor_speed") = 0.0,
           py::arg("tail_thrust") = 0.0)
      .def_readwrite("d_lon", &Controls::d_lon, "Longitudinal cyclic, rad at the rotor (+: tip-path plane aft).")
      .def_readwrite("d_lat", &Controls::d_lat, "Lateral cyclic, rad at the rotor (+: tip-path plane right).")
      .def_readwrite("rotor_speed", &Controls::rotor_speed, "Main-rotor speed setpoint, rad/s.")
      .def_readwrite("tail_thrust", &Controls::tail_thrust, "Tail-rotor thrust setpoint, N along body +y.")
      .def("to_array", &Controls::vector, R"doc(The commands as an array.

Returns
-------
numpy.ndarray
    Shape (4,): ``[d_lon, d_lat, rotor_speed, tail_thrust]`` (rad, rad, rad/s, N), the order of
    ``INPUT_NAMES``.
)doc")
      .def("__repr__", [](const Controls& c) {
        return "Controls(d_lon=" + to_repr(c.d_lon) + ", d_lat=" + to_repr(c.d_lat) +
               ", rotor_speed=" + to_repr(c.rotor_speed) + ", tail_thrust=" + to_repr(c.tail_thrust) + ")";
      });

  py::class_<HelicopterState> state_class(m, "HelicopterState", R"doc(The full state of the helicopter model (:ref:`model-frames`).

``HelicopterState()`` is all zeros. ``Helicopter.state`` returns a copy; change its fields and
pass it to ``Helicopter.reset`` to start from it. The 16 continuous states, in the order of
``CONTINUOUS_STATE_NAMES``, are position, body velocity, Euler angles, body rates, the two
flapping angles, the rotor speed and the tail thrust; ``servo`` holds the servo outputs.
The old names ``position``, ``velocity`` and ``rates`` still work with a DeprecationWarning.
)doc");
  state_class.def(py::init<>())
      .def_readwrite("position_ned", &HelicopterState::position_ned,
                     "Position (north, east, down) of the CG, m; z = -height.")
      .def_readwrite("velocity_body", &HelicopterState::velocity_body,
                     "Ground-relative velocity (u, v, w) in body axes, m/s.")
      .def_readwrite("euler", &HelicopterState::euler, "Euler angles (roll, pitch, yaw), 3-2-1, rad.")
      .def_readwrite("rates_body", &HelicopterState::rates_body, "Body rates (p, q, r), rad/s.")
      .def_readwrite("flap_a", &HelicopterState::flap_a, "Longitudinal flapping a: tip-path-plane tilt aft, rad.")
      .def_readwrite("flap_b", &HelicopterState::flap_b, "Lateral flapping b: tip-path-plane tilt right, rad.")
      .def_readwrite("rotor_speed", &HelicopterState::rotor_speed, "Main-rotor speed Omega, rad/s.")
      .def_readwrite("tail_thrust", &HelicopterState::tail_thrust, "Tail-rotor thrust Y_tr, N along body +y.")
      .def_readwrite("servo", &HelicopterState::servo,
                     "The servo outputs (the controls at the rotor), a :class:`~snaphover.Controls`.")
      .def("__repr__", [](const HelicopterState& s) {
        auto v3 = [](const Eigen::Vector3d& v) { return "(" + to_repr(v[0]) + ", " + to_repr(v[1]) + ", " + to_repr(v[2]) + ")"; };
        return "HelicopterState(position_ned=" + v3(s.position_ned) + ", velocity_body=" + v3(s.velocity_body) +
               ", euler=" + v3(s.euler) + ", rates_body=" + v3(s.rates_body) + ", flap_a=" + to_repr(s.flap_a) + ", flap_b=" +
               to_repr(s.flap_b) + ", rotor_speed=" + to_repr(s.rotor_speed) + ", tail_thrust=" +
               to_repr(s.tail_thrust) + ")";
      });
  // The old names, without the frame, kept for one release.
  deprecated_alias(state_class, "position", "HelicopterState.position_ned", &HelicopterState::position_ned);
  deprecated_alias(state_class, "velocity", "HelicopterState.velocity_body", &HelicopterState::velocity_body);
  deprecated_alias(state_class, "rates", "HelicopterState.rates_body", &HelicopterState::rates_body);

  py::class_<RotorOutputs>(m, "RotorOutputs", R"doc(Forces, moments and rotor quantities at one state (read-only).

Returned by ``Helicopter.rotor_outputs``; forces in N and moments in N m, in body axes about
the CG (:ref:`model-rotor`, :ref:`model-drivetrain`).
)doc")
      .def_readonly("force", &RotorOutputs::force, "Aerodynamic and tail-rotor force, body axes, N (3,).")
      .def_readonly("moment", &RotorOutputs::moment, "Moment about the CG, body axes, N m (3,).")
      .def_readonly("thrust", &RotorOutputs::thrust, "Main-rotor thrust T, N.")
      .def_readonly("torque", &RotorOutputs::torque, "Main-rotor aerodynamic torque Q_mr, N m.")
      .def_readonly("shaft_torque", &RotorOutputs::shaft_torque,
                    "The drivetrain's torque on the fuselage about body z, N m: the motor's reaction (dc_motor) or "
                    "Q_mr (ideal).")
      .def_readonly("motor_voltage", &RotorOutputs::motor_voltage, "The ESC's output voltage, V (NaN for the ideal drivetrain).")
      .def_readonly("motor_current", &RotorOutputs::motor_current, "Motor current, A (NaN for the ideal drivetrain).")
      .def_readonly("inflow", &RotorOutputs::inflow, "Induced inflow ratio lambda0, dimensionless.")
      .def_readonly("thrust_coefficient", &RotorOutputs::thrust_coefficient, "Thrust coefficient C_T, dimensionless.")
      .def_readonly("flap_tau", &RotorOutputs::flap_tau,
                    "Flapping time constant 16 / (gamma Omega), s (inf when the rotor is stopped).")
      .def_readonly("blowback", &RotorOutputs::blowback, "Flapping blowback da/du, rad/(m/s).");

  py::class_<Trim>(m, "Trim", R"doc(A hover trim of the nonlinear model (:ref:`model-trim`), read-only.

Made by ``Helicopter.trim_hover``: zero ground velocity and body rates at a height and heading
in a steady wind, with the steady controls that hold it. ``Helicopter.reset(trim)`` starts a
helicopter in it and ``Helicopter.linearize(trim)`` linearises about it.
)doc")
      .def_readonly("state", &Trim::state, "The trimmed :class:`~snaphover.HelicopterState`.")
      .def_readonly("controls", &Trim::controls,
                    "The steady commands (equal to the servo outputs), a :class:`~snaphover.Controls`.")
      .def_readonly("wind_ned", &Trim::wind_ned, "The steady wind of the trim, NED, m/s (3,).")
      .def_readonly("residual", &Trim::residual,
                    "max abs(xdot) of the continuous states at the trim (their units per s); about 1e-12.")
      .def_readonly("iterations", &Trim::iterations, "Newton iterations the solve took.")
      .def_property_readonly("rotor_speed", [](const Trim& t) { return t.state.rotor_speed; }, "Trim rotor speed, rad/s.")
      .def_property_readonly("tail_thrust", [](const Trim& t) { return t.state.tail_thrust; }, "Trim tail thrust, N.")
      .def_property_readonly("euler", [](const Trim& t) { return t.state.euler; }, "Trim (roll, pitch, yaw), rad.")
      .def_property_readonly("roll", [](const Trim& t) { return t.state.euler[0]; }, "Trim roll angle, rad.")
      .def_property_readonly("pitch", [](const Trim& t) { return t.state.euler[1]; }, "Trim pitch angle, rad.")
      .def_property_readonly("flap_a", [](const Trim& t) { return t.state.flap_a; }, "Trim longitudinal flapping, rad.")
      .def_property_readonly("flap_b", [](const Trim& t) { return t.state.flap_b; }, "Trim lateral flapping, rad.")
      .def("__repr__", [](const Trim& t) {
        return "Trim(rotor_speed=" + to_repr(t.state.rotor_speed) + " rad/s, roll=" + to_repr(t.state.euler[0]) +
               " rad, pitch=" + to_repr(t.state.euler[1]) + " rad, tail_thrust=" + to_repr(t.state.tail_thrust) +
               " N, residual=" + to_repr(t.residual) + ")";
      });

  py::class_<Linearization>(m, "Linearization", R"doc(Central-difference Jacobians of the continuous dynamics, xdot = A dx + B du.

The core's form; ``snaphover.Helicopter.linearize`` returns a
:class:`snaphover.model.Linearization` with named states and the decoupled blocks.
)doc")
      .def_readonly("A", &Linearization::A, "(16, 16) state Jacobian, CONTINUOUS_STATE_NAMES order.")
      .def_readonly("B", &Linearization::B, "(16, 4) input Jacobian, inputs the servo outputs (INPUT_NAMES order).");

  m.attr("STATE_NAMES") = py::cast(std::vector<std::string>(kStateNames.begin(), kStateNames.end()));
  m.attr("CONTINUOUS_STATE_NAMES") =
      py::cast(std::vector<std::string>(kStateNames.begin(), kStateNames.begin() + kNumContinuous));
  m.attr("INPUT_NAMES") = py::cast(std::vector<std::string>(kInputNames.begin(), kInputNames.end()));

  // ---- the helicopter -------------------------------------------------------------------
  py::class_<Helicopter>(m, "Helicopter", py::dynamic_attr(), R"doc(The nonlinear H-610 stepped by fixed-step RK4 (the C++ model).

Servo delay and lag act on every channel (:ref:`model-actuators`). ``snaphover.Helicopter``
wraps this class with NumPy checks, state histories and named linearisations; use that one.

Parameters
----------
params : snaphover.HelicopterParams, optional
    The vehicle (default: the default one).
dt : float, default 0.001
    The dynamics step, s (> 0); the servo delay must be a whole number of steps.

Raises
------
ValueError
    For a bad step or parameters.
)doc")
      .def(py::init<const HelicopterParams&, double>(), py::arg("params") = HelicopterParams(),
           py::arg("dt") = kDefaultDynamicsStep)
      .def("reset", py::overload_cast<const HelicopterState&, const Controls&>(&Helicopter::reset),
           py::arg("state"), py::arg("delay_fill"),
           "Start from ``state`` with the delay line full of ``delay_fill`` (a Controls); time 0.")
      .def("reset", py::overload_cast<const Trim&>(&Helicopter::reset), py::arg("trim"),
           "Start in ``trim`` with the delay line full of its controls; time 0.")
      .def("_assign", &Helicopter::assign, py::arg("other"),
           "copy everything (params, state, delay line, servo, time) from another helicopter")
      .def("step", &Helicopter::step, py::arg("command"), py::arg("wind_ned") = Eigen::Vector3d::Zero(),
           R"doc(One RK4 step of ``dt``.

Parameters
----------
command : snaphover.Controls
    The command entering the servo delay.
wind_ned : (3,) float, default (0, 0, 0)
    Wind over the step, NED, m/s.

Returns
-------
bool
    Whether the state is still finite.
)doc")
      .def(
          "_run",
          [](Helicopter& h, int n, py::array_t<double, py::array::c_style | py::array::forcecast> commands,
             py::object winds_obj, bool record) {
            const Helicopter::StepInput controls = step_input(commands, "controls");
            py::array_t<double, py::array::c_style | py::array::forcecast> winds;
            Helicopter::StepInput wind;
            if (!winds_obj.is_none()) {
              winds = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(winds_obj);
              if (!winds) throw py::value_error("wind_ned must be a float array of shape (3,) or (n, 3)");
              wind = step_input(winds, "wind_ned");
            }
            if (n < 0) throw py::value_error("n must be non-negative, got " + std::to_string(n));
            py::array_t<double> history;
            if (record) history = py::array_t<double>({static_cast<py::ssize_t>(n) + 1, static_cast<py::ssize_t>(kNumRecorded)});
            double* out = record ? history.mutable_data() : nullptr;
            int done;
            {
              py::gil_scoped_release release;
              done = h.run(n, controls, wind, out);
            }
            if (!record) return py::make_tuple(done, py::object(py::none()));
            if (done < n) history = py::array_t<double>(history[py::slice(0, done + 1, 1)]);
            return py::make_tuple(done, py::object(history));
          },
          py::arg("n"), py::arg("controls"), py::arg("wind_ned") = py::none(), py::arg("record") = true,
          "n steps in one call (GIL released); returns (steps_done, history (steps_done + 1, 20)).")
      .def_property_readonly("running", &Helicopter::running, "True while a run is in progress on another thread.")
      .def_property_readonly("state", &Helicopter::state, "A copy of the full state, a :class:`~snaphover.HelicopterState`.")
      .def_property_readonly("state_vector", &Helicopter::state_vector,
                             "The 16 continuous states (CONTINUOUS_STATE_NAMES order), SI units and rad.")
      .def("record", [](const Helicopter& h) {
        Eigen::Matrix<double, kNumRecorded, 1> row;
        h.record(row.data());
        return row;
      }, "The 16 continuous states and the 4 servo outputs (STATE_NAMES order), shape (20,).")
      .def("state_is_finite", &Helicopter::state_is_finite, "Whether every state is finite.")
      .def_property_readonly("time", &Helicopter::time, "Simulated time since the last reset, s.")
      .def_property_readonly("steps", &Helicopter::steps, "Steps taken since the last reset.")
      .def_property_readonly("dt", &Helicopter::dt, "The dynamics step, s.")
      .def_property_readonly("delay_steps", &Helicopter::delay_steps, "The servo delay in dynamics steps.")
      .def_property_readonly("params", [](const Helicopter& h) { return h.params(); },
                             "A copy of the parameters, a :class:`~snaphover.HelicopterParams`.")
      .def_property_readonly("constants", [](const Helicopter& h) { return h.constants(); },
                             "The derived :class:`~snaphover.model.RotorConstants`.")
      .def("on_ground", &Helicopter::on_ground, "Whether a skid point touches the ground (with ground_contact on).")
      .def("resting_on_ground", &Helicopter::resting_on_ground,
           "The state level at rest on the skids, rotor stopped, a :class:`~snaphover.HelicopterState`.")
      .def("specific_force_body", py::overload_cast<>(&Helicopter::specific_force_body, py::const_),
           "Ideal accelerometer at the CG in the last step's wind: body axes, m/s^2, about (0, 0, -g) in hover.")
      .def("specific_force_body", py::overload_cast<const Eigen::Vector3d&>(&Helicopter::specific_force_body, py::const_),
           py::arg("wind_ned"), "The same in the wind ``wind_ned`` (NED, m/s).")
      .def("rotor_outputs", py::overload_cast<>(&Helicopter::rotor_outputs, py::const_),
           "Thrust, torque, inflow, C_T, ... at the current state in the last step's wind (RotorOutputs).")
      .def("rotor_outputs", py::overload_cast<const Eigen::Vector3d&>(&Helicopter::rotor_outputs, py::const_),
           py::arg("wind_ned"), "The same in the wind ``wind_ned`` (NED, m/s).")
      .def("trim_hover", &Helicopter::trim_hover, py::arg("height") = kHoverHeight, py::arg("yaw") = 0.0,
           py::arg("wind_ned") = Eigen::Vector3d::Zero(), R"doc(The hover trim (:ref:`model-trim`).

Parameters
----------
height : float, default 1
    Height of the CG above the ground, m (> 0).
yaw : float, default 0
    Heading, rad.
wind_ned : (3,) float, default (0, 0, 0)
    Steady wind, NED, m/s.

Returns
-------
snaphover.Trim

Raises
------
RuntimeError
    If the Newton solve finds no trim (the vehicle cannot hover there).
)doc")
      .def("_linearize", &Helicopter::linearize, py::arg("trim"))
      .def(
          "derivatives",
          py::overload_cast<const ContinuousState&, const Eigen::Vector4d&, const Eigen::Vector3d&>(
              &Helicopter::derivatives, py::const_),
          py::arg("x"), py::arg("u"), py::arg("wind_ned") = Eigen::Vector3d::Zero(),
          R"doc(The continuous dynamics xdot = f(x, u, wind).

Parameters
----------
x : (16,) float
    Continuous state, CONTINUOUS_STATE_NAMES order.
u : (4,) float
    Servo outputs (d_lon, d_lat, rotor_speed, tail_thrust), rad, rad, rad/s, N.
wind_ned : (3,) float, default (0, 0, 0)
    Wind, NED, m/s.

Returns
-------
numpy.ndarray
    (16,) time derivatives of ``x``.
)doc");
}

}  // namespace snaphover::bindings
