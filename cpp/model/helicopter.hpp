// The nonlinear Revolutor H-610 flight-dynamics model (docs/model.md, § Rotor thrust and inflow to
// § Trim and linearisation).
//
// Continuous states (integrated by fixed-step RK4): NED position, body velocity, Euler angles
// (roll, pitch, yaw; 3-2-1), body rates, tip-path-plane flapping a (aft) and b (right), main
// rotor speed Omega and tail-rotor thrust Y_tr. Discrete states: the transport delay line
// (a ring buffer of commands per channel) and the servo outputs (first-order lag, exactly
// discretised, then rate and position limits). The servo outputs are the controls "at the
// rotor": cyclic d_lon and d_lat in rad (Alon = Blat = 1), the rotor-speed setpoint the motor
// follows with tau_Omega, and the tail-thrust setpoint the tail motor follows with tau_tr.
//
// Within one step the servo output moves linearly from its value at the start of the step to
// its value at the end (second-order accurate, and exact for a rate-limited segment); the RK4
// stages sample that ramp. Wind is held over the step.
#pragma once

#include <Eigen/Core>
#include <cstddef>

#include "common/busy.hpp"
#include "model/actuators.hpp"
#include "model/dynamics.hpp"
#include "model/params.hpp"
#include "model/rotor.hpp"
#include "model/state.hpp"
#include "model/trim.hpp"

namespace snaphover {

// The dynamics step of the closed loop and of a Helicopter made without one, s (1 kHz).
inline constexpr double kDefaultDynamicsStep = 1e-3;

// The model composed (model/data split, as in MuJoCo): the parameters and their derived
// constants, the free functions of the parts (rotor.hpp, drivetrain.hpp, rigid_body.hpp,
// ground.hpp, dynamics.hpp, trim.hpp) and the actuators (actuators.hpp), with the mutable data
// of one vehicle: its continuous state, servo outputs, delay line and time, stepped by RK4.
class Helicopter {
 public:
  explicit Helicopter(const HelicopterParams& params = HelicopterParams(), double dt = kDefaultDynamicsStep);

  // Thread rule (common/busy.hpp): one call at a time. run() (which the bindings call without
  // the GIL), step(), reset() and assign() mark the helicopter busy for their length; any of
  // them, or a read of the changing state (state(), state_vector(), record(), time(), steps(),
  // state_is_finite(), rotor_outputs(), specific_force_body(), on_ground()), from another thread
  // meanwhile throws std::runtime_error ("Helicopter is busy: ..."). The parameters, dt(),
  // delay_steps(), trim_hover(), linearize() and derivatives() do not depend on the state and
  // may be called at any time.
  bool running() const { return busy_.busy(); }
  // Copies everything (parameters, state, delay line, servo outputs, time) from `other`; throws
  // busy if either is in a call on another thread.
  void assign(const Helicopter& other);

  // Sets the state (servo outputs included) and fills every delay line with `delay_fill`.
  void reset(const HelicopterState& state, const Controls& delay_fill);
  void reset(const Trim& trim) { reset(trim.state, trim.controls); }

  // One RK4 step of dt with `command` entering the delay line and the wind held.
  // Returns state_is_finite(); throws std::invalid_argument on a non-finite command or wind.
  bool step(const Controls& command, const Eigen::Vector3d& wind_ned = Eigen::Vector3d::Zero());

  // An input of run(): `rows` rows of `cols` doubles, row-major; one row is used for every step,
  // n rows one per step. one_dimensional: it came as a flat (cols,) array (for messages).
  struct StepInput {
    const double* data = nullptr;  // null: none (calm air for the wind)
    long rows = 0;
    long cols = 0;
    bool one_dimensional = false;
  };
  // n steps with the commands (4 columns) and the winds (3 columns, NED m/s) of each step, or
  // one row for all; throws std::invalid_argument naming the input for any other shape. The
  // history as below.
  int run(int n, const StepInput& commands, const StepInput& winds, double* history);

  // n steps; commands and winds are row-major (rows of 4 / 3 doubles) with a stride in rows
  // (0 = the same row every step). Writes up to n + 1 rows of kNumRecorded doubles (the
  // initial state, then after every step) to `history` if not null. Stops early at a
  // non-finite state; returns the number of steps taken.
  int run(int n, const double* commands, std::ptrdiff_t command_stride, const double* winds,
          std::ptrdiff_t wind_stride, double* history);

  HelicopterState state() const;
  ContinuousState state_vector() const {
    busy_.check("Helicopter", "state_vector");
    return x_;
  }
  void record(double* row) const;  // kNumRecorded doubles
  bool state_is_finite() const;
  double time() const {
    busy_.check("Helicopter", "time");
    return static_cast<double>(steps_) * dt_;
  }
  long long steps() const {
    busy_.check("Helicopter", "steps");
    return steps_;
  }
  double dt() const { return dt_; }
  int delay_steps() const { return delay_line_.steps(); }
  // The delay every channel has, steps: what a prediction of the state may rely on (0 when the
  // rotor-speed and tail channels skip the delay).
  int common_delay_steps() const { return params_.delay_rotor_and_tail ? delay_line_.steps() : 0; }
  const HelicopterParams& params() const { return params_; }
  const RotorConstants& constants() const { return constants_; }

  // What an ideal accelerometer at the CG reads, body axes, m/s^2: aerodynamic force / m
  // (about (0, 0, -g) in hover), at the current state, servo outputs and last wind.
  Eigen::Vector3d specific_force_body() const;
  /// The same in the wind wind_ned (m/s, NED) instead of the last step's: what an
  /// accelerometer reads at this instant when the air has just changed.
  Eigen::Vector3d specific_force_body(const Eigen::Vector3d& wind_ned) const;
  // A skid point touches or penetrates the ground plane (false without ground_contact).
  bool on_ground() const;
  // Level, at rest on the skids at the origin, rotor stopped: the state after construction.
  HelicopterState resting_on_ground() const;
  RotorOutputs rotor_outputs() const;                                  // in the last step's wind
  RotorOutputs rotor_outputs(const Eigen::Vector3d& wind_ned) const;   // in this wind (NED, m/s)

  // Hover trim: zero ground velocity and rates at the given height and yaw, in a steady wind.
  // Solves for rotor speed, tail thrust, roll, pitch, flapping and cyclic (Newton): the free
  // trim_hover (trim.hpp) of params().
  Trim trim_hover(double height = kHoverHeight, double yaw = 0.0,
                  const Eigen::Vector3d& wind_ned = Eigen::Vector3d::Zero()) const;
  // Central-difference Jacobians of the continuous dynamics at the trim (linearize, trim.hpp).
  Linearization linearize(const Trim& trim) const;

  // The continuous dynamics xdot = f(x, u, wind) with u the servo outputs (continuous_dynamics,
  // dynamics.hpp). `inflow` is the warm start of the inflow solve and receives the solution.
  // Allocation-free.
  void derivatives(const ContinuousState& x, const Eigen::Vector4d& u, const Eigen::Vector3d& wind_ned,
                   double& inflow, ContinuousState& xdot, RotorOutputs* outputs = nullptr) const;
  // The same from the standard warm start (kInflowWarmStart), returning xdot.
  ContinuousState derivatives(const ContinuousState& x, const Eigen::Vector4d& u,
                              const Eigen::Vector3d& wind_ned) const;

 private:
  // The unguarded parts of step(), record() and state_is_finite() (a guarded call uses them).
  bool advance(const Controls& command, const Eigen::Vector3d& wind_ned);
  void record_unchecked(double* row) const;
  bool finite_unchecked() const { return x_.allFinite() && servo_.allFinite(); }

  HelicopterParams params_;
  RotorConstants constants_;
  double dt_;
  DelayLine delay_line_;
  Servos servos_;

  ContinuousState x_;
  Eigen::Vector4d servo_;  // servo outputs
  Eigen::Vector3d wind_ = Eigen::Vector3d::Zero();  // last wind, for specific_force_body()
  double inflow_;          // inflow warm start
  long long steps_ = 0;
  BusyFlag busy_;
};

}  // namespace snaphover
