"""
snaphover C++ core: helicopter dynamics, turbulence, the camera and its renderers (CPU, EGL, OSMesa), I2A vision, control, the closed loop
"""
from __future__ import annotations
import collections.abc
import numpy
import numpy.typing
import typing
from . import stages
__all__: list[str] = ['AttitudeCommand', 'CONTINUOUS_STATE_NAMES', 'Camera', 'CascadedController', 'ClosedLoop', 'ClosedLoopConfig', 'ControllerConfig', 'ControllerTrim', 'Controls', 'DrydenGenerator', 'DrydenParams', 'DrydenScales', 'Estimate', 'Event', 'EventKind', 'ExternalEstimate', 'FlowField', 'FlowVelocityFilter', 'FrameObservation', 'Ground', 'GustConvection', 'GustFeedforward', 'HOVER_HEIGHT', 'HeightFilterParams', 'HeightSource', 'Helicopter', 'HelicopterParams', 'HelicopterState', 'HorizontalSource', 'I2ACore', 'I2AMode', 'I2AParams', 'INPUT_NAMES', 'ImuParams', 'Linearization', 'LockParams', 'LockState', 'LoomHeightIntegrator', 'Pid', 'PidGains', 'PreparedImage', 'RenderSettings', 'Renderer', 'Rng', 'RotorConstants', 'RotorLoadModel', 'RotorOutputs', 'STANDARD_GRAVITY', 'STATE_NAMES', 'ScaleMode', 'Similarity', 'SnapshotHeightFilter', 'SnapshotLostAction', 'SnapshotMatch', 'SnapshotTracker', 'SnapshotTrigger', 'Translation', 'Trim', 'VelocityFilterParams', 'VibrationModel', 'VibrationParams', 'VisionLostAction', 'VisionMeasurement', 'attitude_shift_px', 'derived_seed', 'dryden_psd', 'dryden_rate_psd', 'dryden_scales', 'gl_backend_choices', 'gl_backends_built', 'gl_info', 'height_ratio', 'image_to_body', 'image_to_ned', 'loom', 'mean_flow', 'registration_correlation', 'resolve_gl_backend', 'scale_change', 'stages', 'wrap_angle']
class HelicopterParams:
    """
    Revolutor H-610 parameters (SPEC section 2). Every field is settable; a bad value raises ValueError naming the field. HelicopterParams(**fields) sets several at once.
    """
    __hash__: typing.ClassVar[None] = None
    @staticmethod
    def fields() -> list[str]:
        """
        The names of all fields.
        """
    @staticmethod
    def ranges() -> dict:
        """
        The plausible range of each physical field, {name: (min, max, unit)}; validation refuses values outside.
        """
    def __eq__(self, arg0: HelicopterParams) -> bool:
        ...
    def __getstate__(self) -> dict:
        ...
    def __init__(self, **kwargs) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: dict) -> None:
        ...
    def to_dict(self) -> dict:
        ...
    def validate(self) -> None:
        """
        Raise ValueError naming the first bad field.
        """
    @property
    def aerodynamics(self) -> bool:
        """
        False: no rotor or tail forces and moments (pure rigid body)
        """
    @aerodynamics.setter
    def aerodynamics(self, arg1: bool) -> None:
        ...
    @property
    def air_density(self) -> float:
        """
        kg/m^3
        """
    @air_density.setter
    def air_density(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def battery_voltage(self) -> float:
        """
        the ESC's voltage ceiling, V (dc_motor)
        """
    @battery_voltage.setter
    def battery_voltage(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def blade_chord(self) -> float:
        """
        c, m
        """
    @blade_chord.setter
    def blade_chord(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def blade_flap_inertia(self) -> float:
        """
        Ib, kg m^2
        """
    @blade_flap_inertia.setter
    def blade_flap_inertia(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def blade_pitch(self) -> float:
        """
        fixed collective theta0, rad (6 deg)
        """
    @blade_pitch.setter
    def blade_pitch(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def blades(self) -> int:
        """
        number of main-rotor blades
        """
    @blades.setter
    def blades(self, arg1: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def cyclic_limit(self) -> float:
        """
        |cyclic| limit at the rotor, rad
        """
    @cyclic_limit.setter
    def cyclic_limit(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def cyclic_rate_limit(self) -> float:
        """
        cyclic servo rate limit, rad/s
        """
    @cyclic_rate_limit.setter
    def cyclic_rate_limit(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def delay_rotor_and_tail(self) -> bool:
        """
        False: the rotor-speed and tail-thrust commands skip the delay Td (the cyclic keeps it)
        """
    @delay_rotor_and_tail.setter
    def delay_rotor_and_tail(self, arg1: bool) -> None:
        ...
    @property
    def drivetrain(self) -> str:
        """
        'dc_motor' (default: DC motor, rotor inertia and ESC; the fuselage feels the motor's reaction, SPEC 3.1) or 'ideal' (rotor speed a first-order lag of its command, the fuselage feels Q_mr)
        """
    @drivetrain.setter
    def drivetrain(self, arg1: str) -> None:
        ...
    @property
    def flap_lat_gain(self) -> float:
        """
        Blat, rad/rad
        """
    @flap_lat_gain.setter
    def flap_lat_gain(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def flap_lon_gain(self) -> float:
        """
        Alon, rad/rad
        """
    @flap_lon_gain.setter
    def flap_lon_gain(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def gravity(self) -> float:
        """
        m/s^2
        """
    @gravity.setter
    def gravity(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def ground_contact(self) -> bool:
        """
        False: no ground (free fall through z = 0)
        """
    @ground_contact.setter
    def ground_contact(self, arg1: bool) -> None:
        ...
    @property
    def ground_damping(self) -> float:
        """
        N s/m, four skid points together
        """
    @ground_damping.setter
    def ground_damping(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def ground_friction(self) -> float:
        """
        N s/m viscous, four points together
        """
    @ground_friction.setter
    def ground_friction(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def ground_friction_coefficient(self) -> float:
        """
        Coulomb cap on the friction, mu
        """
    @ground_friction_coefficient.setter
    def ground_friction_coefficient(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def ground_stiffness(self) -> float:
        """
        N/m, four skid points together
        """
    @ground_stiffness.setter
    def ground_stiffness(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def hub_height(self) -> float:
        """
        h_mr, hub above CG, m
        """
    @hub_height.setter
    def hub_height(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def hub_stiffness(self) -> float:
        """
        K_beta, N m/rad
        """
    @hub_stiffness.setter
    def hub_stiffness(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def ixx(self) -> float:
        """
        roll inertia, kg m^2
        """
    @ixx.setter
    def ixx(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def iyy(self) -> float:
        """
        pitch inertia, kg m^2
        """
    @iyy.setter
    def iyy(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def izz(self) -> float:
        """
        yaw inertia, kg m^2 (assumed)
        """
    @izz.setter
    def izz(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def lift_slope(self) -> float:
        """
        a, 1/rad
        """
    @lift_slope.setter
    def lift_slope(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def mass(self) -> float:
        """
        kg
        """
    @mass.setter
    def mass(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def motor_constant(self) -> float:
        """
        k, N m/A = V s/rad (dc_motor)
        """
    @motor_constant.setter
    def motor_constant(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def profile_drag(self) -> float:
        """
        Cd0 (assumed)
        """
    @profile_drag.setter
    def profile_drag(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rotor_inertia(self) -> float:
        """
        I_r about the shaft, kg m^2 (dc_motor)
        """
    @rotor_inertia.setter
    def rotor_inertia(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rotor_radius(self) -> float:
        """
        R, m
        """
    @rotor_radius.setter
    def rotor_radius(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rotor_speed_max(self) -> float:
        """
        rad/s
        """
    @rotor_speed_max.setter
    def rotor_speed_max(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rotor_speed_min(self) -> float:
        """
        rad/s
        """
    @rotor_speed_min.setter
    def rotor_speed_min(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rotor_speed_rate_limit(self) -> float:
        """
        rad/s^2
        """
    @rotor_speed_rate_limit.setter
    def rotor_speed_rate_limit(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rotor_speed_tau(self) -> float:
        """
        rotor-speed response, s (assumed)
        """
    @rotor_speed_tau.setter
    def rotor_speed_tau(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def servo_delay(self) -> float:
        """
        transport delay Td, s (a whole number of dynamics steps)
        """
    @servo_delay.setter
    def servo_delay(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def servo_tau(self) -> float:
        """
        servo lag tau_a, s
        """
    @servo_tau.setter
    def servo_tau(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def skid_half_length(self) -> float:
        """
        m
        """
    @skid_half_length.setter
    def skid_half_length(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def skid_half_width(self) -> float:
        """
        m
        """
    @skid_half_width.setter
    def skid_half_width(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def skid_height(self) -> float:
        """
        CG above the skid contact points, m
        """
    @skid_height.setter
    def skid_height(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tail_arm(self) -> float:
        """
        l_tr, m (assumed)
        """
    @tail_arm.setter
    def tail_arm(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tail_height(self) -> float:
        """
        h_tr, m (assumed)
        """
    @tail_height.setter
    def tail_height(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tail_rotor_tau(self) -> float:
        """
        tail-thrust lag, s (assumed)
        """
    @tail_rotor_tau.setter
    def tail_rotor_tau(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tail_thrust_limit(self) -> float:
        """
        |tail thrust command|, N
        """
    @tail_thrust_limit.setter
    def tail_thrust_limit(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tail_thrust_rate_limit(self) -> float:
        """
        N/s
        """
    @tail_thrust_rate_limit.setter
    def tail_thrust_rate_limit(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class RotorConstants:
    """
    Constants derived from HelicopterParams.
    """
    @property
    def a_sigma(self) -> float:
        ...
    @property
    def disc_area(self) -> float:
        ...
    @property
    def hover_rotor_speed(self) -> float:
        ...
    @property
    def hover_thrust_coefficient(self) -> float:
        ...
    @property
    def hover_torque_coefficient(self) -> float:
        ...
    @property
    def hover_torque_per_speed2(self) -> float:
        ...
    @property
    def lock_number(self) -> float:
        ...
    @property
    def motor_resistance(self) -> float:
        """
        R_m, ohm (NaN for the ideal drivetrain)
        """
    @property
    def solidity(self) -> float:
        ...
    @property
    def thrust_scale(self) -> float:
        ...
class Controls:
    """
    Commands at the servo input: d_lon, d_lat (rad at the rotor), rotor_speed (rad/s), tail_thrust (N).
    """
    def __init__(self, d_lon: typing.SupportsFloat | typing.SupportsIndex = 0.0, d_lat: typing.SupportsFloat | typing.SupportsIndex = 0.0, rotor_speed: typing.SupportsFloat | typing.SupportsIndex = 0.0, tail_thrust: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def to_array(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        """
        [d_lon, d_lat, rotor_speed, tail_thrust]
        """
    @property
    def d_lat(self) -> float:
        ...
    @d_lat.setter
    def d_lat(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def d_lon(self) -> float:
        ...
    @d_lon.setter
    def d_lon(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rotor_speed(self) -> float:
        ...
    @rotor_speed.setter
    def rotor_speed(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tail_thrust(self) -> float:
        ...
    @tail_thrust.setter
    def tail_thrust(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class HelicopterState:
    """
    Full state: position_ned (m), velocity_body (m/s), euler (roll, pitch, yaw; rad), rates_body (rad/s), flap_a, flap_b (rad), rotor_speed (rad/s), tail_thrust (N), servo (Controls: servo outputs).
    """
    servo: Controls
    def __init__(self) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def euler(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (roll, pitch, yaw), rad
        """
    @euler.setter
    def euler(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def flap_a(self) -> float:
        ...
    @flap_a.setter
    def flap_a(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def flap_b(self) -> float:
        ...
    @flap_b.setter
    def flap_b(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def position(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        deprecated: the old name, without the frame
        """
    @position.setter
    def position(self, arg1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def position_ned(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        NED, m
        """
    @position_ned.setter
    def position_ned(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def rates(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        deprecated: the old name, without the frame
        """
    @rates.setter
    def rates(self, arg1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def rates_body(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        body (p, q, r), rad/s
        """
    @rates_body.setter
    def rates_body(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def rotor_speed(self) -> float:
        ...
    @rotor_speed.setter
    def rotor_speed(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tail_thrust(self) -> float:
        ...
    @tail_thrust.setter
    def tail_thrust(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def velocity(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        deprecated: the old name, without the frame
        """
    @velocity.setter
    def velocity(self, arg1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def velocity_body(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        body (u, v, w), m/s, ground-relative
        """
    @velocity_body.setter
    def velocity_body(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
class RotorOutputs:
    """
    Forces (N) and moments (N m) in body axes and rotor quantities.
    """
    @property
    def blowback(self) -> float:
        ...
    @property
    def flap_tau(self) -> float:
        ...
    @property
    def force(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def inflow(self) -> float:
        ...
    @property
    def moment(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def motor_current(self) -> float:
        ...
    @property
    def motor_voltage(self) -> float:
        ...
    @property
    def shaft_torque(self) -> float:
        ...
    @property
    def thrust(self) -> float:
        ...
    @property
    def thrust_coefficient(self) -> float:
        ...
    @property
    def torque(self) -> float:
        ...
class Trim:
    """
    A hover trim: state, steady controls, wind and the residual max|xdot|.
    """
    def __repr__(self) -> str:
        ...
    @property
    def controls(self) -> Controls:
        ...
    @property
    def euler(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (roll, pitch, yaw), rad
        """
    @property
    def flap_a(self) -> float:
        """
        rad
        """
    @property
    def flap_b(self) -> float:
        """
        rad
        """
    @property
    def iterations(self) -> int:
        ...
    @property
    def pitch(self) -> float:
        """
        rad
        """
    @property
    def residual(self) -> float:
        ...
    @property
    def roll(self) -> float:
        """
        rad
        """
    @property
    def rotor_speed(self) -> float:
        """
        rad/s
        """
    @property
    def state(self) -> HelicopterState:
        ...
    @property
    def tail_thrust(self) -> float:
        """
        N
        """
    @property
    def wind_ned(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
class Linearization:
    """
    Central-difference Jacobians: xdot = A dx + B du.
    """
    @property
    def A(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[16, 16]"]:
        ...
    @property
    def B(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[16, 4]"]:
        ...
class Helicopter:
    """
    The nonlinear H-610: fixed-step RK4 with servo delay and lag on every channel.
    """
    def __init__(self, params: HelicopterParams = ..., dt: typing.SupportsFloat | typing.SupportsIndex = 0.001) -> None:
        ...
    def _assign(self, other: Helicopter) -> None:
        """
        copy everything (params, state, delay line, servo, time) from another helicopter
        """
    def _linearize(self, trim: Trim) -> Linearization:
        ...
    def _run(self, n: typing.SupportsInt | typing.SupportsIndex, controls: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], wind_ned: typing.Any = None, record: bool = True) -> tuple[int, typing.Any]:
        """
        n steps in one call (GIL released); returns (steps_done, history (steps_done + 1, 20)).
        """
    def derivatives(self, x: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[16, 1]"], u: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 1]"], wind_ned: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"] = ...) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[16, 1]"]:
        """
        f(x, u, wind): the continuous dynamics, u = servo outputs
        """
    def on_ground(self) -> bool:
        """
        a skid point touches the ground
        """
    def record(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[20, 1]"]:
        """
        the 16 continuous states and the 4 servo outputs (STATE_NAMES order)
        """
    @typing.overload
    def reset(self, state: HelicopterState, delay_fill: Controls) -> None:
        ...
    @typing.overload
    def reset(self, trim: Trim) -> None:
        ...
    def resting_on_ground(self) -> HelicopterState:
        """
        level at rest on the skids, rotor stopped
        """
    @typing.overload
    def rotor_outputs(self) -> RotorOutputs:
        """
        thrust, torque, inflow, C_T, ... at the current state in the last step's wind
        """
    @typing.overload
    def rotor_outputs(self, wind_ned: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> RotorOutputs:
        """
        the same in the wind wind_ned (NED, m/s)
        """
    @typing.overload
    def specific_force_body(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        ideal accelerometer at the CG, body axes, m/s^2 (about (0, 0, -g) in hover), in the last step's wind
        """
    @typing.overload
    def specific_force_body(self, wind_ned: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        the same in the wind wind_ned (NED, m/s)
        """
    def state_is_finite(self) -> bool:
        ...
    def step(self, command: Controls, wind_ned: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"] = ...) -> bool:
        """
        One RK4 step of dt; returns whether the state is still finite.
        """
    def trim_hover(self, height: typing.SupportsFloat | typing.SupportsIndex = 1.0, yaw: typing.SupportsFloat | typing.SupportsIndex = 0.0, wind_ned: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"] = ...) -> Trim:
        ...
    @property
    def constants(self) -> RotorConstants:
        ...
    @property
    def delay_steps(self) -> int:
        ...
    @property
    def dt(self) -> float:
        """
        s
        """
    @property
    def params(self) -> HelicopterParams:
        """
        a copy of the parameters
        """
    @property
    def running(self) -> bool:
        """
        run() is in progress on another thread
        """
    @property
    def state(self) -> HelicopterState:
        ...
    @property
    def state_vector(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[16, 1]"]:
        """
        the 16 continuous states
        """
    @property
    def steps(self) -> int:
        ...
    @property
    def time(self) -> float:
        """
        s
        """
class Rng:
    """
    Seeded xoshiro256** stream, bit-identical on every platform (splitmix64 seeding,
    jump-separated substreams, Marsaglia polar normals with a portable logarithm).
    """
    def __init__(self, seed: typing.SupportsInt | typing.SupportsIndex = 0, stream: typing.SupportsInt | typing.SupportsIndex = 0) -> None:
        ...
    def jump(self) -> None:
        """
        Advance by 2^128 steps.
        """
    def next_u64(self) -> int:
        """
        The next 64 raw bits.
        """
    @typing.overload
    def normal(self) -> float:
        """
        Standard normal.
        """
    @typing.overload
    def normal(self, n: typing.SupportsInt | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
        """
        n standard normals.
        """
    def reseed(self, seed: typing.SupportsInt | typing.SupportsIndex, stream: typing.SupportsInt | typing.SupportsIndex = 0) -> None:
        ...
    @typing.overload
    def uniform(self) -> float:
        """
        Uniform on [0, 1) (top 53 bits).
        """
    @typing.overload
    def uniform(self, n: typing.SupportsInt | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
        """
        n uniforms on [0, 1).
        """
class GustConvection:
    """
    How the gust field is convected past the vehicle.
    
    Members:
    
      fixed
    
      airspeed
    """
    __members__: typing.ClassVar[dict[str, GustConvection]]
    airspeed: typing.ClassVar[GustConvection]
    fixed: typing.ClassVar[GustConvection]
    @typing.overload
    def __eq__(self, other: GustConvection) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: GustConvection) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class DrydenParams:
    """
    MIL-F-8785C low-altitude Dryden turbulence settings (SI).
    """
    @staticmethod
    def fields() -> tuple:
        """
        The field names, in order.
        """
    def __init__(self) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def validate(self) -> None:
        ...
    @property
    def airspeed(self) -> float:
        """
        Air speed, m/s (convection speed with |mean wind|; with convection 'airspeed', the initial one).
        """
    @airspeed.setter
    def airspeed(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def airspeed_floor(self) -> float:
        """
        The least convection speed with convection 'airspeed', m/s.
        """
    @airspeed_floor.setter
    def airspeed_floor(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def convection(self) -> GustConvection:
        """
        'fixed' (at max(airspeed, |mean wind|)) or 'airspeed' (the vehicle's airspeed as it flies, at least airspeed_floor; the closed loop sets it every frame).
        """
    @convection.setter
    def convection(self, arg0: GustConvection) -> None:
        ...
    @property
    def height(self) -> float:
        """
        Height above ground, m (raised to min_model_height in the formulas).
        """
    @height.setter
    def height(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def horizontal_gusts(self) -> bool:
        """
        False: no horizontal gust (u = v = 0).
        """
    @horizontal_gusts.setter
    def horizontal_gusts(self, arg0: bool) -> None:
        ...
    @property
    def mean_wind_ned(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Steady wind (N, E, D), m/s.
        """
    @mean_wind_ned.setter
    def mean_wind_ned(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def min_model_height(self) -> float:
        """
        The height below which the formulas use this one, m (MIL-F-8785C: 10 ft = 3.048 m; 0: the true height).
        """
    @min_model_height.setter
    def min_model_height(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def seed(self) -> int:
        ...
    @seed.setter
    def seed(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def span(self) -> float:
        """
        Span b of the rotational gusts, m (rotor diameter).
        """
    @span.setter
    def span(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def vertical_gusts(self) -> bool:
        """
        False: no vertical gust (w = 0; the rotor's inflow sees none).
        """
    @vertical_gusts.setter
    def vertical_gusts(self, arg0: bool) -> None:
        ...
    @property
    def w20(self) -> float:
        """
        Wind speed at 20 ft, m/s (sigma_w = 0.1 W20).
        """
    @w20.setter
    def w20(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class DrydenScales:
    """
    Derived Dryden intensities, scale lengths and convection speed.
    """
    @property
    def convection_speed(self) -> float:
        ...
    @property
    def model_height(self) -> float:
        ...
    @property
    def rate_time_constant(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def scale_length(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def sigma(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def sigma_rates(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def time_constant(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def u_axis_ne(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        ...
class DrydenGenerator:
    """
    Exactly discretised Dryden gust generator with a fixed step dt.
    """
    def __init__(self, params: DrydenParams, dt: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    def gust_ned(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    def gust_wind_axes(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    def rates_ned(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        The current rotational gust about NED axes, rad/s.
        """
    def rates_wind_axes(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        The current rotational gust (p, q, r), rad/s.
        """
    def reset(self) -> None:
        ...
    def sample(self, n: typing.SupportsInt | typing.SupportsIndex, ned: bool = False, rates: bool = False) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        n consecutive steps as an (n, 3) array (u, v, w), m/s, or (n, 6) with (p, q, r), rad/s.
        """
    def set_convection_speed(self, speed: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        convection 'airspeed' only: the convection speed from the next step on, m/s (raised to airspeed_floor); the filters are re-discretised, the field kept.
        """
    def step(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Advance dt; the gust in NED, m/s.
        """
    def step_wind_axes(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Advance dt; the gust (u, v, w) in wind axes, m/s.
        """
    @property
    def convection_speed(self) -> float:
        """
        The convection speed now, m/s.
        """
    @property
    def dt(self) -> float:
        ...
    @property
    def params(self) -> DrydenParams:
        ...
    @property
    def running(self) -> bool:
        """
        a call (sample()) is in progress on another thread
        """
    @property
    def scales(self) -> DrydenScales:
        ...
    @property
    def time(self) -> float:
        ...
class VibrationParams:
    """
    Rotor vibration of the camera pose.
    """
    @staticmethod
    def fields() -> tuple:
        """
        The field names, in order.
        """
    def __init__(self) -> None:
        ...
    def validate(self) -> None:
        ...
    @property
    def frequency_hz(self) -> float:
        """
        Hz; 0 means rotor speed / (2 pi).
        """
    @frequency_hz.setter
    def frequency_hz(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def horizontal_accel(self) -> float:
        """
        m/s^2 on body x and y.
        """
    @horizontal_accel.setter
    def horizontal_accel(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def horizontal_phase(self) -> float:
        """
        rad
        """
    @horizontal_phase.setter
    def horizontal_phase(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def vertical_accel(self) -> float:
        """
        m/s^2 on body z.
        """
    @vertical_accel.setter
    def vertical_accel(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def vertical_phase(self) -> float:
        """
        rad
        """
    @vertical_phase.setter
    def vertical_phase(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class VibrationModel:
    """
    Once-per-rev camera vibration (offset in body axes).
    """
    def __init__(self, params: VibrationParams, rotor_speed: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    def acceleration_body(self, t: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]"]:
        """
        Accelerations (m/s^2, body axes) at the times t (s), one row each.
        """
    def offset_body(self, t: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]"]:
        """
        Offsets (m, body axes) at the times t (s), one row each.
        """
    @property
    def amplitude(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def frequency_hz(self) -> float:
        ...
    @property
    def params(self) -> VibrationParams:
        ...
class Camera:
    """
    Downward-looking pinhole camera fixed to the body (SPEC section 5).
    
    Optical axis = camera +z (body down for the default mounting), image up = body forward (+x),
    image right = body right (+y). A point at camera coordinates (X, Y, Z), Z > 0, lands at
    ``col = W/2 + f Y/Z``, ``row = H/2 - f X/Z`` with ``f = (W/2)/tan(fov/2)`` (horizontal fov);
    pixel (r, c) has its centre at (c + 0.5, r + 0.5).
    
    Parameters
    ----------
    width, height : int
        Image size in pixels.
    fov : float
        Horizontal field of view in radians, 1 to 150 deg (``Camera.MIN_FOV``, ``Camera.MAX_FOV``; default 60 deg), the unit of
        ``ClosedLoopConfig.camera_fov`` and of the scenario setting ``camera_fov``.
    mount_offset : (3,) float
        Camera centre in body axes, metres.
    mount_euler : (3,) float
        Camera (roll, pitch, yaw) relative to the body, radians, 3-2-1.
    """
    MAX_FOV: typing.ClassVar[float] = 2.6179938779914944
    MIN_FOV: typing.ClassVar[float] = 0.017453292519943295
    def __init__(self, width: typing.SupportsInt | typing.SupportsIndex = 400, height: typing.SupportsInt | typing.SupportsIndex = 400, fov: typing.SupportsFloat | typing.SupportsIndex = 1.0471975511965976, mount_offset: typing.Any = (0.0, 0.0, 0.0), mount_euler: typing.Any = (0.0, 0.0, 0.0)) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def project(self, points_ned: typing.Any, position: typing.Any, euler: typing.Any) -> typing.Any:
        """
        Continuous image coordinates of world points.
        
        points_ned (N, 3) (or one point, (3,)) in metres, body pose ``position`` (NED, m) and
        ``euler`` (roll, pitch, yaw, rad). Returns (N, 2) (or (2,)) as (col, row); NaN for points on
        or behind the camera plane.
        """
    @property
    def focal_px(self) -> float:
        """
        Focal length in pixels, (W/2)/tan(fov/2).
        """
    @property
    def fov(self) -> float:
        """
        Horizontal field of view, rad.
        """
    @property
    def fov_deg(self) -> float:
        ...
    @property
    def height(self) -> int:
        ...
    @property
    def mount_euler(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def mount_offset(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def principal_point(self) -> tuple[float, float]:
        """
        (col, row) of the optical axis: (W/2, H/2).
        """
    @property
    def shape(self) -> tuple[int, int]:
        """
        (height, width) of the image.
        """
    @property
    def width(self) -> int:
        ...
class Ground:
    """
    Textured ground plane z = 0, laid like a map and mirrored into an endless field.
    
    Texel (row i, col j) covers north x in [-(i+1) s, -i s] and east y in [j s, (j+1) s] with
    s = metres_per_texel: texel (0, 0)'s corner is at the world origin, columns run east, rows run
    south. The texture repeats mirrored in x and y (the paper's tiling), so there are no seams.
    Build it with ``Ground.from_image``, ``Ground.from_tiles`` or ``Ground.default``.
    """
    DEFAULT_METRES_PER_TEXEL: typing.ClassVar[float] = 0.002
    @staticmethod
    def default(metres_per_texel: typing.SupportsFloat | typing.SupportsIndex = 0.002) -> Ground:
        """
        The shipped grass photograph (512 x 512 gray, CC0) as ground, 2 mm per texel by default.
        """
    @staticmethod
    def from_image(image: typing.Any, metres_per_texel: typing.SupportsFloat | typing.SupportsIndex = 0.002) -> Ground:
        """
        Ground from a uint8 array (H, W) gray or (H, W, 3) RGB, or from an image file path (any format Pillow reads: gray stays gray, colour becomes RGB with alpha dropped, 16-bit samples keep their high byte; ValueError for a missing or unreadable file).
        """
    @staticmethod
    def from_tiles(tiles: collections.abc.Sequence, grid: tuple[typing.SupportsInt | typing.SupportsIndex, typing.SupportsInt | typing.SupportsIndex] = (6, 6), metres_per_texel: typing.SupportsFloat | typing.SupportsIndex = 0.002) -> Ground:
        """
        Ground from equal uint8 tiles laid row-major in a (rows, cols) grid (the paper: 6 x 6 of 256 x 256).
        """
    def __repr__(self) -> str:
        ...
    @property
    def metres_per_texel(self) -> float:
        ...
    @property
    def texture(self) -> numpy.typing.NDArray[numpy.uint8]:
        """
        A copy of the texture, uint8 (H, W) or (H, W, 3).
        """
    @property
    def tile_size(self) -> tuple[float, float]:
        """
        (north, east) extent of one texture tile, metres.
        """
class Renderer:
    """
    The camera's view of a Ground: mipmapped trilinear sampling of the mirrored texture, drawn on
    the CPU or by OpenGL (llvmpipe through EGL or OSMesa, or a GPU).
    
    Builds the mip pyramid once (the GL backends also make a context and upload the texture,
    about 0.1 s): create it once and reuse it. Several renderers may live in one process, of any
    backends; each can be used from any thread, one call at a time. Rendering (and construction)
    release the GIL. With multiprocessing and a GL backend, create renderers inside the worker
    processes: llvmpipe's threads do not survive a fork.
    
    backend: ``"auto"`` (a hardware EGL device where there is one, else ``"cpu"``), ``"cpu"``
    (no OpenGL: the ground sampled on the CPU, the same picture within a gray level or two),
    ``"egl"`` (llvmpipe: EGL's software device or surfaceless platform), ``"egl-gpu"`` (the
    first hardware EGL device), ``"osmesa"``; None (or ""): the ``SNAPHOVER_GL`` environment
    variable, else ``"auto"``. threads: the cpu backend's threads per frame (1 to 64; any count
    gives the same image). ValueError for another name or thread count; RuntimeError naming the
    library to install when the backend cannot start.
    """
    def __init__(self, camera: Camera, ground: Ground, backend: typing.Any = None, threads: typing.SupportsInt | typing.SupportsIndex = 1) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def mip_levels(self) -> list:
        """
        The texture's mip pyramid as this renderer's backend holds it: a list of uint8 (h, w, 4) RGBA levels (GL: read back from the driver).
        """
    def render(self, position: typing.Any, euler: typing.Any, out: typing.Any = None, rgb: bool = False) -> numpy.typing.NDArray[numpy.uint8]:
        """
        Render the view from body pose ``position`` (NED, m) and ``euler`` (roll, pitch, yaw, rad).
        
        Returns uint8 (H, W) intensity, gray = (R + G + B + 1) // 3 (the channel average rounded to
        nearest) of the 24-bit render, or (H, W, 3) RGB with ``rgb=True``. ``out`` is filled and
        returned if given (uint8, C-contiguous, of that shape). Row 0 is the top of the image
        (body forward). Pixels that see no ground (above the horizon) are 0.
        """
    @property
    def backend(self) -> str:
        """
        The backend in use: 'cpu', 'osmesa', 'egl' or 'egl-gpu'.
        """
    @property
    def camera(self) -> Camera:
        ...
    @property
    def gl_info(self) -> dict:
        """
        backend, vendor, renderer and version of this renderer's context.
        """
    @property
    def metres_per_texel(self) -> float:
        ...
    @property
    def shape(self) -> tuple[int, int]:
        ...
    @property
    def threads(self) -> int:
        """
        The cpu backend's threads per frame.
        """
class I2AMode:
    """
    Which registration an I2A runs: the paper's single step, or accurate mode's coarse-to-fine iterative registration.
    
    Members:
    
      paper
    
      accurate
    """
    __members__: typing.ClassVar[dict[str, I2AMode]]
    accurate: typing.ClassVar[I2AMode]
    paper: typing.ClassVar[I2AMode]
    @typing.overload
    def __eq__(self, other: I2AMode) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: I2AMode) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class I2AParams:
    """
    I2A settings (SPEC section 6). Defaults are the paper's snapshot settings.
    """
    @staticmethod
    def accurate() -> I2AParams:
        ...
    @staticmethod
    def fields() -> tuple:
        """
        The field names, in order.
        """
    @staticmethod
    def paper() -> I2AParams:
        ...
    def __init__(self) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def min_image_size(self) -> int:
        ...
    def validate(self) -> None:
        ...
    @property
    def fine_prefilter(self) -> int:
        """
        lighter boxcar (px) of translation()'s final iterations (0 = none)
        """
    @fine_prefilter.setter
    def fine_prefilter(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def finest_level(self) -> int:
        """
        level the iterations stop at
        """
    @finest_level.setter
    def finest_level(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def grid(self) -> int:
        """
        flow field sampled on a grid x grid of patches
        """
    @grid.setter
    def grid(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def iterate(self) -> bool:
        """
        deprecated: mode (True is I2AMode.accurate)
        """
    @iterate.setter
    def iterate(self, arg1: bool) -> None:
        ...
    @property
    def levels(self) -> int:
        """
        pyramid levels above the prefiltered image
        """
    @levels.setter
    def levels(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_iterations(self) -> int:
        """
        iterations per level
        """
    @max_iterations.setter
    def max_iterations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def min_eigen_ratio(self) -> float:
        """
        validity: smaller / larger eigenvalue of the gradient matrix
        """
    @min_eigen_ratio.setter
    def min_eigen_ratio(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def min_gradient(self) -> float:
        """
        validity: rms gradient of the smaller eigen-direction (intensity/px)
        """
    @min_gradient.setter
    def min_gradient(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def mode(self) -> I2AMode:
        """
        paper: single step; accurate: coarse-to-fine iterations
        """
    @mode.setter
    def mode(self, arg0: I2AMode) -> None:
        ...
    @property
    def patch(self) -> int:
        """
        box window width P of the per-pixel solve (px)
        """
    @patch.setter
    def patch(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def prefilter(self) -> int:
        """
        boxcar prefilter width N (px)
        """
    @prefilter.setter
    def prefilter(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def refine_shift(self) -> int:
        """
        reference shift of the accurate flow field's residual solve (px)
        """
    @refine_shift.setter
    def refine_shift(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def row_stride(self) -> int:
        """
        full-resolution iterations sum every row_stride-th row
        """
    @row_stride.setter
    def row_stride(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def search_radius(self) -> int:
        """
        integer search radius at the coarsest level (its px)
        """
    @search_radius.setter
    def search_radius(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def shift(self) -> int:
        """
        reference shift D (px)
        """
    @shift.setter
    def shift(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def tolerance(self) -> float:
        """
        stop a level below this update (px)
        """
    @tolerance.setter
    def tolerance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class PreparedImage:
    """
    An image prefiltered once by an I2A (reusable as reference).
    """
    def fine(self) -> typing.Any:
        """
        copy of the fine_prefilter boxcar image (accurate mode), None without one
        """
    def level(self, k: typing.SupportsInt | typing.SupportsIndex = 0) -> numpy.typing.NDArray[numpy.float32]:
        """
        copy of pyramid level k (0 = the boxcar-filtered image)
        """
    @property
    def fine_prefilter(self) -> int:
        ...
    @property
    def n_levels(self) -> int:
        ...
    @property
    def prefilter(self) -> int:
        ...
    @property
    def shape(self) -> tuple[int, int]:
        ...
class Translation:
    def __repr__(self) -> str:
        ...
    @property
    def dx(self) -> float:
        ...
    @property
    def dy(self) -> float:
        ...
    @property
    def iterations(self) -> int:
        ...
    @property
    def valid(self) -> bool:
        ...
class Similarity:
    """
    Global similarity: centre translation (px), scale change, rotation (rad).
    """
    def __init__(self, dx: typing.SupportsFloat | typing.SupportsIndex, dy: typing.SupportsFloat | typing.SupportsIndex, scale: typing.SupportsFloat | typing.SupportsIndex = 0.0, rotation: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def dx(self) -> float:
        ...
    @property
    def dy(self) -> float:
        ...
    @property
    def rotation(self) -> float:
        ...
    @property
    def scale(self) -> float:
        ...
    @property
    def valid(self) -> bool:
        ...
class FlowField:
    """
    Flow on a grid of patch centres: u (+columns), v (+rows) in px.
    """
    def count_valid(self) -> int:
        ...
    @property
    def centre_x(self) -> float:
        ...
    @property
    def centre_y(self) -> float:
        ...
    @property
    def u(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
    @property
    def v(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
    @property
    def valid(self) -> numpy.typing.NDArray[numpy.bool]:
        ...
    @property
    def x(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
    @property
    def y(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
class I2ACore:
    def __init__(self, params: I2AParams = ...) -> None:
        ...
    def flow_field(self, ref: PreparedImage, cur: PreparedImage, dense: bool = False, guess: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"] = ..., level: typing.SupportsInt | typing.SupportsIndex = 0) -> FlowField:
        ...
    def prepare(self, image: numpy.ndarray) -> PreparedImage:
        ...
    @typing.overload
    def similarity(self, ref: PreparedImage, cur: PreparedImage, guess: Similarity) -> Similarity:
        ...
    @typing.overload
    def similarity(self, ref: PreparedImage, cur: PreparedImage, guess: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"] = ...) -> Similarity:
        ...
    def translation(self, ref: PreparedImage, cur: PreparedImage, guess: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"] = ...) -> Translation:
        ...
    def translation_from(self, ref: PreparedImage, cur: PreparedImage, guess: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"], start_level: typing.SupportsInt | typing.SupportsIndex) -> Translation:
        """
        tracking: registered from guess at pyramid level start_level, without the coarse search
        """
    @property
    def params(self) -> I2AParams:
        ...
class LockParams:
    """
    Lock check of a snapshot registration (NCC of the registered overlap).
    """
    enabled: bool
    def __init__(self) -> None:
        ...
    def validate(self) -> None:
        ...
    @property
    def level(self) -> int:
        """
        pyramid level of the check
        """
    @level.setter
    def level(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def min_correlation(self) -> float:
        """
        NCC of the registered overlap at `level` below which a match is suspect
        """
    @min_correlation.setter
    def min_correlation(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def min_overlap(self) -> float:
        """
        fraction of the level's image
        """
    @min_overlap.setter
    def min_overlap(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def wide_search_radius(self) -> int:
        """
        coarse search radius (coarsest-level px) of the wide re-acquisition
        """
    @wide_search_radius.setter
    def wide_search_radius(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class LockState:
    """
    Members:
    
      tracking
    
      reacquired
    
      lost
    """
    __members__: typing.ClassVar[dict[str, LockState]]
    lost: typing.ClassVar[LockState]
    reacquired: typing.ClassVar[LockState]
    tracking: typing.ClassVar[LockState]
    @typing.overload
    def __eq__(self, other: LockState) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: LockState) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class SnapshotMatch:
    def __repr__(self) -> str:
        ...
    @property
    def correlation(self) -> float:
        ...
    @property
    def fit(self) -> Similarity:
        ...
    @property
    def state(self) -> LockState:
        ...
    @property
    def valid(self) -> bool:
        ...
class SnapshotTracker:
    def __init__(self, params: I2AParams, lock: LockParams, similarity: bool) -> None:
        ...
    def capture(self, image: PreparedImage) -> None:
        ...
    def match(self, image: PreparedImage, scale_hint: typing.SupportsFloat | typing.SupportsIndex = 0.0, rotation_hint: typing.SupportsFloat | typing.SupportsIndex = 0.0, motion: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"] = ...) -> SnapshotMatch:
        """
        motion: content displacement (px) since the frame of the last match (e.g. the frame-to-frame flow), moves the warm start; NaN = unknown
        """
    @property
    def captured(self) -> bool:
        ...
    @property
    def last(self) -> SnapshotMatch:
        """
        a copy of the last match
        """
    @property
    def lock(self) -> LockParams:
        ...
    @property
    def running(self) -> bool:
        """
        match() is in progress on another thread
        """
class PidGains:
    """
    Gains and limits of one PID: u = clamp(kp e + ki I + kd D, +-output_limit), D the measured error rate low-passed with tau_d, |ki I| <= integral_limit.
    """
    __hash__: typing.ClassVar[None] = None
    @staticmethod
    def fields() -> tuple:
        """
        The field names, in order.
        """
    def __eq__(self, arg0: typing.Any) -> typing.Any:
        ...
    def __getstate__(self) -> dict:
        ...
    def __init__(self, kp: typing.SupportsFloat | typing.SupportsIndex = 0.0, ki: typing.SupportsFloat | typing.SupportsIndex = 0.0, kd: typing.SupportsFloat | typing.SupportsIndex = 0.0, tau_d: typing.SupportsFloat | typing.SupportsIndex = 0.0, integral_limit: typing.SupportsFloat | typing.SupportsIndex = ..., output_limit: typing.SupportsFloat | typing.SupportsIndex = ...) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: dict) -> None:
        ...
    def to_dict(self) -> dict:
        """
        The gains as plain JSON-ready data (an infinite limit as None).
        """
    def validate(self) -> None:
        ...
    @property
    def integral_limit(self) -> float:
        """
        bound on |ki * integral| (output units; inf: none)
        """
    @integral_limit.setter
    def integral_limit(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def kd(self) -> float:
        """
        derivative gain, s
        """
    @kd.setter
    def kd(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def ki(self) -> float:
        """
        integral gain, 1/s
        """
    @ki.setter
    def ki(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def kp(self) -> float:
        """
        proportional gain
        """
    @kp.setter
    def kp(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def output_limit(self) -> float:
        """
        symmetric output limit (output units; inf: none)
        """
    @output_limit.setter
    def output_limit(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tau_d(self) -> float:
        """
        derivative low-pass time constant, s (0: none)
        """
    @tau_d.setter
    def tau_d(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class Pid:
    """
    Discrete PID with filtered derivative, conditional-integration and clamping anti-windup, and output limits (see cpp/control/pid.hpp for the law).
    """
    gains: PidGains
    def __init__(self, gains: PidGains = ...) -> None:
        ...
    def reset(self) -> None:
        ...
    @typing.overload
    def update(self, error: typing.SupportsFloat | typing.SupportsIndex, dt: typing.SupportsFloat | typing.SupportsIndex) -> float:
        """
        One step; the derivative is taken from successive errors (zero on the first call).
        """
    @typing.overload
    def update(self, error: typing.SupportsFloat | typing.SupportsIndex, error_rate: typing.SupportsFloat | typing.SupportsIndex, dt: typing.SupportsFloat | typing.SupportsIndex) -> float:
        """
        One step with a measured error rate (e.g. -gyro rate) as the derivative input.
        """
    @property
    def filtered_rate(self) -> float:
        ...
    @property
    def integral(self) -> float:
        ...
    @property
    def last_output(self) -> float:
        ...
    @property
    def saturated(self) -> bool:
        ...
class ControllerTrim:
    """
    Hover operating point the controller outputs are offsets about.
    """
    @staticmethod
    def fields() -> tuple:
        """
        The field names, in order.
        """
    @staticmethod
    def from_trim(trim: Trim, linearization: typing.Any = None, params: HelicopterParams | None = None) -> ControllerTrim:
        """
        The controller's operating point from a model trim (Helicopter.trim_hover()) and the yaw feedforward that fits the model's drivetrain: the closed loop's own mapping (ControllerTrim::from_model): the trim's attitude, cyclic, rotor-speed and tail-thrust commands; tail_per_rotor_speed, the steady tail thrust per rad/s of rotor-speed command, from the linearisation; the lead-lag (1 + tail_rotor_tau s)/(1 + rotor_speed_tau s); and for the dc_motor drivetrain the spin-up reaction tail_feedforward_inertia = rotor_inertia / tail_arm.
        
        params: the model's HelicopterParams (None: the default vehicle); linearization: anything with the 16-state A and B, e.g. Helicopter(params).linearize(trim) (None: computed).
        """
    def __init__(self) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def validate(self) -> None:
        ...
    @property
    def d_lat(self) -> float:
        """
        rad
        """
    @d_lat.setter
    def d_lat(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def d_lon(self) -> float:
        """
        rad
        """
    @d_lon.setter
    def d_lon(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def measured_rotor_speed(self) -> float:
        """
        the rotor speed at the trim, rad/s (0: the command); the gust observer's zero point
        """
    @measured_rotor_speed.setter
    def measured_rotor_speed(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def pitch(self) -> float:
        """
        rad
        """
    @pitch.setter
    def pitch(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def roll(self) -> float:
        """
        rad
        """
    @roll.setter
    def roll(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rotor_speed(self) -> float:
        """
        rad/s
        """
    @rotor_speed.setter
    def rotor_speed(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tail_feedforward_inertia(self) -> float:
        """
        tail thrust per rad/s^2 of modelled rotor acceleration, N s^2/rad: the drivetrain's spin-up reaction I_r / l_tr (dc_motor), 0 for the ideal drivetrain
        """
    @tail_feedforward_inertia.setter
    def tail_feedforward_inertia(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tail_feedforward_lead(self) -> float:
        """
        lead of that feedforward's lead-lag, s (the tail-motor lag)
        """
    @tail_feedforward_lead.setter
    def tail_feedforward_lead(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tail_feedforward_tau(self) -> float:
        """
        lag of that feedforward's lead-lag (1 + lead s)/(1 + tau s), s (the rotor-speed lag)
        """
    @tail_feedforward_tau.setter
    def tail_feedforward_tau(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tail_per_rotor_speed(self) -> float:
        """
        yaw-torque feedforward, N of tail thrust per rad/s of rotor-speed command
        """
    @tail_per_rotor_speed.setter
    def tail_per_rotor_speed(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tail_thrust(self) -> float:
        """
        N
        """
    @tail_thrust.setter
    def tail_thrust(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class GustFeedforward:
    """
    Rotor-load gust feedforward (beyond the paper): the accelerometer's thrust and the rotor speed give the main rotor's gust torque and thrust (cpp/control/rotor_load.hpp), cancelled by tail thrust and rotor speed, each through (1 + lead s)/(1 + lag s).
    """
    @staticmethod
    def fields() -> tuple:
        """
        The field names, in order.
        """
    def __init__(self) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def validate(self) -> None:
        ...
    @property
    def height(self) -> bool:
        """
        rotor speed -= gust thrust / (dT/dOmega)
        """
    @height.setter
    def height(self, arg0: bool) -> None:
        ...
    @property
    def height_lag(self) -> float:
        """
        lag of the rotor-speed correction, s (> 0)
        """
    @height_lag.setter
    def height_lag(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def height_lead(self) -> float:
        """
        lead of the rotor-speed correction, s
        """
    @height_lead.setter
    def height_lead(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def yaw(self) -> bool:
        """
        tail thrust += gust torque / tail arm
        """
    @yaw.setter
    def yaw(self, arg0: bool) -> None:
        ...
    @property
    def yaw_lag(self) -> float:
        """
        lag of the tail correction, s (> 0)
        """
    @yaw_lag.setter
    def yaw_lag(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def yaw_lead(self) -> float:
        """
        lead of the tail correction, s
        """
    @yaw_lead.setter
    def yaw_lead(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class RotorLoadModel:
    """
    Hover rotor relations of one helicopter (uniform inflow, mu = 0): C_T from the accelerometer and rotor speed, C_Q(C_T), C_T at an axial inflow ratio.
    """
    def __init__(self, params: HelicopterParams = ...) -> None:
        ...
    def axial_thrust_coefficient(self, mu_z: typing.SupportsFloat | typing.SupportsIndex) -> float:
        ...
    def thrust(self, thrust_coefficient: typing.SupportsFloat | typing.SupportsIndex, rotor_speed: typing.SupportsFloat | typing.SupportsIndex) -> float:
        ...
    def thrust_coefficient(self, specific_force_z: typing.SupportsFloat | typing.SupportsIndex, rotor_speed: typing.SupportsFloat | typing.SupportsIndex) -> float:
        ...
    def torque(self, torque_coefficient: typing.SupportsFloat | typing.SupportsIndex, rotor_speed: typing.SupportsFloat | typing.SupportsIndex) -> float:
        ...
    def torque_coefficient(self, thrust_coefficient: typing.SupportsFloat | typing.SupportsIndex) -> float:
        ...
class ControllerConfig:
    """
    All gains and limits of the cascaded controller, with their plain-data (to_dict), JSON and file forms.
    """
    __hash__: typing.ClassVar[None] = None
    gust: GustFeedforward
    trim: ControllerTrim
    @staticmethod
    def default() -> ControllerConfig:
        """
        The shipped (ITAE-tuned) gains, snaphover/data/controller_gains.json.
        """
    @staticmethod
    def from_dict(data: typing.Any) -> ControllerConfig:
        """
        A configuration from to_dict() data. Missing PIDs or fields keep the built-in defaults; unknown keys, NaN or negative gains and limits raise ValueError naming the field.
        """
    @staticmethod
    def from_json(text: str) -> ControllerConfig:
        """
        Parses to_json() text.
        """
    @staticmethod
    def load(path: typing.Any) -> ControllerConfig:
        """
        Reads a configuration written by save().
        """
    @staticmethod
    def pid_names() -> tuple:
        """
        The six PIDs' names, in order.
        """
    def __copy__(self) -> ControllerConfig:
        ...
    def __deepcopy__(self, memo: dict) -> ControllerConfig:
        ...
    def __eq__(self, arg0: typing.Any) -> typing.Any:
        ...
    def __getstate__(self) -> dict:
        ...
    def __init__(self) -> None:
        """
        The C++ built-in defaults (equal to the shipped tuned gains).
        """
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: dict) -> None:
        ...
    def copy(self) -> ControllerConfig:
        """
        A copy.
        """
    def save(self, path: typing.Any) -> None:
        """
        Writes to_json() to path (str or os.PathLike).
        """
    def to_dict(self) -> dict:
        """
        The configuration as plain JSON-ready data (infinite limits as None).
        """
    def to_json(self, indent: typing.SupportsInt | typing.SupportsIndex = 2) -> str:
        """
        The configuration as JSON text (strict JSON: infinite limits are null).
        """
    def validate(self) -> None:
        ...
    @typing.overload
    def with_trim(self, trim: ControllerTrim) -> ControllerConfig:
        """
        A copy whose outputs are offsets about trim.
        """
    @typing.overload
    def with_trim(self, trim: Trim, linearization: typing.Any = None, params: HelicopterParams | None = None) -> ControllerConfig:
        """
        A copy whose outputs are offsets about the model trim (ControllerTrim.from_trim(trim, linearization, params)).
        """
    @property
    def height(self) -> PidGains:
        """
        height error (m) -> rotor-speed offset (rad/s)
        """
    @height.setter
    def height(self, arg0: PidGains) -> None:
        ...
    @property
    def pitch(self) -> PidGains:
        """
        pitch error (rad) -> d_lon (rad)
        """
    @pitch.setter
    def pitch(self, arg0: PidGains) -> None:
        ...
    @property
    def roll(self) -> PidGains:
        """
        roll error (rad) -> d_lat (rad)
        """
    @roll.setter
    def roll(self, arg0: PidGains) -> None:
        ...
    @property
    def rotor_command_lag(self) -> float:
        """
        first-order lag on the rotor-speed command, s (0: none); the yaw feedforward's lead is reduced by it (cpp/control/cascaded.hpp)
        """
    @rotor_command_lag.setter
    def rotor_command_lag(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def x(self) -> PidGains:
        """
        forward error (m) -> -pitch command (rad)
        """
    @x.setter
    def x(self, arg0: PidGains) -> None:
        ...
    @property
    def y(self) -> PidGains:
        """
        right error (m) -> roll command (rad)
        """
    @y.setter
    def y(self, arg0: PidGains) -> None:
        ...
    @property
    def yaw(self) -> PidGains:
        """
        heading error (rad) -> -tail-thrust offset (N)
        """
    @yaw.setter
    def yaw(self, arg0: PidGains) -> None:
        ...
class AttitudeCommand:
    def __init__(self, roll: typing.SupportsFloat | typing.SupportsIndex = 0.0, pitch: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def pitch(self) -> float:
        ...
    @pitch.setter
    def pitch(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def roll(self) -> float:
        ...
    @roll.setter
    def roll(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class CascadedController:
    """
    Cascaded PID hover controller: outer position/velocity loop at the camera rate, inner attitude, height and yaw loops at the dynamics rate.
    """
    attitude_command: AttitudeCommand
    position_feedback: bool
    def __init__(self, config: ControllerConfig = ..., rotor: RotorLoadModel = ...) -> None:
        ...
    def observe_rotor_load(self, specific_force_z: typing.SupportsFloat | typing.SupportsIndex, rotor_speed: typing.SupportsFloat | typing.SupportsIndex, climb_rate: typing.SupportsFloat | typing.SupportsIndex, dt: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        Accelerometer body-z specific force (m/s^2), rotor speed (rad/s), climb rate (m/s up) for the gust feedforward; call before update_inner.
        """
    def reset(self) -> None:
        ...
    def update_inner(self, euler: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], rates: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], height_error: typing.SupportsFloat | typing.SupportsIndex, climb_rate: typing.SupportsFloat | typing.SupportsIndex, yaw_error: typing.SupportsFloat | typing.SupportsIndex, dt: typing.SupportsFloat | typing.SupportsIndex) -> Controls:
        """
        IMU attitude (roll, pitch, yaw) and rates (p, q, r), height error (m, up), climb rate (m/s), heading error (rad) -> Controls.
        """
    def update_outer(self, position_error_ne: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"], velocity_ne: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"], yaw: typing.SupportsFloat | typing.SupportsIndex, dt: typing.SupportsFloat | typing.SupportsIndex) -> AttitudeCommand:
        """
        Position error (reference - estimate, north/east m) and velocity estimate (north/east m/s) -> AttitudeCommand (rad), held for update_inner.
        """
    @property
    def config(self) -> ControllerConfig:
        ...
    @property
    def height_pid(self) -> Pid:
        ...
    @property
    def pitch_pid(self) -> Pid:
        ...
    @property
    def roll_pid(self) -> Pid:
        ...
    @property
    def x_pid(self) -> Pid:
        ...
    @property
    def y_pid(self) -> Pid:
        ...
    @property
    def yaw_pid(self) -> Pid:
        ...
class HeightFilterParams:
    """
    Settings of the 3D snapshot height filter (SPEC eq 11-15).
    """
    @typing.overload
    def __init__(self) -> None:
        ...
    @typing.overload
    def __init__(self, alpha: typing.SupportsFloat | typing.SupportsIndex = 0.1, beta: typing.SupportsFloat | typing.SupportsIndex = 0.1, loom_scale_by_estimate: bool = False) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def validate(self) -> None:
        ...
    @property
    def alpha(self) -> float:
        """
        eq 14 weight of the loom climb rate
        """
    @alpha.setter
    def alpha(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def beta(self) -> float:
        """
        eq 15 weight of the snapshot range
        """
    @beta.setter
    def beta(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def loom_scale_by_estimate(self) -> bool:
        """
        scale the loom by the current height estimate instead of Z0
        """
    @loom_scale_by_estimate.setter
    def loom_scale_by_estimate(self, arg0: bool) -> None:
        ...
class VelocityFilterParams:
    """
    IMU-aided optic-flow velocity for the outer loop (beyond the paper): the accelerometer's horizontal acceleration integrated at the IMU rate, pulled towards the flow velocity by `gain` each frame (0: off, the raw flow).
    """
    def __init__(self, gain: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def validate(self) -> None:
        ...
    @property
    def gain(self) -> float:
        """
        per-frame weight of the flow velocity, [0, 1]; 0: off
        """
    @gain.setter
    def gain(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class FlowVelocityFilter:
    """
    Horizontal velocity (NED north, east; m/s) from the accelerometer and the optic-flow velocity (control/estimators.hpp).
    """
    def __init__(self, params: VelocityFilterParams = ...) -> None:
        ...
    def correct(self, flow_velocity_ne: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"]) -> None:
        """
        One frame with the flow velocity, the mean velocity since the last frame (m/s).
        """
    def predict(self, acceleration_ne: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"], dt: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        One IMU step with the horizontal NED acceleration (m/s^2).
        """
    def reset(self) -> None:
        ...
    @property
    def initialised(self) -> bool:
        ...
    @property
    def velocity(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        ...
class SnapshotHeightFilter:
    """
    Height Z (m, up) and climb rate w (m/s, up) from the vertical accelerometer, frame-to-frame loom and the snapshot scale change (SPEC eq 11-15).
    """
    @staticmethod
    def range_from_scale_change(z0: typing.SupportsFloat | typing.SupportsIndex, scale_change: typing.SupportsFloat | typing.SupportsIndex) -> float:
        """
        Eq 13: z0 / (1 + s) for an image scaled by (1 + s) against the snapshot.
        """
    def __init__(self, params: HeightFilterParams = ..., gravity: typing.SupportsFloat | typing.SupportsIndex = 9.81) -> None:
        """
        gravity: the vehicle's, m/s^2
        """
    def correct_climb_rate(self, loom_per_second: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        Eq 14 with the frame-to-frame loom (1/s, > 0 climbing).
        """
    def correct_height(self, range: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        Eq 15 with a range measurement (m).
        """
    def predict(self, specific_force_down: typing.SupportsFloat | typing.SupportsIndex, dt: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        Eq 11-12: one IMU step with the NED-down specific force (m/s^2, -g at rest).
        """
    def reset(self, z0: typing.SupportsFloat | typing.SupportsIndex, climb_rate: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        """
        Start at the snapshot with the scale height z0 (m).
        """
    @property
    def climb_rate(self) -> float:
        ...
    @property
    def gravity(self) -> float:
        """
        the vehicle's gravity, m/s^2
        """
    @property
    def height(self) -> float:
        ...
    @property
    def initialised(self) -> bool:
        ...
    @property
    def params(self) -> HeightFilterParams:
        ...
    @property
    def z0(self) -> float:
        ...
class LoomHeightIntegrator:
    """
    Bootstrapped take-off: height integrated from frame-to-frame loom.
    """
    def __init__(self, initial_height: typing.SupportsFloat | typing.SupportsIndex = 1.0) -> None:
        ...
    def reset(self, initial_height: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    def update(self, loom_per_frame: typing.SupportsFloat | typing.SupportsIndex) -> float:
        """
        One frame: h <- h / (1 - L_frame); returns the new height (m).
        """
    @property
    def frames(self) -> int:
        ...
    @property
    def height(self) -> float:
        ...
class VisionMeasurement:
    """
    What the vision front end measured in one frame.
    """
    flow_valid: bool
    frame_dropped: bool
    snapshot_lock: LockState
    snapshot_valid: bool
    def __init__(self) -> None:
        ...
    @property
    def flow_px(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        ...
    @flow_px.setter
    def flow_px(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"]) -> None:
        ...
    @property
    def loom_frame(self) -> float:
        ...
    @loom_frame.setter
    def loom_frame(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def scale_change(self) -> float:
        ...
    @scale_change.setter
    def scale_change(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def snapshot_correlation(self) -> float:
        ...
    @snapshot_correlation.setter
    def snapshot_correlation(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def snapshot_px(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        ...
    @snapshot_px.setter
    def snapshot_px(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"]) -> None:
        ...
class Estimate:
    """
    What the estimators make of a measurement (NED, m and m/s).
    """
    @property
    def flow_velocity(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        ...
    @property
    def snapshot_position(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        ...
class ExternalEstimate:
    """
    The user's estimate the External sources use.
    """
    @property
    def climb_rate(self) -> float:
        """
        m/s up
        """
    @property
    def height(self) -> float:
        """
        m
        """
    @property
    def position_ne(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        """
        NED m
        """
    @property
    def velocity_ne(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        """
        NED m/s
        """
class FrameObservation:
    """
    What one camera frame produced (ClosedLoop.step_frame): the image, the frame's IMU samples, the built-in vision's measurement and estimate, and the truth apart.
    """
    def __repr__(self) -> str:
        ...
    @property
    def estimate(self) -> dict:
        """
        the built-in estimators at t_k: snapshot_position (NED m), flow_velocity and velocity (NED m/s, the latter what the outer loop damps with), height (m) and climb_rate (m/s up; NaN with a truth height)
        """
    @property
    def frame(self) -> int:
        ...
    @property
    def image(self) -> numpy.typing.NDArray[numpy.uint8]:
        """
        (H, W) uint8: the frame the vision saw ((0, 0) without a camera)
        """
    @property
    def imu(self) -> dict:
        """
        the frame's dynamics-rate IMU samples, [t_k, t_{k+1}): accel (body m/s^2), gyro (body rad/s), attitude (roll, pitch, yaw rad), each (steps_per_frame, 3), noise and bias as configured
        """
    @property
    def status(self) -> str:
        """
        the run's status after the frame
        """
    @property
    def t(self) -> float:
        """
        s: the frame's time t_k
        """
    @property
    def truth(self) -> dict:
        """
        the true state at t_k: position (NED m), velocity (NED m/s), euler (rad), rates (body rad/s)
        """
    @property
    def vision(self) -> VisionMeasurement:
        """
        the built-in front end's VisionMeasurement
        """
class HorizontalSource:
    """
    Source of the outer loop's position and velocity.
    
    Members:
    
      truth
    
      vision
    
      external
    """
    __members__: typing.ClassVar[dict[str, HorizontalSource]]
    external: typing.ClassVar[HorizontalSource]
    truth: typing.ClassVar[HorizontalSource]
    vision: typing.ClassVar[HorizontalSource]
    @typing.overload
    def __eq__(self, other: HorizontalSource) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: HorizontalSource) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class HeightSource:
    """
    Source of the height loop's height and climb rate.
    
    Members:
    
      truth
    
      snapshot
    
      bootstrap
    
      external
    """
    __members__: typing.ClassVar[dict[str, HeightSource]]
    bootstrap: typing.ClassVar[HeightSource]
    external: typing.ClassVar[HeightSource]
    snapshot: typing.ClassVar[HeightSource]
    truth: typing.ClassVar[HeightSource]
    @typing.overload
    def __eq__(self, other: HeightSource) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: HeightSource) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class ScaleMode:
    """
    Height converting image angles to metres.
    
    Members:
    
      fixed
    
      estimate
    """
    __members__: typing.ClassVar[dict[str, ScaleMode]]
    estimate: typing.ClassVar[ScaleMode]
    fixed: typing.ClassVar[ScaleMode]
    @typing.overload
    def __eq__(self, other: ScaleMode) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: ScaleMode) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class SnapshotLostAction:
    """
    What follows a lost snapshot.
    
    Members:
    
      hold_velocity
    
      resnapshot
    """
    __members__: typing.ClassVar[dict[str, SnapshotLostAction]]
    hold_velocity: typing.ClassVar[SnapshotLostAction]
    resnapshot: typing.ClassVar[SnapshotLostAction]
    @typing.overload
    def __eq__(self, other: SnapshotLostAction) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: SnapshotLostAction) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class VisionLostAction:
    """
    What follows a vision loss (max_vision_gap).
    
    Members:
    
      stop
    
      continue
    """
    __members__: typing.ClassVar[dict[str, VisionLostAction]]
    # continue: typing.ClassVar[VisionLostAction]  (a keyword: __members__["continue"])
    stop: typing.ClassVar[VisionLostAction]
    @typing.overload
    def __eq__(self, other: VisionLostAction) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: VisionLostAction) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class SnapshotTrigger:
    """
    When the snapshot is taken.
    
    Members:
    
      never
    
      time
    
      speed_below
    
      takeoff_complete
    """
    __members__: typing.ClassVar[dict[str, SnapshotTrigger]]
    never: typing.ClassVar[SnapshotTrigger]
    speed_below: typing.ClassVar[SnapshotTrigger]
    takeoff_complete: typing.ClassVar[SnapshotTrigger]
    time: typing.ClassVar[SnapshotTrigger]
    @typing.overload
    def __eq__(self, other: SnapshotTrigger) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: SnapshotTrigger) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class EventKind:
    """
    What an Event does.
    
    Members:
    
      take_snapshot
    
      position_feedback
    
      velocity_feedback
    
      horizontal_source
    
      height_target : a new target height (m); the reference moves to it
    
      height_reference : deprecated: height_target
    
      yaw_reference
    
      camera_dropout
    """
    __members__: typing.ClassVar[dict[str, EventKind]]
    camera_dropout: typing.ClassVar[EventKind]
    height_reference: typing.ClassVar[EventKind]
    height_target: typing.ClassVar[EventKind]
    horizontal_source: typing.ClassVar[EventKind]
    position_feedback: typing.ClassVar[EventKind]
    take_snapshot: typing.ClassVar[EventKind]
    velocity_feedback: typing.ClassVar[EventKind]
    yaw_reference: typing.ClassVar[EventKind]
    @typing.overload
    def __eq__(self, other: EventKind) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: EventKind) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class Event:
    """
    A scheduled change, applied at the first frame with t >= time.
    """
    kind: EventKind
    def __init__(self, time: typing.SupportsFloat | typing.SupportsIndex, kind: EventKind, value: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def time(self) -> float:
        ...
    @time.setter
    def time(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def value(self) -> float:
        ...
    @value.setter
    def value(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class ImuParams:
    """
    Inertial sensors: truth + bias + white noise (std per sample).
    """
    def __init__(self) -> None:
        ...
    def validate(self) -> None:
        ...
    @property
    def accel_bias(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        m/s^2 (3,)
        """
    @accel_bias.setter
    def accel_bias(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def accel_noise(self) -> float:
        """
        m/s^2
        """
    @accel_noise.setter
    def accel_noise(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def attitude_bias(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        rad (3,)
        """
    @attitude_bias.setter
    def attitude_bias(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def attitude_noise(self) -> float:
        """
        rad
        """
    @attitude_noise.setter
    def attitude_noise(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def gyro_bias(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        rad/s (3,)
        """
    @gyro_bias.setter
    def gyro_bias(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def gyro_noise(self) -> float:
        """
        rad/s
        """
    @gyro_noise.setter
    def gyro_noise(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def seed(self) -> int:
        ...
    @seed.setter
    def seed(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class RenderSettings:
    """
    How the camera's images are rendered.
    """
    def __init__(self) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def backend(self) -> str:
        """
        'auto', 'cpu', 'osmesa', 'egl' or 'egl-gpu'; '' (default): $SNAPHOVER_GL, else auto (a hardware EGL device where there is one, else cpu)
        """
    @backend.setter
    def backend(self, arg0: str) -> None:
        ...
    @property
    def threads(self) -> int:
        """
        the cpu backend's threads per frame, 1 to 64 (default 1; any count gives the same image)
        """
    @threads.setter
    def threads(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class ClosedLoopConfig:
    """
    Everything one closed-loop run needs (see cpp/sim/closed_loop.hpp).
    """
    camera_enabled: bool
    controller: ControllerConfig
    controller_trim_from_model: bool
    derotate: bool
    height_filter: HeightFilterParams
    height_source: HeightSource
    helicopter: HelicopterParams
    horizontal_source: HorizontalSource
    imu: ImuParams
    overlap_render: bool
    position_feedback_after_snapshot: bool
    record_dynamics: bool
    scale_mode: ScaleMode
    snapshot_trigger: SnapshotTrigger
    velocity_filter: VelocityFilterParams
    vibration: VibrationParams
    vibration_enabled: bool
    wind: DrydenParams
    wind_enabled: bool
    def __copy__(self) -> ClosedLoopConfig:
        ...
    def __deepcopy__(self, memo: dict) -> ClosedLoopConfig:
        ...
    def __init__(self) -> None:
        ...
    def resolved_flow_field_level(self) -> int:
        """
        flow_field_level with auto (-1) resolved for this camera and flow I2A
        """
    def validate(self) -> None:
        ...
    @property
    def assumed_height(self) -> float:
        """
        m
        """
    @assumed_height.setter
    def assumed_height(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def camera_fov(self) -> float:
        """
        horizontal field of view, rad
        """
    @camera_fov.setter
    def camera_fov(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def camera_height(self) -> int:
        """
        px
        """
    @camera_height.setter
    def camera_height(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def camera_width(self) -> int:
        """
        px
        """
    @camera_width.setter
    def camera_width(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def climb_rate(self) -> float:
        """
        m/s
        """
    @climb_rate.setter
    def climb_rate(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def dt(self) -> float:
        """
        dynamics step, s
        """
    @dt.setter
    def dt(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def duration(self) -> float:
        """
        s
        """
    @duration.setter
    def duration(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def events(self) -> list[Event]:
        ...
    @events.setter
    def events(self, arg0: collections.abc.Sequence[Event]) -> None:
        ...
    @property
    def flow(self) -> I2AParams:
        """
        I2A settings of the frame-to-frame flow
        """
    @flow.setter
    def flow(self, arg0: I2AParams) -> None:
        ...
    @property
    def flow_field_level(self) -> int:
        """
        vision heights: pyramid level of the frame-to-frame flow field (0 = full resolution, -1 = auto)
        """
    @flow_field_level.setter
    def flow_field_level(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def flow_similarity(self) -> bool:
        """
        vision heights: loom from one I2A similarity fit per frame pair instead of a flow field
        """
    @flow_similarity.setter
    def flow_similarity(self, arg0: bool) -> None:
        ...
    @property
    def frame_rate(self) -> float:
        """
        camera frames per second
        """
    @frame_rate.setter
    def frame_rate(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def height_target(self) -> float:
        """
        m
        """
    @height_target.setter
    def height_target(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def initial_height(self) -> float:
        """
        m
        """
    @initial_height.setter
    def initial_height(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def initial_position_ne(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        """
        m (2,)
        """
    @initial_position_ne.setter
    def initial_position_ne(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"]) -> None:
        ...
    @property
    def initial_velocity_ned(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        m/s (3,)
        """
    @initial_velocity_ned.setter
    def initial_velocity_ned(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def initial_yaw(self) -> float:
        """
        rad
        """
    @initial_yaw.setter
    def initial_yaw(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_attitude(self) -> float:
        """
        rad
        """
    @max_attitude.setter
    def max_attitude(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_distance(self) -> float:
        """
        m
        """
    @max_distance.setter
    def max_distance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_vision_gap(self) -> float:
        """
        s (> 0): a vision-fed loop with no valid flow or snapshot this long has lost vision
        """
    @max_vision_gap.setter
    def max_vision_gap(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def metres_per_texel(self) -> float:
        """
        m
        """
    @metres_per_texel.setter
    def metres_per_texel(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def min_height(self) -> float:
        """
        m
        """
    @min_height.setter
    def min_height(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def record_frames(self) -> int:
        """
        keep the camera image of every n-th frame in the telemetry (image_t, image_frame, image_pixels); 0: none
        """
    @record_frames.setter
    def record_frames(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def record_states(self) -> bool:
        """
        record the full helicopter state (Helicopter.record rows) at every step
        """
    @record_states.setter
    def record_states(self, arg0: bool) -> None:
        ...
    @property
    def render(self) -> RenderSettings:
        """
        how the images are rendered (RenderSettings: backend, threads)
        """
    @render.setter
    def render(self, arg0: RenderSettings) -> None:
        ...
    @property
    def resnapshot_px(self) -> float:
        """
        re-take the snapshot beyond this displacement (px; 0: never)
        """
    @resnapshot_px.setter
    def resnapshot_px(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def resnapshot_scale(self) -> float:
        """
        re-take the snapshot beyond this image scale change |s| (0: never; < 1)
        """
    @resnapshot_scale.setter
    def resnapshot_scale(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def snapshot(self) -> I2AParams:
        """
        I2A settings of the snapshot
        """
    @snapshot.setter
    def snapshot(self, arg0: I2AParams) -> None:
        ...
    @property
    def snapshot_delay(self) -> float:
        """
        s
        """
    @snapshot_delay.setter
    def snapshot_delay(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def snapshot_lock(self) -> LockParams:
        """
        lock check of the snapshot registration (LockParams)
        """
    @snapshot_lock.setter
    def snapshot_lock(self, arg0: LockParams) -> None:
        ...
    @property
    def snapshot_lost_action(self) -> SnapshotLostAction:
        """
        what follows a lost snapshot: hold_velocity (re-acquire) or resnapshot
        """
    @snapshot_lost_action.setter
    def snapshot_lost_action(self, arg0: SnapshotLostAction) -> None:
        ...
    @property
    def snapshot_threshold(self) -> float:
        """
        m/s
        """
    @snapshot_threshold.setter
    def snapshot_threshold(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def snapshot_time(self) -> float:
        """
        s
        """
    @snapshot_time.setter
    def snapshot_time(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def steps_per_frame(self) -> int:
        ...
    @property
    def texture(self) -> numpy.typing.NDArray[numpy.uint8]:
        """
        ground texture, uint8 (rows, cols) or (rows, cols, 3)
        """
    @texture.setter
    def texture(self, arg1: typing.Any) -> None:
        ...
    @property
    def total_frames(self) -> int:
        ...
    @property
    def use_similarity(self) -> bool:
        """
        register the snapshot as a tracked I2A similarity (centre shift, scale, rotation)
        """
    @use_similarity.setter
    def use_similarity(self, arg0: bool) -> None:
        ...
    @property
    def velocity_feedback_time(self) -> float:
        """
        s
        """
    @velocity_feedback_time.setter
    def velocity_feedback_time(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def vision_lost_action(self) -> VisionLostAction:
        """
        stop (the run ends) or continue (flies on; the final status reports the loss)
        """
    @vision_lost_action.setter
    def vision_lost_action(self, arg0: VisionLostAction) -> None:
        ...
    @property
    def wind_series(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]"]:
        """
        wind added to the mean and the gusts, NED m/s: (0, 3) none, (1, 3) constant, or one row per dynamics step; set from (3,) or (n, 3), or None
        """
    @wind_series.setter
    def wind_series(self, arg1: typing.Any) -> None:
        ...
class ClosedLoop:
    """
    The multi-rate vision-in-the-loop simulation.
    """
    def __init__(self, config: ClosedLoopConfig) -> None:
        ...
    def clear_attitude_command(self) -> None:
        """
        back to the built-in outer loop
        """
    def clear_controls(self) -> None:
        """
        back to the built-in controller
        """
    def run(self, n_frames: typing.SupportsInt | typing.SupportsIndex = -1) -> int:
        """
        Advance up to n_frames camera frames (-1: to the end); returns the number run.
        """
    def set_attitude_command(self, roll: typing.SupportsFloat | typing.SupportsIndex, pitch: typing.SupportsFloat | typing.SupportsIndex, yaw: typing.SupportsFloat | typing.SupportsIndex, height: typing.SupportsFloat | typing.SupportsIndex | None = None) -> None:
        """
        A user outer loop from the next frame on: roll, pitch command and heading reference (rad), height reference (m) if given; the built-in attitude, heading and height loops fly it. Holds until replaced or cleared.
        """
    def set_controls(self, d_lon: typing.SupportsFloat | typing.SupportsIndex, d_lat: typing.SupportsFloat | typing.SupportsIndex, rotor_speed: typing.SupportsFloat | typing.SupportsIndex, tail_thrust: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        Raw servo commands from the next frame on (rad, rad, rad/s, N), instead of the controller; hold until replaced or cleared.
        """
    def set_estimate(self, position_ne: typing.Any = None, velocity_ne: typing.Any = None, height: typing.SupportsFloat | typing.SupportsIndex | None = None, climb_rate: typing.SupportsFloat | typing.SupportsIndex | None = None) -> None:
        """
        A user estimate for the External sources, used from the next frame: position_ne, velocity_ne (NED m, m/s), height (m), climb_rate (m/s up); a part not given keeps its last value.
        """
    def set_height_target(self, height: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    def set_horizontal_source(self, source: HorizontalSource) -> None:
        ...
    def set_position_feedback(self, on: bool) -> None:
        ...
    def set_velocity_feedback(self, on: bool) -> None:
        ...
    def step_frame(self) -> FrameObservation:
        """
        Advance exactly one camera frame; returns its FrameObservation (the same telemetry as run()). Raises RuntimeError with the status once the run has finished or diverged.
        """
    def take_snapshot(self) -> None:
        ...
    def telemetry(self) -> dict:
        """
        All telemetry channels as {name: ndarray}: camera rate, dyn_* at the dynamics rate, and with config.record_frames the kept images: image_t (s), image_frame, image_pixels (n, rows, cols) uint8.
        """
    @property
    def config(self) -> ClosedLoopConfig:
        ...
    @property
    def diverged(self) -> bool:
        ...
    @property
    def dynamics_steps(self) -> int:
        """
        dynamics steps done
        """
    @property
    def external_estimate(self) -> ExternalEstimate:
        """
        the estimate the External sources use now
        """
    @property
    def finished(self) -> bool:
        ...
    @property
    def focal_px(self) -> float:
        ...
    @property
    def frame(self) -> int:
        ...
    @property
    def gl_info(self) -> typing.Any:
        """
        The camera's OpenGL backend, vendor, renderer and version ({...}); None without a camera.
        """
    @property
    def has_snapshot(self) -> bool:
        ...
    @property
    def image(self) -> numpy.typing.NDArray[numpy.uint8]:
        """
        The frame to be processed next (rows, cols) uint8.
        """
    @property
    def running(self) -> bool:
        """
        run() or step_frame() is in progress (on any thread)
        """
    @property
    def snapshot_time(self) -> float:
        ...
    @property
    def state_history(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (rows, 20) Helicopter.record rows (config.record_states), a read-only view: the initial state, then one row per dynamics step
        """
    @property
    def status(self) -> str:
        ...
    @property
    def time(self) -> float:
        ...
    @property
    def timing(self) -> dict:
        """
        Wall-clock split of the time spent in run() (s).
        """
    @property
    def trim_controls(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        ...
    @property
    def trim_euler(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def vision_losses(self) -> int:
        """
        gaps without a valid flow or snapshot that outlasted max_vision_gap
        """
    @property
    def vision_lost_at(self) -> float:
        """
        s: when the first began (NaN: none)
        """
    @property
    def vision_lost_time(self) -> float:
        """
        s without a vision estimate in them (from each gap's last valid frame)
        """
def _deterministic_log(arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Any:
    """
    The portable natural logarithm used by Rng.normal (exposed for tests).
    """
def attitude_shift_px(euler: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], euler_ref: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], focal_px: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
    """
    content shift (px, +columns, +rows) at the image centre caused by the attitude change from euler_ref to euler (derotation)
    """
def derived_seed(seed: typing.SupportsInt | typing.SupportsIndex, stream: typing.SupportsInt | typing.SupportsIndex) -> int:
    """
    A component's seed from a run's seed and a stream number (one splitmix64 step).
    """
def dryden_psd(scales: DrydenScales, frequency_hz: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]"]:
    """
    One-sided PSD of (u, v, w) per Hz, (m/s)^2/Hz, one row per frequency.
    """
def dryden_rate_psd(scales: DrydenScales, frequency_hz: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]"]:
    """
    One-sided PSD of the rotational gusts (p, q, r) per Hz, (rad/s)^2/Hz, one row per frequency.
    """
def dryden_scales(params: DrydenParams) -> DrydenScales:
    ...
def gl_backend_choices() -> list[str]:
    """
    Every backend name: auto, cpu, osmesa, egl, egl-gpu.
    """
def gl_backends_built() -> list[str]:
    """
    The backends compiled into this build (cpu, then osmesa, egl where found).
    """
def gl_info(backend: str = '') -> dict:
    """
    backend, vendor, renderer and version of a context of that backend ('' = default).
    """
def height_ratio(scale_change: typing.SupportsFloat | typing.SupportsIndex) -> float:
    """
    h / h_snap = 1 / (1 + s) for a level pinhole camera
    """
def image_to_body(px: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 2]"], focal_px: typing.SupportsFloat | typing.SupportsIndex, height: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 2]"]:
    """
    n x 2 content displacements (+columns, +rows) px -> n x 2 body (x, y) m of a level camera
    """
def image_to_ned(px: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 2]"], focal_px: typing.SupportsFloat | typing.SupportsIndex, height: typing.SupportsFloat | typing.SupportsIndex, yaw: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 2]"]:
    """
    n x 2 content displacements (+columns, +rows) px -> n x 2 (north, east) m at heading yaw
    """
def loom(field: FlowField) -> float:
    """
    L = Zdot/Z per frame interval (SPEC eq 9)
    """
def mean_flow(field: FlowField) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
    """
    mean (u, v) of the valid vectors (px); NaN if none
    """
def registration_correlation(ref: PreparedImage, cur: PreparedImage, fit: Similarity, level: typing.SupportsInt | typing.SupportsIndex) -> tuple[float, float]:
    """
    (NCC, overlap fraction) of the registered overlap at pyramid `level`
    """
def resolve_gl_backend(backend: str) -> str:
    """
    The backend name a request means ('' = $SNAPHOVER_GL, else auto); ValueError for an unknown one.
    """
def scale_change(field: FlowField) -> float:
    """
    image scale change s = (u_R - u_L) / (2 d) of a snapshot-to-current field
    """
def wrap_angle(angle: typing.SupportsFloat | typing.SupportsIndex) -> float:
    """
    Wraps an angle to [-pi, pi).
    """
CONTINUOUS_STATE_NAMES: list = ['x', 'y', 'z', 'u', 'v', 'w', 'phi', 'theta', 'psi', 'p', 'q', 'r', 'a', 'b', 'rotor_speed', 'tail_thrust']
HOVER_HEIGHT: float = 1.0
INPUT_NAMES: list = ['d_lon', 'd_lat', 'rotor_speed', 'tail_thrust']
STANDARD_GRAVITY: float = 9.81
STATE_NAMES: list = ['x', 'y', 'z', 'u', 'v', 'w', 'phi', 'theta', 'psi', 'p', 'q', 'r', 'a', 'b', 'rotor_speed', 'tail_thrust', 'servo_d_lon', 'servo_d_lat', 'servo_rotor_speed', 'servo_tail_thrust']
__version__: str = '0.2.0'
