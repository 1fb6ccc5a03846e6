// Bindings for control/: PID, the cascaded controller and its configuration. The JSON
// round trip and the shipped defaults live in python/snaphover/control.py.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings/bindings.hpp"
#include "control/cascaded.hpp"
#include "control/pid.hpp"
#include "model/helicopter.hpp"

#include <pybind11/numpy.h>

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

}  // namespace

void bind_control(py::module_& m) {
  py::class_<PidGains> gains(m, "PidGains",
                             "Gains and limits of one PID: u = clamp(kp e + ki I + kd D, +-output_limit), "
                             "D the measured error rate low-passed with tau_d, |ki I| <= integral_limit.");
  gains.def(py::init([](double kp, double ki, double kd, double tau_d, double integral_limit,
                        double output_limit) {
              const PidGains g{kp, ki, kd, tau_d, integral_limit, output_limit};
              g.validate("PidGains");
              return g;
            }),
            py::arg("kp") = PidGains{}.kp, py::arg("ki") = PidGains{}.ki, py::arg("kd") = PidGains{}.kd,
            py::arg("tau_d") = PidGains{}.tau_d, py::arg("integral_limit") = PidGains{}.integral_limit,
            py::arg("output_limit") = PidGains{}.output_limit);
  gain_property<&PidGains::kp>(gains, "kp", false, "proportional gain");
  gain_property<&PidGains::ki>(gains, "ki", false, "integral gain, 1/s");
  gain_property<&PidGains::kd>(gains, "kd", false, "derivative gain, s");
  gain_property<&PidGains::tau_d>(gains, "tau_d", false, "derivative low-pass time constant, s (0: none)");
  gain_property<&PidGains::integral_limit>(gains, "integral_limit", true,
                                           "bound on |ki * integral| (output units; inf: none)");
  gain_property<&PidGains::output_limit>(gains, "output_limit", true,
                                         "symmetric output limit (output units; inf: none)");
  gains.def_static("fields", &field_names<PidGains>, "The field names, in order.");
  gains.def("validate", [](const PidGains& g) { g.validate("PidGains"); })
      .def("__repr__", [](const PidGains& g) {
        return py::str("PidGains(kp={!r}, ki={!r}, kd={!r}, tau_d={!r}, integral_limit={!r}, output_limit={!r})")
            .format(g.kp, g.ki, g.kd, g.tau_d, g.integral_limit, g.output_limit)
            .cast<std::string>();
      });

  py::class_<Pid>(m, "Pid", "Discrete PID with filtered derivative, conditional-integration and clamping "
                            "anti-windup, and output limits (see cpp/control/pid.hpp for the law).")
      .def(py::init<const PidGains&>(), py::arg("gains") = PidGains{})
      .def("update", py::overload_cast<double, double>(&Pid::update), py::arg("error"), py::arg("dt"),
           "One step; the derivative is taken from successive errors (zero on the first call).")
      .def("update", py::overload_cast<double, double, double>(&Pid::update), py::arg("error"),
           py::arg("error_rate"), py::arg("dt"),
           "One step with a measured error rate (e.g. -gyro rate) as the derivative input.")
      .def("reset", &Pid::reset)
      .def_property("gains", &Pid::gains, &Pid::set_gains)
      .def_property_readonly("integral", &Pid::integral)
      .def_property_readonly("filtered_rate", &Pid::filtered_rate)
      .def_property_readonly("last_output", &Pid::last_output)
      .def_property_readonly("saturated", &Pid::saturated);

  py::class_<ControllerTrim>(m, "ControllerTrim", "Hover operating point the controller outputs are offsets about.")
      .def(py::init<>())
      .def_readwrite("roll", &ControllerTrim::roll, "rad")
      .def_readwrite("pitch", &ControllerTrim::pitch, "rad")
      .def_readwrite("d_lon", &ControllerTrim::d_lon, "rad")
      .def_readwrite("d_lat", &ControllerTrim::d_lat, "rad")
      .def_readwrite("rotor_speed", &ControllerTrim::rotor_speed, "rad/s")
      .def_readwrite("tail_thrust", &ControllerTrim::tail_thrust, "N")
      .def_readwrite("tail_per_rotor_speed", &ControllerTrim::tail_per_rotor_speed,
                     "yaw-torque feedforward, N of tail thrust per rad/s of rotor-speed command")
      .def_readwrite("tail_feedforward_tau", &ControllerTrim::tail_feedforward_tau,
                     "lag of that feedforward's lead-lag (1 + lead s)/(1 + tau s), s (the rotor-speed lag)")
      .def_readwrite("tail_feedforward_lead", &ControllerTrim::tail_feedforward_lead,
                     "lead of that feedforward's lead-lag, s (the tail-motor lag)")
      .def_readwrite("tail_feedforward_inertia", &ControllerTrim::tail_feedforward_inertia,
                     "tail thrust per rad/s^2 of modelled rotor acceleration, N s^2/rad: the drivetrain's "
                     "spin-up reaction I_r / l_tr (dc_motor), 0 for the ideal drivetrain")
      .def_readwrite("measured_rotor_speed", &ControllerTrim::measured_rotor_speed,
                     "the rotor speed at the trim, rad/s (0: the command); the gust observer's zero point")
      .def("validate", &ControllerTrim::validate)
      .def_static("fields", &field_names<ControllerTrim>, "The field names, in order.")
      .def_static(
          "_from_model",
          [](const HelicopterParams& params, const Trim& trim,
             const Eigen::Matrix<double, kNumContinuous, kNumContinuous>& A,
             const Eigen::Matrix<double, kNumContinuous, kNumInputs>& B) {
            Linearization lin;
            lin.A = A;
            lin.B = B;
            return ControllerTrim::from_model(params, trim, lin);
          },
          py::arg("params"), py::arg("trim"), py::arg("A"), py::arg("B"),
          "ControllerTrim::from_model (the closed loop's mapping) on the full 16-state Jacobians about trim; "
          "Python: ControllerTrim.from_trim.");

  py::class_<GustFeedforward>(m, "GustFeedforward",
                              "Rotor-load gust feedforward (beyond the paper): the accelerometer's thrust and the rotor "
                              "speed give the main rotor's gust torque and thrust (cpp/control/rotor_load.hpp), cancelled "
                              "by tail thrust and rotor speed, each through (1 + lead s)/(1 + lag s).")
      .def(py::init<>())
      .def_static("fields", &field_names<GustFeedforward>, "The field names, in order.")
      .def_readwrite("yaw", &GustFeedforward::yaw, "tail thrust += gust torque / tail arm")
      .def_readwrite("height", &GustFeedforward::height, "rotor speed -= gust thrust / (dT/dOmega)")
      .def_readwrite("yaw_lead", &GustFeedforward::yaw_lead, "lead of the tail correction, s")
      .def_readwrite("yaw_lag", &GustFeedforward::yaw_lag, "lag of the tail correction, s (> 0)")
      .def_readwrite("height_lead", &GustFeedforward::height_lead, "lead of the rotor-speed correction, s")
      .def_readwrite("height_lag", &GustFeedforward::height_lag, "lag of the rotor-speed correction, s (> 0)")
      .def("validate", &GustFeedforward::validate)
      .def("__repr__", [](const GustFeedforward& g) {
        return py::str("GustFeedforward(yaw={!r}, height={!r}, yaw_lead={!r}, yaw_lag={!r}, height_lead={!r}, "
                       "height_lag={!r})")
            .format(g.yaw, g.height, g.yaw_lead, g.yaw_lag, g.height_lead, g.height_lag)
            .cast<std::string>();
      });

  py::class_<RotorLoadModel>(m, "RotorLoadModel",
                             "Hover rotor relations of one helicopter (uniform inflow, mu = 0): C_T from the "
                             "accelerometer and rotor speed, C_Q(C_T), C_T at an axial inflow ratio.")
      .def(py::init<const HelicopterParams&>(), py::arg("params") = HelicopterParams{})
      .def("thrust_coefficient", &RotorLoadModel::thrust_coefficient, py::arg("specific_force_z"), py::arg("rotor_speed"))
      .def("torque_coefficient", &RotorLoadModel::torque_coefficient, py::arg("thrust_coefficient"))
      .def("axial_thrust_coefficient", &RotorLoadModel::axial_thrust_coefficient, py::arg("mu_z"))
      .def("torque", &RotorLoadModel::torque, py::arg("torque_coefficient"), py::arg("rotor_speed"))
      .def("thrust", &RotorLoadModel::thrust, py::arg("thrust_coefficient"), py::arg("rotor_speed"));

  py::class_<ControllerConfig>(m, "ControllerConfig", "All gains and limits of the cascaded controller (JSON round trip in snaphover.control).")
      .def(py::init<>(), "The C++ built-in defaults (equal to the shipped tuned gains).")
      .def_static(
          "pid_names",
          [] {
            py::list out;
            ControllerConfig::for_each_pid([&out](const char* name, auto) { out.append(name); });
            return py::tuple(out);
          },
          "The six PIDs' names, in order.")
      .def_readwrite("roll", &ControllerConfig::roll, "roll error (rad) -> d_lat (rad)")
      .def_readwrite("pitch", &ControllerConfig::pitch, "pitch error (rad) -> d_lon (rad)")
      .def_readwrite("x", &ControllerConfig::x, "forward error (m) -> -pitch command (rad)")
      .def_readwrite("y", &ControllerConfig::y, "right error (m) -> roll command (rad)")
      .def_readwrite("height", &ControllerConfig::height, "height error (m) -> rotor-speed offset (rad/s)")
      .def_readwrite("yaw", &ControllerConfig::yaw, "heading error (rad) -> -tail-thrust offset (N)")
      .def_readwrite("trim", &ControllerConfig::trim)
      .def_readwrite("gust", &ControllerConfig::gust)
      .def_readwrite("rotor_command_lag", &ControllerConfig::rotor_command_lag,
                     "first-order lag on the rotor-speed command, s (0: none); the yaw feedforward's lead is "
                     "reduced by it (cpp/control/cascaded.hpp)")
      .def("validate", &ControllerConfig::validate);

  py::class_<AttitudeCommand>(m, "AttitudeCommand")
      .def(py::init([](double roll, double pitch) { return AttitudeCommand{roll, pitch}; }),
           py::arg("roll") = 0.0, py::arg("pitch") = 0.0)
      .def_readwrite("roll", &AttitudeCommand::roll)
      .def_readwrite("pitch", &AttitudeCommand::pitch)
      .def("__repr__", [](const AttitudeCommand& a) {
        return py::str("AttitudeCommand(roll={!r}, pitch={!r})").format(a.roll, a.pitch).cast<std::string>();
      });

  py::class_<CascadedController>(m, "CascadedController",
                                 "Cascaded PID hover controller: outer position/velocity loop at the camera "
                                 "rate, inner attitude, height and yaw loops at the dynamics rate.")
      .def(py::init<const ControllerConfig&, const RotorLoadModel&>(), py::arg("config") = ControllerConfig{},
           py::arg("rotor") = RotorLoadModel{})
      .def("observe_rotor_load", &CascadedController::observe_rotor_load, py::arg("specific_force_z"),
           py::arg("rotor_speed"), py::arg("climb_rate"), py::arg("dt"),
           "Accelerometer body-z specific force (m/s^2), rotor speed (rad/s), climb rate (m/s up) for the gust "
           "feedforward; call before update_inner.")
      .def("update_outer", &CascadedController::update_outer, py::arg("position_error_ne"),
           py::arg("velocity_ne"), py::arg("yaw"), py::arg("dt"),
           "Position error (reference - estimate, north/east m) and velocity estimate (north/east m/s) "
           "-> AttitudeCommand (rad), held for update_inner.")
      .def("update_inner", &CascadedController::update_inner, py::arg("euler"), py::arg("rates"),
           py::arg("height_error"), py::arg("climb_rate"), py::arg("yaw_error"), py::arg("dt"),
           "IMU attitude (roll, pitch, yaw) and rates (p, q, r), height error (m, up), climb rate (m/s), "
           "heading error (rad) -> Controls.")
      .def_property("position_feedback", &CascadedController::position_feedback,
                    &CascadedController::set_position_feedback)
      .def_property("attitude_command", &CascadedController::attitude_command,
                    &CascadedController::set_attitude_command)
      .def("reset", &CascadedController::reset)
      .def_property_readonly("config", &CascadedController::config)
      .def_property_readonly("roll_pid", &CascadedController::roll_pid, py::return_value_policy::reference_internal)
      .def_property_readonly("pitch_pid", &CascadedController::pitch_pid, py::return_value_policy::reference_internal)
      .def_property_readonly("x_pid", &CascadedController::x_pid, py::return_value_policy::reference_internal)
      .def_property_readonly("y_pid", &CascadedController::y_pid, py::return_value_policy::reference_internal)
      .def_property_readonly("height_pid", &CascadedController::height_pid, py::return_value_policy::reference_internal)
      .def_property_readonly("yaw_pid", &CascadedController::yaw_pid, py::return_value_policy::reference_internal);

  m.def("wrap_angle", &wrap_angle, py::arg("angle"), "Wraps an angle to [-pi, pi).");
}

}  // namespace snaphover::bindings
