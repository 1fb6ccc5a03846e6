// Bindings of the closed loop's stages (cpp/sim/) in the submodule _core.stages, so that each
// stage can be driven and tested alone. Types only.
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <memory>

#include "bindings/bindings.hpp"
#include "sim/estimation.hpp"
#include "sim/frame_data.hpp"
#include "sim/imu.hpp"
#include "sim/mission.hpp"
#include "sim/render_ahead.hpp"
#include "sim/wind_schedule.hpp"

namespace py = pybind11;

namespace snaphover::bindings {

namespace {
// A stage keeps a reference to its config: the Python object owns a copy next to the stage.
template <typename Stage>
struct WithConfig {
  std::unique_ptr<ClosedLoopConfig> config;
  std::unique_ptr<Stage> stage;
};
}  // namespace

void bind_stages(py::module_& parent) {
  py::module_ m = parent.def_submodule("stages", "The closed loop's stages, one at a time (cpp/sim/).");

  // The data between the stages are bound with the closed loop (bind_sim.cpp); here too.
  m.attr("VisionMeasurement") = parent.attr("VisionMeasurement");
  m.attr("Estimate") = parent.attr("Estimate");

  py::class_<ImuSample>(m, "ImuSample", "One IMU sample (read-only).")
      .def_readonly("euler", &ImuSample::euler, "Attitude (roll, pitch, yaw), 3-2-1, rad (3,).")
      .def_readonly("rates", &ImuSample::rates, "Gyro rates (p, q, r), body axes, rad/s (3,).")
      .def_readonly("accel", &ImuSample::accel, "Specific force, body axes, m/s^2 (3,).");

  py::class_<ImuModel>(m, "ImuModel", R"doc(The IMU: truth plus bias plus seeded white noise.

Parameters
----------
params : snaphover._core.ImuParams
)doc")
      .def(py::init<const ImuParams&>(), py::arg("params"))
      .def("sample", &ImuModel::sample, py::arg("euler"), py::arg("rates"), py::arg("specific_force"),
           "One ImuSample of the true attitude (rad), body rates (rad/s) and specific force (body, m/s^2).");

  using MissionStage = WithConfig<Mission>;
  py::class_<MissionStage>(m, "Mission", R"doc(Events, triggers, references and feedback modes of a run.

Parameters
----------
config : snaphover.ClosedLoopConfig
    The run (copied; validated).
on_position_feedback : callable, optional
    Called with True or False when position feedback is switched.
)doc")
      .def(py::init([](const ClosedLoopConfig& config, std::function<void(bool)> on_position_feedback) {
             auto out = std::make_unique<MissionStage>();
             out->config = std::make_unique<ClosedLoopConfig>(config);
             out->stage = std::make_unique<Mission>(*out->config, std::move(on_position_feedback));
             return out;
           }),
           py::arg("config"), py::arg("on_position_feedback") = std::function<void(bool)>())
      .def("begin_frame",
           [](MissionStage& s, double t, bool has_snapshot, bool flow_valid, const Eigen::Vector2d& flow_velocity) {
             return s.stage->begin_frame(t, has_snapshot, flow_valid, flow_velocity);
           },
           py::arg("t"), py::arg("has_snapshot"), py::arg("flow_valid"), py::arg("flow_velocity"),
           "Fire what is due at ``t`` (s), given whether there is a snapshot and this frame's flow (valid flag, "
           "velocity (north, east) in m/s); returns True when the snapshot must be taken in this frame.")
      .def("snapshot_taken", [](MissionStage& s) { s.stage->snapshot_taken(); }, "Tell it the snapshot was taken.")
      .def("step_reference", [](MissionStage& s, double t, double dt) { s.stage->step_reference(t, dt); },
           py::arg("t"), py::arg("dt"), "Move the height reference over one step of ``dt`` s at time ``t`` (s).")
      .def("request_snapshot", [](MissionStage& s) { s.stage->request_snapshot(); },
           "Take the snapshot at the next frame.")
      .def("set_height_target", [](MissionStage& s, double h) { s.stage->set_height_target(h); }, py::arg("height"),
           "A new target height, m (> 0).")
      .def_property_readonly("frame_dropped", [](const MissionStage& s) { return s.stage->frame_dropped(); },
                             "Whether this frame is in a camera dropout.")
      .def_property_readonly("position_feedback", [](const MissionStage& s) { return s.stage->position_feedback(); },
                             "Whether position feedback is on.")
      .def_property_readonly("velocity_feedback", [](const MissionStage& s) { return s.stage->velocity_feedback(); },
                             "Whether optic-flow damping is on.")
      .def_property_readonly("horizontal_source", [](const MissionStage& s) { return s.stage->horizontal_source(); },
                             "The outer loop's HorizontalSource now.")
      .def_property_readonly("height_reference", [](const MissionStage& s) { return s.stage->height_reference(); },
                             "The height reference now, m.")
      .def_property_readonly("yaw_reference", [](const MissionStage& s) { return s.stage->yaw_reference(); },
                             "The heading reference now, rad.");

  using EstimationStage = WithConfig<Estimation>;
  py::class_<EstimationStage>(m, "Estimation", R"doc(The closed loop's estimators, px to m, and the re-take rule.

Parameters
----------
config : snaphover.ClosedLoopConfig
    The run (copied; validated).
focal_px : float
    The camera's focal length, px (> 0).
)doc")
      .def(py::init([](const ClosedLoopConfig& config, double focal_px) {
             auto out = std::make_unique<EstimationStage>();
             out->config = std::make_unique<ClosedLoopConfig>(config);
             out->stage = std::make_unique<Estimation>(*out->config, focal_px);
             return out;
           }),
           py::arg("config"), py::arg("focal_px"))
      .def("snapshot_taken", [](EstimationStage& s, double t) { s.stage->snapshot_taken(t); }, py::arg("t"),
           "Tell it the snapshot was taken at ``t`` (s).")
      .def("correct",
           [](EstimationStage& s, const VisionMeasurement& m, const Eigen::Vector3d& euler, bool has_snapshot,
              double true_height, double t) { s.stage->correct(m, euler, has_snapshot, true_height, t); },
           py::arg("measurement"), py::arg("euler"), py::arg("has_snapshot"), py::arg("true_height"), py::arg("t"),
           "Correct the estimators with one frame's VisionMeasurement, the attitude (rad), whether there is a "
           "snapshot, the true height (m; truth height source) and the time (s).")
      .def("retake_due",
           [](const EstimationStage& s, const VisionMeasurement& m, bool has_snapshot) {
             switch (s.stage->retake_due(m, has_snapshot)) {
               case Estimation::Retake::Displaced: return "displaced";
               case Estimation::Retake::Lost: return "lost";
               case Estimation::Retake::None: break;
             }
             return "none";
           },
           py::arg("measurement"), py::arg("has_snapshot"),
           "Whether the snapshot must be re-taken after this measurement: 'none', 'displaced' or 'lost'.")
      .def_property_readonly("estimate", [](const EstimationStage& s) { return s.stage->estimate(); },
                             "The current Estimate (north, east; m and m/s).")
      .def_property_readonly("velocity", [](const EstimationStage& s) { return s.stage->velocity(); },
                             "The velocity the outer loop damps with (north, east), m/s.")
      .def_property_readonly("height", [](const EstimationStage& s) { return s.stage->height(); },
                             "The height estimate, m.");

  using Winds = WithConfig<WindSchedule>;
  py::class_<Winds>(m, "WindSchedule", R"doc(The winds of every dynamics step, drawn frame by frame in order.

Parameters
----------
config : snaphover.ClosedLoopConfig
    The run (copied; validated).
frames_kept : int, default 1
    How many drawn frames are kept for :meth:`frame`.
convection_lag : int, default -1
    Frames between a recorded airspeed and the gusts it convects, >= frames_kept - 1 (-1:
    frames_kept - 1).
)doc")
      .def(py::init([](const ClosedLoopConfig& config, int frames_kept, int convection_lag) {
             auto out = std::make_unique<Winds>();
             out->config = std::make_unique<ClosedLoopConfig>(config);
             out->stage = std::make_unique<WindSchedule>(*out->config, out->config->steps_per_frame(), frames_kept,
                                                         convection_lag);
             return out;
           }),
           py::arg("config"), py::arg("frames_kept") = 1, py::arg("convection_lag") = WindSchedule::kLagOfFramesKept)
      .def("record_airspeed", [](Winds& w, int k, double airspeed) { w.stage->record_airspeed(k, airspeed); },
           py::arg("k"), py::arg("airspeed"), "Record the airspeed (m/s) at the start of frame ``k``, in frame order.")
      .def("convection_speed", [](const Winds& w, int k) { return w.stage->convection_speed(k); }, py::arg("k"),
           "The convection speed (m/s) of kept frame ``k``'s gusts (NaN: none).")
      .def("draw_until", [](Winds& w, int frame_end) { w.stage->draw_until(frame_end); }, py::arg("frame_end"),
           "Draw the winds of every frame before ``frame_end``.")
      .def("frame", [](const Winds& w, int k) { return w.stage->frame(k); }, py::arg("k"),
           "The steps_per_frame winds (NED, m/s), (steps_per_frame, 3), of drawn frame ``k`` still kept.");

  m.def("render_lookahead_frames", &RenderAhead::lookahead_frames, py::arg("delay_steps"),
        py::arg("steps_per_frame"), py::arg("max_frames"),
        "The frames the servo delay (``delay_steps`` dynamics steps) lets the loop render ahead, at most ``max_frames``.");
  m.def(
      "check_render_ahead",
      &RenderAhead::check_invariant, py::arg("lookahead"), py::arg("delay_steps"), py::arg("steps_per_frame"),
      "The render-ahead invariant: raises ValueError unless lookahead >= 1 and lookahead * steps_per_frame <= "
      "delay_steps.");
}

}  // namespace snaphover::bindings
