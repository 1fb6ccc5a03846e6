// Bindings for control/: PID, the cascaded controller and its configuration, with the
// configuration's plain-data form: to_dict / from_dict (the structs' own field lists, through
// their for_each_field visitors), JSON text and files (Python's json), pickling and copies.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings/bindings.hpp"
#include "control/cascaded.hpp"
#include "control/pid.hpp"
#include "model/helicopter.hpp"

#include <pybind11/numpy.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

namespace py = pybind11;

namespace snaphover::bindings {

namespace {

// A PidGains field whose setter validates the new value (so `cfg.roll.kp = -1` raises).
template <double PidGains::*Field>
void gain_property(py::class_<PidGains>& cls, const char* name, bool limit, const char* doc) {
  cls.def_property(
      name, [](const PidGains& g) { return g.*Field; },
      [name, limit](PidGains& g, double value) {
        PidGains trial = g;
        trial.*Field = value;
        (void)limit;
        trial.validate("PidGains");
        g = trial;
      },
      doc);
}

// The names a struct's for_each_field visits, in order.
template <typename T>
py::tuple field_names() {
  py::list out;
  T::for_each_field([&out](const char* name, auto) { out.append(name); });
  return py::tuple(out);
}


constexpr double kInf = std::numeric_limits<double>::infinity();

// PidGains fields that may be +inf (no limit): JSON stores them as null.
bool is_limit_field(const std::string& field) { return field == "integral_limit" || field == "output_limit"; }

// A number from plain data: an int or a float, not a bool; None only for a limit (meaning none).
double number_from(py::handle value, const std::string& field, bool allow_null) {
  if (value.is_none()) {
    if (allow_null) return kInf;
    throw py::value_error(field + " must be a number, got None (null is only for limits)");
  }
  static const py::object real = py::module_::import("numbers").attr("Real");
  if (py::isinstance<py::bool_>(value) || !py::isinstance(value, real))
    throw py::value_error(field + " must be a number, got " + py::repr(value).cast<std::string>());
  try {
    return py::float_(py::reinterpret_borrow<py::object>(value)).cast<double>();
  } catch (py::error_already_set& err) {
    if (!err.matches(PyExc_OverflowError)) throw;
    throw py::value_error(field + " must be a finite number, got an integer of " +
                          py::str(value.attr("bit_length")()).cast<std::string>() + " bits");
  }
}

// The sorted key names of `data` that are not in `known`, or an empty list.
py::list unknown_keys(const py::dict& data, const std::vector<std::string>& known) {
  py::list out;
  for (auto item : data) {
    const std::string key = py::str(item.first).cast<std::string>();
    if (std::find(known.begin(), known.end(), key) == known.end()) out.append(py::str(item.first));
  }
  out.attr("sort")();
  return out;
}

template <typename T>
std::vector<std::string> field_list() {
  std::vector<std::string> out;
  T::for_each_field([&out](const char* name, auto) { out.emplace_back(name); });
  return out;
}

std::string tuple_repr(const std::vector<std::string>& names) {
  py::list items;
  for (const auto& n : names) items.append(n);
  return py::repr(py::tuple(items)).cast<std::string>();
}

py::dict as_mapping(py::handle data, const std::string& what, const char* expected) {
  static const py::object mapping = py::module_::import("collections.abc").attr("Mapping");
  if (!py::isinstance(data, mapping))
    throw py::value_error(what + " must be " + expected + ", got " + py::repr(data).cast<std::string>());
  return py::dict(py::reinterpret_borrow<py::object>(data));
}

py::dict gains_to_dict(const PidGains& g) {
  py::dict d;
  PidGains::for_each_field([&](const char* name, double PidGains::*member) {
    const double v = g.*member;
    if (is_limit_field(name) && std::isinf(v))
      d[name] = py::none();
    else
      d[name] = v;
  });
  return d;
}

// `base` with the fields in `data` set; `prefix` names it in messages ("ControllerConfig.roll").
PidGains gains_from_dict(py::handle data_in, const std::string& prefix, PidGains base = PidGains{}) {
  const py::dict data = as_mapping(data_in, prefix, "a mapping of gains");
  const auto fields = field_list<PidGains>();
  const py::list unknown = unknown_keys(data, fields);
  if (py::len(unknown) > 0)
    throw py::value_error(prefix + ": unknown field(s) " + py::repr(unknown).cast<std::string>() + "; expected " +
                          tuple_repr(fields));
  PidGains::for_each_field([&](const char* name, double PidGains::*member) {
    if (data.contains(name)) base.*member = number_from(data[name], prefix + "." + name, is_limit_field(name));
  });
  base.validate(prefix.c_str());
  return base;
}

// A section struct (ControllerTrim, GustFeedforward) to and from plain data: numbers, and
// true/false for its bool fields.
template <typename T>
py::dict section_to_dict(const T& section) {
  py::dict d;
  T::for_each_field([&](const char* name, auto member) { d[name] = section.*member; });
  return d;
}

template <typename T>
T section_from_dict(py::handle data_in, const std::string& prefix, T section) {
  const py::dict data = as_mapping(data_in, prefix, "a mapping");
  const auto fields = field_list<T>();
  const py::list unknown = unknown_keys(data, fields);
  if (py::len(unknown) > 0)
    throw py::value_error(prefix + ": unknown field(s) " + py::repr(unknown).cast<std::string>() + "; expected " +
                          tuple_repr(fields));
  T::for_each_field([&](const char* name, auto member) {
    if (!data.contains(name)) return;
    py::object value = data[name];
    using Field = std::remove_reference_t<decltype(section.*member)>;
    if constexpr (std::is_same_v<Field, bool>) {
      if (!py::isinstance<py::bool_>(value))
        throw py::value_error(prefix + "." + name + " must be true or false, got " +
                              py::repr(value).cast<std::string>());
      section.*member = value.cast<bool>();
    } else {
      section.*member = number_from(value, prefix + "." + name, false);
    }
  });
  return section;
}

py::dict config_to_dict(const ControllerConfig& c) {
  py::dict d;
  ControllerConfig::for_each_pid([&](const char* name, PidGains ControllerConfig::*member) {
    d[name] = gains_to_dict(c.*member);
  });
  d["trim"] = section_to_dict(c.trim);
  d["gust"] = section_to_dict(c.gust);
  d["rotor_command_lag"] = c.rotor_command_lag;
  return d;
}

// Missing PIDs or fields keep the built-in defaults; "comment" and "provenance" are notes.
ControllerConfig config_from_dict(py::handle data_in) {
  static const py::object mapping = py::module_::import("collections.abc").attr("Mapping");
  if (!py::isinstance(data_in, mapping))
    throw py::value_error("ControllerConfig data must be a mapping, got " +
                          py::str(py::type::of(data_in).attr("__name__")).cast<std::string>());
  const py::dict data(py::reinterpret_borrow<py::object>(data_in));
  std::vector<std::string> sections;
  ControllerConfig::for_each_pid([&](const char* name, auto) { sections.emplace_back(name); });
  sections.insert(sections.end(), {"trim", "gust", "rotor_command_lag"});
  std::vector<std::string> known = sections;
  known.insert(known.end(), {"comment", "provenance"});
  const py::list unknown = unknown_keys(data, known);
  if (py::len(unknown) > 0)
    throw py::value_error("ControllerConfig: unknown key(s) " + py::repr(unknown).cast<std::string>() +
                          "; expected " + tuple_repr(sections));
  ControllerConfig config;
  ControllerConfig::for_each_pid([&](const char* name, PidGains ControllerConfig::*member) {
    if (data.contains(name))
      config.*member = gains_from_dict(data[name], std::string("ControllerConfig.") + name, config.*member);
  });
  if (data.contains("trim")) config.trim = section_from_dict(data["trim"], "ControllerConfig.trim", config.trim);
  if (data.contains("gust")) config.gust = section_from_dict(data["gust"], "ControllerConfig.gust", config.gust);
  if (data.contains("rotor_command_lag"))
    config.rotor_command_lag = number_from(data["rotor_command_lag"], "ControllerConfig.rotor_command_lag", false);
  config.validate();
  return config;
}

std::string config_to_json(const ControllerConfig& c, int indent) {
  return py::module_::import("json")
      .attr("dumps")(config_to_dict(c), py::arg("indent") = indent, py::arg("allow_nan") = false)
      .cast<std::string>();
}

ControllerConfig config_from_json(const std::string& text) {
  py::module_ json = py::module_::import("json");
  py::object data;
  try {
    data = json.attr("loads")(text, py::arg("parse_constant") = py::module_::import("builtins").attr("float"));
  } catch (py::error_already_set& err) {
    if (!err.matches(json.attr("JSONDecodeError"))) throw;
    throw py::value_error("ControllerConfig JSON is malformed: " + py::str(err.value()).cast<std::string>());
  }
  return config_from_dict(data);
}

// The model's controller trim: `linearization` (anything with A and B, e.g.
// Helicopter.linearize(trim)) or, when None, the linearisation of `params` about `trim`.
ControllerTrim trim_from_model(const Trim& trim, py::object linearization, std::optional<HelicopterParams> params) {
  const HelicopterParams p = params.value_or(HelicopterParams{});
  Linearization lin;
  if (linearization.is_none()) {
    lin = Helicopter(p).linearize(trim);
  } else {
    lin.A = linearization.attr("A").cast<Eigen::Matrix<double, kNumContinuous, kNumContinuous>>();
    lin.B = linearization.attr("B").cast<Eigen::Matrix<double, kNumContinuous, kNumInputs>>();
  }
  return ControllerTrim::from_model(p, trim, lin);
}

template <typename T>
std::string fields_repr(const char* type, const T& value) {
  std::string out = std::string(type) + "(";
  bool first = true;
  T::for_each_field([&](const char* name, auto member) {
    out += (first ? "" : ", ") + std::string(name) + "=" + static_cast<std::string>(py::repr(py::cast(value.*member)));
    first = false;
  });
  return out + ")";
}
}  // namespace

void bind_control(py::module_& m) {
  py::class_<PidGains> gains(m, "PidGains", R"doc(Gains and limits of one PID (:ref:`model-control`).

u = clamp(kp e + ki I + kd D, -output_limit, output_limit), with I the integral of the error
(abs(ki I) clamped to integral_limit, conditional integration while saturated) and D the
measured error rate low-passed with tau_d. Gains are in the output's units per unit of the
error; the fields validate on assignment. Compared by value; pickles and converts to plain
data with :meth:`to_dict`.

Parameters
----------
kp : float, default 0
    Proportional gain, >= 0.
ki : float, default 0
    Integral gain, 1/s, >= 0.
kd : float, default 0
    Derivative gain, s, >= 0.
tau_d : float, default 0
    Derivative low-pass time constant, s, >= 0 (0: unfiltered).
integral_limit : float, default inf
    Bound on abs(ki I), output units, >= 0 (inf: no clamp).
output_limit : float, default inf
    Symmetric output limit, output units, >= 0 (inf: unlimited).

Raises
------
ValueError
    For a negative or NaN value, naming the field.

Examples
--------
>>> import snaphover as sh
>>> g = sh.PidGains(kp=0.5, ki=0.1, output_limit=0.2)
>>> g.to_dict()["integral_limit"] is None
True
)doc");
  gains.def(py::init([](double kp, double ki, double kd, double tau_d, double integral_limit,
                        double output_limit) {
              const PidGains g{kp, ki, kd, tau_d, integral_limit, output_limit};
              g.validate("PidGains");
              return g;
            }),
            py::arg("kp") = PidGains{}.kp, py::arg("ki") = PidGains{}.ki, py::arg("kd") = PidGains{}.kd,
            py::arg("tau_d") = PidGains{}.tau_d, py::arg("integral_limit") = PidGains{}.integral_limit,
            py::arg("output_limit") = PidGains{}.output_limit);
  gain_property<&PidGains::kp>(gains, "kp", false, "Proportional gain, output units per unit error, >= 0.");
  gain_property<&PidGains::ki>(gains, "ki", false, "Integral gain, output units per unit error per s, >= 0.");
  gain_property<&PidGains::kd>(gains, "kd", false, "Derivative gain, output units per unit error rate (s), >= 0.");
  gain_property<&PidGains::tau_d>(gains, "tau_d", false, "Derivative low-pass time constant, s, >= 0 (0: none).");
  gain_property<&PidGains::integral_limit>(gains, "integral_limit", true,
                                           "Bound on abs(ki * integral), output units, >= 0 (inf: none).");
  gain_property<&PidGains::output_limit>(gains, "output_limit", true,
                                         "Symmetric output limit, output units, >= 0 (inf: none).");
  gains.def_static("fields", &field_names<PidGains>, "The field names, in order (a tuple of str).");
  gains.def("validate", [](const PidGains& g) { g.validate("PidGains"); }, R"doc(Check every field.

Raises
------
ValueError
    For a negative or NaN value, naming the field.
)doc")
      .def("__repr__", [](const PidGains& g) { return fields_repr("PidGains", g); })
      .def("to_dict", &gains_to_dict, R"doc(The gains as plain JSON-ready data.

Returns
-------
dict
    ``{field: float}``; an infinite limit is None.
)doc")
      .def(
          "__eq__",
          [](const PidGains& a, py::object other) -> py::object {
            if (!py::isinstance<PidGains>(other)) return py::reinterpret_borrow<py::object>(Py_NotImplemented);
            return py::bool_(gains_to_dict(a).equal(gains_to_dict(other.cast<PidGains>())));
          },
          py::is_operator())
      .def(py::pickle([](const PidGains& g) { return gains_to_dict(g); },
                      [](const py::dict& d) { return gains_from_dict(d, "PidGains"); }));
  gains.attr("__hash__") = py::none();  // mutable, compared by value

  py::class_<Pid>(m, "Pid", R"doc(Discrete PID controller (:ref:`model-control`).

A filtered derivative (backward-Euler low pass), conditional-integration and clamping
anti-windup, and output limits, as :class:`~snaphover.PidGains` describes; the law the tuner simulates.

Parameters
----------
gains : PidGains, default PidGains()

Examples
--------
>>> import snaphover as sh
>>> pid = sh.Pid(sh.PidGains(kp=2.0, ki=1.0))
>>> round(pid.update(0.5, 0.01), 6)
1.005
)doc")
      .def(py::init<const PidGains&>(), py::arg("gains") = PidGains{})
      .def("update", py::overload_cast<double, double>(&Pid::update), py::arg("error"), py::arg("dt"),
           "One step with error ``error`` over ``dt`` s (> 0); the derivative is taken from successive errors "
           "(zero on the first call). Returns the output.")
      .def("update", py::overload_cast<double, double, double>(&Pid::update), py::arg("error"),
           py::arg("error_rate"), py::arg("dt"),
           "One step with a measured error rate (e.g. -gyro rate, per s) as the derivative input. Returns the output; "
           "ValueError for a non-finite input or dt <= 0.")
      .def("reset", &Pid::reset, "Clear the integrator, the derivative filter and the error history.")
      .def_property("gains", &Pid::gains, &Pid::set_gains, "The :class:`~snaphover.PidGains` (settable; validated).")
      .def_property_readonly("integral", &Pid::integral, "The error integral I, error units times s.")
      .def_property_readonly("filtered_rate", &Pid::filtered_rate, "The low-passed error rate D, error units per s.")
      .def_property_readonly("last_output", &Pid::last_output, "The last output, output units.")
      .def_property_readonly("saturated", &Pid::saturated, "Whether the last output was clipped by output_limit.");

  py::class_<ControllerTrim>(m, "ControllerTrim", R"doc(The hover operating point the controller's outputs are offsets about (:ref:`model-control`).

Made from a model trim by :meth:`from_trim`. ``ControllerTrim()`` is all zeros, which fails
:meth:`validate` until a trim is set.
)doc")
      .def(py::init<>())
      .def_readwrite("roll", &ControllerTrim::roll, "Hover roll angle, rad, finite.")
      .def_readwrite("pitch", &ControllerTrim::pitch, "Hover pitch angle, rad, finite.")
      .def_readwrite("d_lon", &ControllerTrim::d_lon, "Hover longitudinal cyclic, rad, finite.")
      .def_readwrite("d_lat", &ControllerTrim::d_lat, "Hover lateral cyclic, rad, finite.")
      .def_readwrite("rotor_speed", &ControllerTrim::rotor_speed, "Hover rotor-speed command, rad/s, > 0.")
      .def_readwrite("tail_thrust", &ControllerTrim::tail_thrust, "Hover tail-rotor thrust, N, >= 0.")
      .def_readwrite("tail_per_rotor_speed", &ControllerTrim::tail_per_rotor_speed,
                     "Yaw-torque feedforward: tail thrust per rotor-speed command above trim, N/(rad/s), finite.")
      .def_readwrite("tail_feedforward_tau", &ControllerTrim::tail_feedforward_tau,
                     "Lag of that feedforward's lead-lag (1 + lead s)/(1 + tau s), s, >= 0 (the rotor-speed lag; 0: no "
                     "shaping).")
      .def_readwrite("tail_feedforward_lead", &ControllerTrim::tail_feedforward_lead,
                     "Lead of that feedforward's lead-lag, s, >= 0 (the tail-motor lag; 0 when tau is 0).")
      .def_readwrite("tail_feedforward_inertia", &ControllerTrim::tail_feedforward_inertia,
                     "Tail thrust per rotor acceleration, N s^2/rad, >= 0: the drivetrain's spin-up reaction "
                     "I_r / l_tr (dc_motor), 0 for the ideal drivetrain.")
      .def_readwrite("measured_rotor_speed", &ControllerTrim::measured_rotor_speed,
                     "The rotor speed at the trim, rad/s, >= 0 (0: the command); the gust observer's zero point.")
      .def("validate", &ControllerTrim::validate, R"doc(Check every field.

Raises
------
ValueError
    Naming the bad field (``ControllerConfig.trim.<field>``).
)doc")
      .def_static("fields", &field_names<ControllerTrim>, "The field names, in order (a tuple of str).")
      .def("__repr__", [](const ControllerTrim& t) { return fields_repr("ControllerTrim", t); })
      .def_static("from_trim", &trim_from_model, py::arg("trim"), py::arg("linearization") = py::none(),
                  py::arg("params") = py::none(), R"doc(The controller's operating point from a model trim, the closed loop's own mapping.

The trim's attitude, cyclic, rotor-speed and tail-thrust commands; ``tail_per_rotor_speed``,
the steady tail thrust per rad/s of rotor-speed command, from the linearisation; the lead-lag
(1 + tail_rotor_tau s)/(1 + rotor_speed_tau s); and for the dc_motor drivetrain the spin-up
reaction ``tail_feedforward_inertia = rotor_inertia / tail_arm``.

Parameters
----------
trim : snaphover.Trim
    A model trim (``Helicopter.trim_hover()``).
linearization : object, optional
    Anything with the 16-state ``A`` and ``B``, e.g. ``Helicopter(params).linearize(trim)``
    (None: computed).
params : snaphover.HelicopterParams, optional
    The model's parameters (None: the default vehicle).

Returns
-------
ControllerTrim

Raises
------
ValueError
    When the linearisation has no yaw authority.
)doc");

  py::class_<GustFeedforward>(m, "GustFeedforward", R"doc(Rotor-load gust feedforward, beyond the paper (:ref:`model-control`).

The accelerometer's thrust and the rotor speed give the main rotor's gust torque and thrust,
cancelled by tail thrust and rotor speed, each through (1 + lead s)/(1 + lag s). Off in
``ControllerConfig()``; the scenarios turn it on.
)doc")
      .def(py::init<>())
      .def_static("fields", &field_names<GustFeedforward>, "The field names, in order (a tuple of str).")
      .def_readwrite("yaw", &GustFeedforward::yaw, "Tail thrust += gust torque / tail arm; default False.")
      .def_readwrite("height", &GustFeedforward::height, "Rotor speed -= gust thrust / (dT/dOmega); default False.")
      .def_readwrite("yaw_lead", &GustFeedforward::yaw_lead, "Lead of the tail correction, s, >= 0; default 0.05.")
      .def_readwrite("yaw_lag", &GustFeedforward::yaw_lag, "Lag of the tail correction, s, > 0; default 0.01.")
      .def_readwrite("height_lead", &GustFeedforward::height_lead, "Lead of the rotor-speed correction, s, >= 0; default 0.1.")
      .def_readwrite("height_lag", &GustFeedforward::height_lag, "Lag of the rotor-speed correction, s, > 0; default 0.03.")
      .def("validate", &GustFeedforward::validate, R"doc(Check every field.

Raises
------
ValueError
    Naming the bad field.
)doc")
      .def("__repr__", [](const GustFeedforward& g) { return fields_repr("GustFeedforward", g); });

  py::class_<RotorLoadModel>(m, "RotorLoadModel", R"doc(Hover rotor relations of one helicopter, for the gust feedforward (:ref:`model-rotor`).

Uniform inflow at zero advance ratio: C_T from the accelerometer and the rotor speed, C_Q(C_T),
C_T at an axial inflow ratio, and the torque and thrust of a coefficient.

Parameters
----------
params : snaphover.HelicopterParams, default HelicopterParams()
)doc")
      .def(py::init<const HelicopterParams&>(), py::arg("params") = HelicopterParams{})
      .def("thrust_coefficient", &RotorLoadModel::thrust_coefficient, py::arg("specific_force_z"), py::arg("rotor_speed"),
           "C_T from the body-z specific force (m/s^2, -T/m in hover) and the rotor speed (rad/s).")
      .def("torque_coefficient", &RotorLoadModel::torque_coefficient, py::arg("thrust_coefficient"),
           "C_Q at the thrust coefficient C_T in hover (any axial flow).")
      .def("axial_thrust_coefficient", &RotorLoadModel::axial_thrust_coefficient, py::arg("mu_z"),
           "C_T at the axial inflow ratio mu_z = w_air / (Omega R) (positive descending).")
      .def("torque", &RotorLoadModel::torque, py::arg("torque_coefficient"), py::arg("rotor_speed"),
           "Main-rotor torque, N m, of a torque coefficient at a rotor speed (rad/s).")
      .def("thrust", &RotorLoadModel::thrust, py::arg("thrust_coefficient"), py::arg("rotor_speed"),
           "Main-rotor thrust, N, of a thrust coefficient at a rotor speed (rad/s).");

  py::class_<ControllerConfig> config_class(m, "ControllerConfig", R"doc(All gains and limits of the cascaded controller (:ref:`model-control`).

Six PIDs (``roll``, ``pitch``, ``x``, ``y``, ``height``, ``yaw``; each output an offset about
``trim``), the gust feedforward and the rotor-command lag, with their plain-data
(:meth:`to_dict`), JSON and file forms. ``ControllerConfig()`` holds the built-in defaults,
equal to the shipped tuned gains of :meth:`default`. Compared by value.

Examples
--------
>>> import snaphover as sh
>>> config = sh.ControllerConfig.default()
>>> config.pid_names()
('roll', 'pitch', 'x', 'y', 'height', 'yaw')
>>> sh.ControllerConfig.from_json(config.to_json()) == config
True
)doc");
  config_class.def(py::init<>(), "The C++ built-in defaults (equal to the shipped tuned gains).")
      .def_static(
          "pid_names",
          [] {
            py::list out;
            ControllerConfig::for_each_pid([&out](const char* name, auto) { out.append(name); });
            return py::tuple(out);
          },
          "The six PIDs' names, in order (a tuple of str).")
      .def_readwrite("roll", &ControllerConfig::roll, "PidGains: roll error (rad) -> d_lat (rad); D input -p.")
      .def_readwrite("pitch", &ControllerConfig::pitch, "PidGains: pitch error (rad) -> d_lon (rad); D input -q.")
      .def_readwrite("x", &ControllerConfig::x,
                     "PidGains: forward error (m) -> -pitch command (rad); D input -forward velocity.")
      .def_readwrite("y", &ControllerConfig::y, "PidGains: right error (m) -> roll command (rad); D input -right velocity.")
      .def_readwrite("height", &ControllerConfig::height,
                     "PidGains: height error (m) -> rotor-speed offset (rad/s); D input -climb rate.")
      .def_readwrite("yaw", &ControllerConfig::yaw, "PidGains: heading error (rad) -> -tail-thrust offset (N); D input -r.")
      .def_readwrite("trim", &ControllerConfig::trim, "The :class:`~snaphover.ControllerTrim` the outputs are offsets about.")
      .def_readwrite("gust", &ControllerConfig::gust, "The rotor-load :class:`~snaphover.control.GustFeedforward` (off by default).")
      .def_readwrite("rotor_command_lag", &ControllerConfig::rotor_command_lag,
                     "First-order lag on the rotor-speed command, s, >= 0 and at most trim.tail_feedforward_lead "
                     "(0: none); the yaw feedforward's lead is reduced by it.")
      .def("validate", &ControllerConfig::validate, R"doc(Check every PID, the trim and the feedforward.

Raises
------
ValueError
    Naming the bad field (``ControllerConfig.<pid>.<field>``, ...).
)doc")
      .def("__repr__",
           [](const ControllerConfig& c) {
             std::string out = "ControllerConfig(";
             bool first = true;
             ControllerConfig::for_each_pid([&](const char* name, PidGains ControllerConfig::*member) {
               out += (first ? "" : ", ") + std::string(name) + "=" + fields_repr("PidGains", c.*member);
               first = false;
             });
             return out + ")";
           })
      .def(
          "__eq__",
          [](const ControllerConfig& a, py::object other) -> py::object {
            if (!py::isinstance<ControllerConfig>(other))
              return py::reinterpret_borrow<py::object>(Py_NotImplemented);
            return py::bool_(config_to_dict(a).equal(config_to_dict(other.cast<ControllerConfig>())));
          },
          py::is_operator())
      .def("to_dict", &config_to_dict, R"doc(The configuration as plain JSON-ready data.

Returns
-------
dict
    ``{pid: {field: value}, "trim": {...}, "gust": {...}, "rotor_command_lag": float}``;
    infinite limits are None.
)doc")
      .def_static("from_dict", &config_from_dict, py::arg("data"), R"doc(A configuration from :meth:`to_dict` data.

Missing PIDs or fields keep the built-in defaults; the keys "comment" and "provenance" are
notes and ignored.

Parameters
----------
data : collections.abc.Mapping

Returns
-------
ControllerConfig

Raises
------
ValueError
    For unknown keys, non-numbers, NaN or negative gains and limits, naming the field.
)doc")
      .def("to_json", &config_to_json, py::arg("indent") = 2, R"doc(The configuration as JSON text (strict JSON: infinite limits are null).

Parameters
----------
indent : int, default 2

Returns
-------
str
)doc")
      .def_static("from_json", &config_from_json, py::arg("text"), R"doc(Parse :meth:`to_json` text.

Parameters
----------
text : str

Returns
-------
ControllerConfig

Raises
------
ValueError
    For malformed JSON or bad values, naming the field.
)doc")
      .def(
          "save",
          [](const ControllerConfig& c, const py::object& path) {
            py::object handle = py::module_::import("builtins").attr("open")(path, "w", py::arg("encoding") = "utf-8");
            py::object closer = handle.attr("__exit__");
            handle.attr("__enter__")();
            try {
              handle.attr("write")(config_to_json(c, 2) + "\n");
            } catch (...) {
              closer(py::none(), py::none(), py::none());
              throw;
            }
            closer(py::none(), py::none(), py::none());
          },
          py::arg("path"), "Write :meth:`to_json` text to ``path`` (str or os.PathLike), UTF-8.")
      .def_static(
          "load",
          [](const py::object& path) {
            py::object handle = py::module_::import("builtins").attr("open")(path, py::arg("encoding") = "utf-8");
            std::string text;
            try {
              text = handle.attr("read")().cast<std::string>();
            } catch (...) {
              handle.attr("close")();
              throw;
            }
            handle.attr("close")();
            return config_from_json(text);
          },
          py::arg("path"), "Read a configuration written by :meth:`save` from ``path``; ValueError for bad contents.")
      .def_static(
          "default",
          [] {
            py::object data = py::module_::import("importlib.resources").attr("files")("snaphover");
            return config_from_json(data.attr("joinpath")("data", "controller_gains.json")
                                        .attr("read_text")(py::arg("encoding") = "utf-8")
                                        .cast<std::string>());
          },
          "The shipped (ITAE-tuned) gains, the package's data/controller_gains.json.")
      .def("copy", [](const ControllerConfig& c) { return c; }, "An independent copy.")
      .def("__copy__", [](const ControllerConfig& c) { return c; })
      .def("__deepcopy__", [](const ControllerConfig& c, py::dict) { return c; }, py::arg("memo"))
      .def("with_trim",
           [](const ControllerConfig& c, const ControllerTrim& trim) {
             ControllerConfig out = c;
             out.trim = trim;
             return out;
           },
           py::arg("trim"), "A copy whose outputs are offsets about the ControllerTrim ``trim``.")
      .def("with_trim",
           [](const ControllerConfig& c, const Trim& trim, py::object linearization,
              std::optional<HelicopterParams> params) {
             ControllerConfig out = c;
             out.trim = trim_from_model(trim, std::move(linearization), std::move(params));
             return out;
           },
           py::arg("trim"), py::arg("linearization") = py::none(), py::arg("params") = py::none(),
           "A copy whose outputs are offsets about the model Trim ``trim`` (ControllerTrim.from_trim(trim, "
           "linearization, params)).")
      .def(py::pickle([](const ControllerConfig& c) { return config_to_dict(c); },
                      [](const py::dict& d) { return config_from_dict(d); }));
  config_class.attr("__hash__") = py::none();  // mutable, compared by value

  py::class_<AttitudeCommand>(m, "AttitudeCommand", R"doc(The outer loop's attitude command to the inner loop.

Parameters
----------
roll, pitch : float, default 0
    Commanded roll and pitch angles, rad.
)doc")
      .def(py::init([](double roll, double pitch) { return AttitudeCommand{roll, pitch}; }),
           py::arg("roll") = 0.0, py::arg("pitch") = 0.0)
      .def_readwrite("roll", &AttitudeCommand::roll, "Commanded roll, rad.")
      .def_readwrite("pitch", &AttitudeCommand::pitch, "Commanded pitch, rad.")
      .def("__repr__", [](const AttitudeCommand& a) {
        return py::str("AttitudeCommand(roll={!r}, pitch={!r})").format(a.roll, a.pitch).cast<std::string>();
      });

  py::class_<CascadedController>(m, "CascadedController", R"doc(Cascaded PID hover controller (:ref:`model-control`).

Outer position and velocity loop at the camera rate (:meth:`update_outer`), inner attitude,
height and yaw loops at the dynamics rate (:meth:`update_inner`). Every PID takes the measured
rate as its derivative input, so reference steps cause no derivative kick; each output is an
offset about ``config.trim``.

Parameters
----------
config : ControllerConfig, default ControllerConfig()
rotor : RotorLoadModel, default RotorLoadModel()
    The helicopter whose rotor relations the gust feedforward uses.
)doc")
      .def(py::init<const ControllerConfig&, const RotorLoadModel&>(),
           py::arg_v("config", ControllerConfig{}, "ControllerConfig()"),
           py::arg_v("rotor", RotorLoadModel{}, "RotorLoadModel()"))
      .def("observe_rotor_load", &CascadedController::observe_rotor_load, py::arg("specific_force_z"),
           py::arg("rotor_speed"), py::arg("climb_rate"), py::arg("dt"),
           "One IMU sample for the gust feedforward: accelerometer body-z specific force (m/s^2), rotor speed "
           "(rad/s), climb rate (m/s up), step ``dt`` (s); call before update_inner. A no-op unless config.gust "
           "enables a correction.")
      .def("update_outer", &CascadedController::update_outer, py::arg("position_error_ne"),
           py::arg("velocity_ne"), py::arg("yaw"), py::arg("dt"), R"doc(The outer loop (camera rate).

Parameters
----------
position_error_ne : (2,) float
    Reference - estimate, (north, east), m.
velocity_ne : (2,) float
    Velocity estimate, (north, east), m/s.
yaw : float
    Heading that rotates both into heading axes, rad.
dt : float
    Time since the last call, s (> 0).

Returns
-------
AttitudeCommand
    rad; held for :meth:`update_inner`. With position feedback off only the velocity terms
    act.

Raises
------
ValueError
    For a non-finite input or dt <= 0.
)doc")
      .def("update_inner", &CascadedController::update_inner, py::arg("euler"), py::arg("rates"),
           py::arg("height_error"), py::arg("climb_rate"), py::arg("yaw_error"), py::arg("dt"),
           R"doc(The inner loops (dynamics rate).

Parameters
----------
euler : (3,) float
    IMU attitude (roll, pitch, yaw), rad.
rates : (3,) float
    Gyro rates (p, q, r), rad/s.
height_error : float
    Height reference - height, m (up).
climb_rate : float
    Climb rate, m/s (up).
yaw_error : float
    Heading reference - heading, rad (wrapped to [-pi, pi)).
dt : float
    Step, s (> 0).

Returns
-------
snaphover.Controls
    The servo commands.

Raises
------
ValueError
    For a non-finite input or dt <= 0.
)doc")
      .def_property("position_feedback", &CascadedController::position_feedback,
                    &CascadedController::set_position_feedback,
                    "Position feedback on (default) or off (velocity damping only); switching it on clears the x and "
                    "y integrators.")
      .def_property("attitude_command", &CascadedController::attitude_command,
                    &CascadedController::set_attitude_command,
                    "The AttitudeCommand the inner loop flies (settable: holds an attitude without the outer loop).")
      .def("reset", &CascadedController::reset, "Clear all PID states and return the attitude command to trim.")
      .def_property_readonly("config", &CascadedController::config, "The ControllerConfig it runs.")
      .def_property_readonly("roll_pid", &CascadedController::roll_pid, py::return_value_policy::reference_internal,
                             "The roll Pid (a view).")
      .def_property_readonly("pitch_pid", &CascadedController::pitch_pid, py::return_value_policy::reference_internal,
                             "The pitch Pid (a view).")
      .def_property_readonly("x_pid", &CascadedController::x_pid, py::return_value_policy::reference_internal,
                             "The forward-position Pid (a view).")
      .def_property_readonly("y_pid", &CascadedController::y_pid, py::return_value_policy::reference_internal,
                             "The right-position Pid (a view).")
      .def_property_readonly("height_pid", &CascadedController::height_pid, py::return_value_policy::reference_internal,
                             "The height Pid (a view).")
      .def_property_readonly("yaw_pid", &CascadedController::yaw_pid, py::return_value_policy::reference_internal,
                             "The heading Pid (a view).");

  m.def("wrap_angle", &wrap_angle, py::arg("angle"), "An angle (rad) wrapped to [-pi, pi).");
}

}  // namespace snaphover::bindings
