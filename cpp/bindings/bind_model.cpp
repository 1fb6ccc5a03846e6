// Bindings of model/: parameters, controls, state, trim, Jacobians and the Helicopter.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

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

// A field whose setter is HelicopterParams::set: a bad value raises ValueError naming the field
// and leaves the object unchanged (the rule is the core's).
template <typename T>
void add_field(ParamsClass& cls, const char* name, T HelicopterParams::*member, const char* doc) {
  param_fields().emplace_back(name);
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
  ParamsClass params(m, "HelicopterParams",
                     "Revolutor H-610 parameters (SPEC section 2). Every field is settable; a bad value "
                     "raises ValueError naming the field. HelicopterParams(**fields) sets several at once.");
  params.def(py::init([](const py::kwargs& kw) { return params_from_kwargs(kw); }));
  HelicopterParams::for_each_field([&params](const char* name, auto member, const char* doc) {
    add_field(params, name, member, doc);
  });
  params.def("validate", &HelicopterParams::validate, "Raise ValueError naming the first bad field.");
  params.def("to_dict", &params_to_dict);
  params.def_static("fields", [] { return param_fields(); }, "The names of all fields.");
  params.def_static(
      "ranges",
      [] {
        py::dict d;
        HelicopterParams::for_each_range([&d](const char* name, auto, auto lo, auto hi, const char* unit) {
          d[name] = py::make_tuple(lo, hi, unit);
        });
        return d;
      },
      "The plausible range of each physical field, {name: (min, max, unit)}; validation refuses values outside.");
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

  py::class_<RotorConstants>(m, "RotorConstants", "Constants derived from HelicopterParams.")
      .def_readonly("disc_area", &RotorConstants::disc_area)
      .def_readonly("solidity", &RotorConstants::solidity)
      .def_readonly("lock_number", &RotorConstants::lock_number)
      .def_readonly("a_sigma", &RotorConstants::a_sigma)
      .def_readonly("thrust_scale", &RotorConstants::thrust_scale)
      .def_readonly("hover_thrust_coefficient", &RotorConstants::hover_thrust_coefficient)
      .def_readonly("hover_torque_coefficient", &RotorConstants::hover_torque_coefficient)
      .def_readonly("hover_rotor_speed", &RotorConstants::hover_rotor_speed)
      .def_readonly("hover_torque_per_speed2", &RotorConstants::hover_torque_per_speed2)
      .def_readonly("motor_resistance", &RotorConstants::motor_resistance, "R_m, ohm (NaN for the ideal drivetrain)");

  // ---- controls and state -----------------------------------------------------------------
  py::class_<Controls>(m, "Controls",
                       "Commands at the servo input: d_lon, d_lat (rad at the rotor), rotor_speed (rad/s), "
                       "tail_thrust (N).")
      .def(py::init([](double d_lon, double d_lat, double rotor_speed, double tail_thrust) {
             return Controls{d_lon, d_lat, rotor_speed, tail_thrust};
           }),
           py::arg("d_lon") = 0.0, py::arg("d_lat") = 0.0, py::arg("rotor_speed") = 0.0,
           py::arg("tail_thrust") = 0.0)
      .def_readwrite("d_lon", &Controls::d_lon)
      .def_readwrite("d_lat", &Controls::d_lat)
      .def_readwrite("rotor_speed", &Controls::rotor_speed)
      .def_readwrite("tail_thrust", &Controls::tail_thrust)
      .def("to_array", &Controls::vector, "[d_lon, d_lat, rotor_speed, tail_thrust]")
      .def("__repr__", [](const Controls& c) {
        return "Controls(d_lon=" + to_repr(c.d_lon) + ", d_lat=" + to_repr(c.d_lat) +
               ", rotor_speed=" + to_repr(c.rotor_speed) + ", tail_thrust=" + to_repr(c.tail_thrust) + ")";
      });

  py::class_<HelicopterState> state_class(m, "HelicopterState",
                              "Full state: position_ned (m), velocity_body (m/s), euler (roll, pitch, yaw; "
                              "rad), rates_body (rad/s), flap_a, flap_b (rad), rotor_speed (rad/s), "
                              "tail_thrust (N), servo (Controls: servo outputs).");
  state_class.def(py::init<>())
      .def_readwrite("position_ned", &HelicopterState::position_ned, "NED, m")
      .def_readwrite("velocity_body", &HelicopterState::velocity_body, "body (u, v, w), m/s, ground-relative")
      .def_readwrite("euler", &HelicopterState::euler, "(roll, pitch, yaw), rad")
      .def_readwrite("rates_body", &HelicopterState::rates_body, "body (p, q, r), rad/s")
      .def_readwrite("flap_a", &HelicopterState::flap_a)
      .def_readwrite("flap_b", &HelicopterState::flap_b)
      .def_readwrite("rotor_speed", &HelicopterState::rotor_speed)
      .def_readwrite("tail_thrust", &HelicopterState::tail_thrust)
      .def_readwrite("servo", &HelicopterState::servo)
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

  py::class_<RotorOutputs>(m, "RotorOutputs", "Forces (N) and moments (N m) in body axes and rotor quantities.")
      .def_readonly("force", &RotorOutputs::force)
      .def_readonly("moment", &RotorOutputs::moment)
      .def_readonly("thrust", &RotorOutputs::thrust)
      .def_readonly("torque", &RotorOutputs::torque)
      .def_readonly("shaft_torque", &RotorOutputs::shaft_torque)
      .def_readonly("motor_voltage", &RotorOutputs::motor_voltage)
      .def_readonly("motor_current", &RotorOutputs::motor_current)
      .def_readonly("inflow", &RotorOutputs::inflow)
      .def_readonly("thrust_coefficient", &RotorOutputs::thrust_coefficient)
      .def_readonly("flap_tau", &RotorOutputs::flap_tau)
      .def_readonly("blowback", &RotorOutputs::blowback);

  py::class_<Trim>(m, "Trim", "A hover trim: state, steady controls, wind and the residual max|xdot|.")
      .def_readonly("state", &Trim::state)
      .def_readonly("controls", &Trim::controls)
      .def_readonly("wind_ned", &Trim::wind_ned)
      .def_readonly("residual", &Trim::residual)
      .def_readonly("iterations", &Trim::iterations)
      .def_property_readonly("rotor_speed", [](const Trim& t) { return t.state.rotor_speed; }, "rad/s")
      .def_property_readonly("tail_thrust", [](const Trim& t) { return t.state.tail_thrust; }, "N")
      .def_property_readonly("euler", [](const Trim& t) { return t.state.euler; }, "(roll, pitch, yaw), rad")
      .def_property_readonly("roll", [](const Trim& t) { return t.state.euler[0]; }, "rad")
      .def_property_readonly("pitch", [](const Trim& t) { return t.state.euler[1]; }, "rad")
      .def_property_readonly("flap_a", [](const Trim& t) { return t.state.flap_a; }, "rad")
      .def_property_readonly("flap_b", [](const Trim& t) { return t.state.flap_b; }, "rad")
      .def("__repr__", [](const Trim& t) {
        return "Trim(rotor_speed=" + to_repr(t.state.rotor_speed) + " rad/s, roll=" + to_repr(t.state.euler[0]) +
               " rad, pitch=" + to_repr(t.state.euler[1]) + " rad, tail_thrust=" + to_repr(t.state.tail_thrust) +
               " N, residual=" + to_repr(t.residual) + ")";
      });

  py::class_<Linearization>(m, "Linearization", "Central-difference Jacobians: xdot = A dx + B du.")
      .def_readonly("A", &Linearization::A)
      .def_readonly("B", &Linearization::B);

  m.attr("STATE_NAMES") = py::cast(std::vector<std::string>(kStateNames.begin(), kStateNames.end()));
  m.attr("CONTINUOUS_STATE_NAMES") =
      py::cast(std::vector<std::string>(kStateNames.begin(), kStateNames.begin() + kNumContinuous));
  m.attr("INPUT_NAMES") = py::cast(std::vector<std::string>(kInputNames.begin(), kInputNames.end()));

  // ---- the helicopter -------------------------------------------------------------------
  py::class_<Helicopter>(m, "Helicopter", py::dynamic_attr(),
                         "The nonlinear H-610: fixed-step RK4 with servo delay and lag on every channel.")
      .def(py::init<const HelicopterParams&, double>(), py::arg("params") = HelicopterParams(),
           py::arg("dt") = kDefaultDynamicsStep)
      .def("reset", py::overload_cast<const HelicopterState&, const Controls&>(&Helicopter::reset),
           py::arg("state"), py::arg("delay_fill"))
      .def("reset", py::overload_cast<const Trim&>(&Helicopter::reset), py::arg("trim"))
      .def("_assign", &Helicopter::assign, py::arg("other"),
           "copy everything (params, state, delay line, servo, time) from another helicopter")
      .def("step", &Helicopter::step, py::arg("command"), py::arg("wind_ned") = Eigen::Vector3d::Zero(),
           "One RK4 step of dt; returns whether the state is still finite.")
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
      .def_property_readonly("running", &Helicopter::running, "run() is in progress on another thread")
      .def_property_readonly("state", &Helicopter::state)
      .def_property_readonly("state_vector", &Helicopter::state_vector, "the 16 continuous states")
      .def("record", [](const Helicopter& h) {
        Eigen::Matrix<double, kNumRecorded, 1> row;
        h.record(row.data());
        return row;
      }, "the 16 continuous states and the 4 servo outputs (STATE_NAMES order)")
      .def("state_is_finite", &Helicopter::state_is_finite)
      .def_property_readonly("time", &Helicopter::time, "s")
      .def_property_readonly("steps", &Helicopter::steps)
      .def_property_readonly("dt", &Helicopter::dt, "s")
      .def_property_readonly("delay_steps", &Helicopter::delay_steps)
      .def_property_readonly("params", [](const Helicopter& h) { return h.params(); }, "a copy of the parameters")
      .def_property_readonly("constants", [](const Helicopter& h) { return h.constants(); })
      .def("on_ground", &Helicopter::on_ground, "a skid point touches the ground")
      .def("resting_on_ground", &Helicopter::resting_on_ground, "level at rest on the skids, rotor stopped")
      .def("specific_force_body", py::overload_cast<>(&Helicopter::specific_force_body, py::const_),
           "ideal accelerometer at the CG, body axes, m/s^2 (about (0, 0, -g) in hover), in the last step's wind")
      .def("specific_force_body", py::overload_cast<const Eigen::Vector3d&>(&Helicopter::specific_force_body, py::const_),
           py::arg("wind_ned"), "the same in the wind wind_ned (NED, m/s)")
      .def("rotor_outputs", py::overload_cast<>(&Helicopter::rotor_outputs, py::const_),
           "thrust, torque, inflow, C_T, ... at the current state in the last step's wind")
      .def("rotor_outputs", py::overload_cast<const Eigen::Vector3d&>(&Helicopter::rotor_outputs, py::const_),
           py::arg("wind_ned"), "the same in the wind wind_ned (NED, m/s)")
      .def("trim_hover", &Helicopter::trim_hover, py::arg("height") = kHoverHeight, py::arg("yaw") = 0.0,
           py::arg("wind_ned") = Eigen::Vector3d::Zero())
      .def("_linearize", &Helicopter::linearize, py::arg("trim"))
      .def(
          "derivatives",
          py::overload_cast<const ContinuousState&, const Eigen::Vector4d&, const Eigen::Vector3d&>(
              &Helicopter::derivatives, py::const_),
          py::arg("x"), py::arg("u"), py::arg("wind_ned") = Eigen::Vector3d::Zero(),
          "f(x, u, wind): the continuous dynamics, u = servo outputs");
}

}  // namespace snaphover::bindings
