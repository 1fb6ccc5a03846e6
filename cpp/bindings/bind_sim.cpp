// Bindings of cpp/sim/ (the closed loop) and of the vision height estimators in
// cpp/control/estimators.hpp. Types only: no logic here.
#include <pybind11/stl.h>

#include "bindings/bindings.hpp"
#include "control/estimators.hpp"

namespace py = pybind11;

namespace snaphover::bindings {
namespace {

void bind_estimators(py::module_& m) {
  py::class_<HeightFilterParams>(m, "HeightFilterParams",
                                 "Settings of the 3D snapshot height filter (SPEC eq 11-15).")
      .def(py::init<>())
      .def(py::init([](double alpha, double beta, double gravity, bool loom_scale_by_estimate) {
             HeightFilterParams p;
             p.alpha = alpha;
             p.beta = beta;
             p.gravity = gravity;
             p.loom_scale_by_estimate = loom_scale_by_estimate;
             p.validate();
             return p;
           }),
           py::arg("alpha") = 0.1, py::arg("beta") = 0.1, py::arg("gravity") = 9.81,
           py::arg("loom_scale_by_estimate") = false)
      .def_readwrite("alpha", &HeightFilterParams::alpha, "eq 14 weight of the loom climb rate")
      .def_readwrite("beta", &HeightFilterParams::beta, "eq 15 weight of the snapshot range")
      .def_readwrite("gravity", &HeightFilterParams::gravity, "m/s^2")
      .def_readwrite("loom_scale_by_estimate", &HeightFilterParams::loom_scale_by_estimate,
                     "scale the loom by the current height estimate instead of Z0")
      .def("validate", &HeightFilterParams::validate)
      .def("__repr__", [](const HeightFilterParams& p) {
        return "HeightFilterParams(alpha=" + std::to_string(p.alpha) + ", beta=" + std::to_string(p.beta) + ")";
      });

  py::class_<SnapshotHeightFilter>(m, "SnapshotHeightFilter",
                                   "Height Z (m, up) and climb rate w (m/s, up) from the vertical "
                                   "accelerometer, frame-to-frame loom and the snapshot scale change "
                                   "(SPEC eq 11-15).")
      .def(py::init<const HeightFilterParams&>(), py::arg("params") = HeightFilterParams{})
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
      .def(py::init<double>(), py::arg("initial_height") = 1.0)
      .def("reset", &LoomHeightIntegrator::reset, py::arg("initial_height"))
      .def("update", &LoomHeightIntegrator::update, py::arg("loom_per_frame"),
           "One frame: h <- h / (1 - L_frame); returns the new height (m).")
      .def_property_readonly("height", &LoomHeightIntegrator::height)
      .def_property_readonly("frames", &LoomHeightIntegrator::frames);
}

}  // namespace

void bind_sim(py::module_& m) { bind_estimators(m); }

}  // namespace snaphover::bindings
