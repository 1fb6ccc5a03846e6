// The telemetry schema of the closed loop, declared once: one struct per time base, whose
// visit() lists every channel's name with its field (sim/telemetry.hpp turns that into the
// table's channels and rows; the bindings hand the tables to Python as they are). A field left
// at NaN is a value not measured or estimated at that sample. sim/recorders.hpp fills them.
#pragma once

#include <Eigen/Core>

#include "sim/frame_data.hpp"
#include "sim/telemetry.hpp"

namespace snaphover {

// One row per camera frame, at t_k after the vision, the estimators and the outer loop.
struct CameraRecord {
  using V2 = Eigen::Vector2d;
  using V3 = Eigen::Vector3d;
  double t = kMissing;                                    // s
  V3 position = V3::Constant(kMissing);                   // NED m (truth, body)
  V3 velocity = V3::Constant(kMissing);                   // NED m/s (truth)
  V3 euler = V3::Constant(kMissing);                      // rad (truth)
  V3 rates = V3::Constant(kMissing);                      // body rad/s (truth)
  V3 camera_position = V3::Constant(kMissing);            // NED m, with the rotor vibration
  V2 flow_px = V2::Constant(kMissing);                    // content px per frame (derotated)
  V2 flow_velocity = V2::Constant(kMissing);              // NED m/s from this frame's flow
  double flow_valid = 0.0;                                // 1: flow_px measured
  V2 velocity_estimate = V2::Constant(kMissing);          // NED m/s the outer loop damps with
  V2 snapshot_px = V2::Constant(kMissing);                // content px against the snapshot
  V2 snapshot_position = V2::Constant(kMissing);          // NED m from the first snapshot point
  double snapshot_valid = 0.0;                            // 1: snapshot_px measured
  double snapshot_count = 0.0;                            // snapshots taken so far
  double snapshot_correlation = kMissing;                 // the lock check's correlation
  double snapshot_lock = kMissing;                        // LockState; NaN: no snapshot or dropped
  double frame_dropped = 0.0;                             // 1: no image this frame
  double vision_gap = kMissing;                           // s since the last valid flow or snapshot
                                                          // (0: this frame; NaN: not vision-fed)
  double height_estimate = kMissing;                      // m (vision height sources)
  double vertical_velocity_estimate = kMissing;           // m/s up
  double loom = kMissing;                                 // 1/s (> 0 climbing)
  double scale_change = kMissing;                         // against the snapshot
  double integrated_height = kMissing;                    // m (take-off bootstrap)
  double scale_height = kMissing;                         // m: the height that scales px to m
  double rotor_speed = kMissing;                          // rad/s (truth)
  V2 attitude_command = V2::Constant(kMissing);           // roll, pitch rad (outer loop)
  Eigen::Vector4d command = Eigen::Vector4d::Constant(kMissing);  // the last servo command
  V3 wind = V3::Constant(kMissing);                       // NED m/s at the frame's first step
  double gust_convection_speed = kMissing;                // m/s the gusts pass at (NaN: no gusts)
  double height_reference = kMissing;                     // m
  double position_feedback = kMissing;                    // 1: on
  double velocity_feedback = kMissing;                    // 1: on

  template <typename F>
  void visit(F&& f) const {
    f("t", t);
    f("position", position);
    f("velocity", velocity);
    f("euler", euler);
    f("rates", rates);
    f("camera_position", camera_position);
    f("flow_px", flow_px);
    f("flow_velocity", flow_velocity);
    f("flow_valid", flow_valid);
    f("velocity_estimate", velocity_estimate);
    f("snapshot_displacement_px", snapshot_px);
    f("snapshot_position", snapshot_position);
    f("snapshot_valid", snapshot_valid);
    f("snapshot_count", snapshot_count);
    f("snapshot_correlation", snapshot_correlation);
    f("snapshot_lock", snapshot_lock);
    f("frame_dropped", frame_dropped);
    f("vision_gap", vision_gap);
    f("height_estimate", height_estimate);
    f("vertical_velocity_estimate", vertical_velocity_estimate);
    f("loom", loom);
    f("scale_change", scale_change);
    f("integrated_height", integrated_height);
    f("scale_height", scale_height);
    f("rotor_speed", rotor_speed);
    f("attitude_command", attitude_command);
    f("command", command);
    f("wind", wind);
    f("gust_convection_speed", gust_convection_speed);
    f("height_reference", height_reference);
    f("position_feedback", position_feedback);
    f("velocity_feedback", velocity_feedback);
  }
};

// One row per dynamics step (record_dynamics), before the step.
struct DynamicsRecord {
  using V3 = Eigen::Vector3d;
  double t = kMissing;
  V3 position = V3::Constant(kMissing);
  V3 velocity = V3::Constant(kMissing);
  V3 euler = V3::Constant(kMissing);
  V3 rates = V3::Constant(kMissing);
  Eigen::Vector2d flapping = Eigen::Vector2d::Constant(kMissing);  // a1, b1 rad
  double rotor_speed = kMissing;
  double tail_thrust = kMissing;
  Eigen::Vector4d command = Eigen::Vector4d::Constant(kMissing);
  Eigen::Vector4d servo = Eigen::Vector4d::Constant(kMissing);
  V3 wind = V3::Constant(kMissing);
  V3 specific_force = V3::Constant(kMissing);  // body m/s^2 (zero when not evaluated)
  double height_estimate = kMissing;
  double vertical_velocity_estimate = kMissing;

  template <typename F>
  void visit(F&& f) const {
    f("dyn_t", t);
    f("dyn_position", position);
    f("dyn_velocity", velocity);
    f("dyn_euler", euler);
    f("dyn_rates", rates);
    f("dyn_flapping", flapping);
    f("dyn_rotor_speed", rotor_speed);
    f("dyn_tail_thrust", tail_thrust);
    f("dyn_command", command);
    f("dyn_servo", servo);
    f("dyn_wind", wind);
    f("dyn_specific_force", specific_force);
    f("dyn_height_estimate", height_estimate);
    f("dyn_vertical_velocity_estimate", vertical_velocity_estimate);
  }
};

// One row per kept camera image (record_frames = n: frames 0, n, 2n, ...), at t_k before the
// vision.
struct ImageRecord {
  double t = kMissing;  // s
  int frame = 0;        // the frame number: the row of the camera-rate channels
  ImageView pixels;     // rows x cols uint8, the image the vision saw

  // A row's prototype for TelemetryTable::add_channels: the images' size.
  static ImageRecord of_size(int rows, int cols) {
    ImageRecord r;
    r.pixels.rows = rows;
    r.pixels.cols = cols;
    return r;
  }

  template <typename F>
  void visit(F&& f) const {
    f("image_t", t);
    f("image_frame", frame);
    f("image_pixels", pixels);
  }
};

}  // namespace snaphover
