"""
snaphover C++ core: helicopter dynamics, turbulence, the camera and its renderers (CPU, EGL, OSMesa), I2A vision, control, the closed loop
"""
from __future__ import annotations
import collections.abc
import numpy
import numpy.typing
import typing
from . import stages
__all__: list[str] = ['AttitudeCommand', 'CONTINUOUS_STATE_NAMES', 'Camera', 'CascadedController', 'ClosedLoop', 'ClosedLoopConfig', 'ControllerConfig', 'ControllerTrim', 'Controls', 'DrydenGenerator', 'DrydenParams', 'DrydenScales', 'Estimate', 'Event', 'EventKind', 'ExternalEstimate', 'FlowField', 'FlowVelocityFilter', 'FrameObservation', 'Ground', 'GustConvection', 'GustFeedforward', 'HOVER_HEIGHT', 'HeightFilterParams', 'HeightSource', 'Helicopter', 'HelicopterParams', 'HelicopterState', 'HorizontalSource', 'I2ACore', 'I2AMode', 'I2AParams', 'INPUT_NAMES', 'ImuParams', 'Linearization', 'LockParams', 'LockState', 'LoomHeightIntegrator', 'Pid', 'PidGains', 'PreparedImage', 'RenderSettings', 'Renderer', 'Rng', 'RotorConstants', 'RotorLoadModel', 'RotorOutputs', 'STANDARD_GRAVITY', 'STATE_NAMES', 'ScaleMode', 'Similarity', 'SnapshotHeightFilter', 'SnapshotLostAction', 'SnapshotMatch', 'SnapshotTracker', 'SnapshotTrigger', 'TelemetryTooLarge', 'Translation', 'Trim', 'VelocityFilterParams', 'VibrationModel', 'VibrationParams', 'VisionLostAction', 'VisionMeasurement', 'attitude_shift_px', 'available_memory', 'derived_seed', 'dryden_psd', 'dryden_rate_psd', 'dryden_scales', 'gl_backend_choices', 'gl_backends_built', 'gl_info', 'height_ratio', 'image_to_body', 'image_to_ned', 'loom', 'mean_flow', 'registration_correlation', 'resolve_gl_backend', 'scale_change', 'stages', 'wrap_angle']
class HelicopterParams:
    """
    Parameters of the Revolutor H-610 model (:ref:`model-vehicle`).
    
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
    """
    __hash__: typing.ClassVar[None] = None
    @staticmethod
    def fields() -> list[str]:
        """
        The names of all fields, in order.
        
        Returns
        -------
        list of str
        """
    @staticmethod
    def ranges() -> dict:
        """
        The plausible range of each physical field; validation refuses values outside.
        
        Returns
        -------
        dict
            ``{name: (min, max, unit)}``. The limits that may be ``inf`` (off) are not listed.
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
        """
        The fields as a dict, in :meth:`fields` order.
        
        Returns
        -------
        dict
            ``{name: value}``; ``HelicopterParams(**d)`` rebuilds the object.
        """
    def validate(self) -> None:
        """
        Check every field and the rules between them.
        
        Raises
        ------
        ValueError
            Naming the first bad field and its value.
        """
    @property
    def aerodynamics(self) -> bool:
        """
        False: no rotor or tail forces and moments (pure rigid body); default True.
        """
    @aerodynamics.setter
    def aerodynamics(self, arg1: bool) -> None:
        ...
    @property
    def air_density(self) -> float:
        """
        kg/m^3; in [0.001, 10] kg/m^3; default 1.225.
        """
    @air_density.setter
    def air_density(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def battery_voltage(self) -> float:
        """
        the ESC's voltage ceiling, V (dc_motor); in [0.1, 1000] V; default 4.2.
        """
    @battery_voltage.setter
    def battery_voltage(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def blade_chord(self) -> float:
        """
        c, m; in [0.001, 2] m; default 0.021.
        """
    @blade_chord.setter
    def blade_chord(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def blade_flap_inertia(self) -> float:
        """
        Ib, kg m^2; in [1e-10, 10000] kg m^2; default 1.86e-5.
        """
    @blade_flap_inertia.setter
    def blade_flap_inertia(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def blade_pitch(self) -> float:
        """
        fixed collective theta0, rad (6 deg); finite, abs(blade_pitch) < 0.5 rad; default 0.10472.
        """
    @blade_pitch.setter
    def blade_pitch(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def blades(self) -> int:
        """
        number of main-rotor blades; in [1, 8]; default 2.
        """
    @blades.setter
    def blades(self, arg1: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def cyclic_limit(self) -> float:
        """
        limit of abs(cyclic) at the rotor, rad; > 0; inf: no limit; default 0.2.
        """
    @cyclic_limit.setter
    def cyclic_limit(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def cyclic_rate_limit(self) -> float:
        """
        cyclic servo rate limit, rad/s; > 0; inf: no limit; default 10.
        """
    @cyclic_rate_limit.setter
    def cyclic_rate_limit(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def delay_rotor_and_tail(self) -> bool:
        """
        False: the rotor-speed and tail-thrust commands skip the delay Td (the cyclic keeps it); default True.
        """
    @delay_rotor_and_tail.setter
    def delay_rotor_and_tail(self, arg1: bool) -> None:
        ...
    @property
    def drivetrain(self) -> str:
        """
        'dc_motor' (default: DC motor, rotor inertia and ESC; the fuselage feels the motor's reaction, :ref:`model-drivetrain`) or 'ideal' (rotor speed a first-order lag of its command, the fuselage feels Q_mr); default 'dc_motor'.
        """
    @drivetrain.setter
    def drivetrain(self, arg1: str) -> None:
        ...
    @property
    def flap_lat_gain(self) -> float:
        """
        Blat, rad/rad; in [-10, 10] rad/rad; default 1.
        """
    @flap_lat_gain.setter
    def flap_lat_gain(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def flap_lon_gain(self) -> float:
        """
        Alon, rad/rad; in [-10, 10] rad/rad; default 1.
        """
    @flap_lon_gain.setter
    def flap_lon_gain(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def gravity(self) -> float:
        """
        m/s^2; in [0, 30] m/s^2; default 9.81.
        """
    @gravity.setter
    def gravity(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def ground_contact(self) -> bool:
        """
        False: no ground (free fall through z = 0); default False.
        """
    @ground_contact.setter
    def ground_contact(self, arg1: bool) -> None:
        ...
    @property
    def ground_damping(self) -> float:
        """
        N s/m, four skid points together; in [0, 1e8] N s/m; default 12.
        """
    @ground_damping.setter
    def ground_damping(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def ground_friction(self) -> float:
        """
        N s/m viscous, four points together; in [0, 1e8] N s/m; default 4.
        """
    @ground_friction.setter
    def ground_friction(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def ground_friction_coefficient(self) -> float:
        """
        Coulomb cap on the friction, mu; in [0, 10]; default 0.5.
        """
    @ground_friction_coefficient.setter
    def ground_friction_coefficient(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def ground_stiffness(self) -> float:
        """
        N/m, four skid points together; in [0, 1e9] N/m; default 2000.
        """
    @ground_stiffness.setter
    def ground_stiffness(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def hub_height(self) -> float:
        """
        h_mr, hub above CG, m; in [-5, 5] m; default 0.068.
        """
    @hub_height.setter
    def hub_height(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def hub_stiffness(self) -> float:
        """
        K_beta, N m/rad; in [0, 1e7] N m/rad; default 0.
        """
    @hub_stiffness.setter
    def hub_stiffness(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def ixx(self) -> float:
        """
        roll inertia, kg m^2; in [1e-9, 10000] kg m^2; default 1.62e-5.
        """
    @ixx.setter
    def ixx(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def iyy(self) -> float:
        """
        pitch inertia, kg m^2; in [1e-9, 10000] kg m^2; default 8e-5.
        """
    @iyy.setter
    def iyy(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def izz(self) -> float:
        """
        yaw inertia, kg m^2 (assumed); in [1e-9, 10000] kg m^2; default 7e-5.
        """
    @izz.setter
    def izz(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def lift_slope(self) -> float:
        """
        a, 1/rad; in [0.1, 10] 1/rad; default 5.
        """
    @lift_slope.setter
    def lift_slope(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def mass(self) -> float:
        """
        kg; in [0.001, 1000] kg; default 0.1.
        """
    @mass.setter
    def mass(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def motor_constant(self) -> float:
        """
        k, N m/A = V s/rad (dc_motor); in [1e-5, 10] N m/A; default 0.01.
        """
    @motor_constant.setter
    def motor_constant(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def profile_drag(self) -> float:
        """
        Cd0 (assumed); in [0, 0.2]; default 0.01.
        """
    @profile_drag.setter
    def profile_drag(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rotor_inertia(self) -> float:
        """
        I_r about the shaft, kg m^2 (dc_motor); in [1e-10, 10000] kg m^2; default 3.72e-5.
        """
    @rotor_inertia.setter
    def rotor_inertia(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rotor_radius(self) -> float:
        """
        R, m; in [0.01, 10] m; default 0.175.
        """
    @rotor_radius.setter
    def rotor_radius(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rotor_speed_max(self) -> float:
        """
        rad/s; > 0; inf: no limit; default 600.
        """
    @rotor_speed_max.setter
    def rotor_speed_max(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rotor_speed_min(self) -> float:
        """
        rad/s; >= 0 and below rotor_speed_max; default 0.
        """
    @rotor_speed_min.setter
    def rotor_speed_min(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rotor_speed_rate_limit(self) -> float:
        """
        rad/s^2; > 0; inf: no limit; default 5000.
        """
    @rotor_speed_rate_limit.setter
    def rotor_speed_rate_limit(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rotor_speed_tau(self) -> float:
        """
        rotor-speed response, s (assumed); in [0.0001, 10] s; default 0.1.
        """
    @rotor_speed_tau.setter
    def rotor_speed_tau(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def servo_delay(self) -> float:
        """
        transport delay Td, s (a whole number of dynamics steps); in [0, 10] s; default 0.04.
        """
    @servo_delay.setter
    def servo_delay(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def servo_tau(self) -> float:
        """
        servo lag tau_a, s; in [0.0001, 10] s; default 0.029.
        """
    @servo_tau.setter
    def servo_tau(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def skid_half_length(self) -> float:
        """
        m; in [0, 5] m; default 0.05.
        """
    @skid_half_length.setter
    def skid_half_length(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def skid_half_width(self) -> float:
        """
        m; in [0, 5] m; default 0.04.
        """
    @skid_half_width.setter
    def skid_half_width(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def skid_height(self) -> float:
        """
        CG above the skid contact points, m; in [0, 5] m; default 0.05.
        """
    @skid_height.setter
    def skid_height(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tail_arm(self) -> float:
        """
        l_tr, m (assumed); in [0.001, 20] m; default 0.17.
        """
    @tail_arm.setter
    def tail_arm(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tail_height(self) -> float:
        """
        h_tr, m (assumed); in [-5, 5] m; default 0.
        """
    @tail_height.setter
    def tail_height(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tail_rotor_tau(self) -> float:
        """
        tail-thrust lag, s (assumed); in [0.0001, 10] s; default 0.05.
        """
    @tail_rotor_tau.setter
    def tail_rotor_tau(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tail_thrust_limit(self) -> float:
        """
        limit of abs(tail thrust command), N; > 0; inf: no limit; default 0.5.
        """
    @tail_thrust_limit.setter
    def tail_thrust_limit(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tail_thrust_rate_limit(self) -> float:
        """
        N/s; > 0; inf: no limit; default 50.
        """
    @tail_thrust_rate_limit.setter
    def tail_thrust_rate_limit(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class RotorConstants:
    """
    Constants derived from a :class:`~snaphover.HelicopterParams` (read-only).
    
    The calm-hover numbers are those of uniform inflow at zero advance ratio and zero axial flow
    at the rotor speed that carries the weight (:ref:`model-rotor`). ``Helicopter.constants``
    returns them.
    """
    @property
    def a_sigma(self) -> float:
        """
        Lift slope times solidity, a sigma, 1/rad.
        """
    @property
    def disc_area(self) -> float:
        """
        Rotor disc area pi R^2, m^2.
        """
    @property
    def hover_rotor_speed(self) -> float:
        """
        Omega_h = sqrt(m g / (C_T0 thrust_scale)), rad/s: the rotor speed that carries the weight.
        """
    @property
    def hover_thrust_coefficient(self) -> float:
        """
        C_T0 of the calm hover, dimensionless.
        """
    @property
    def hover_torque_coefficient(self) -> float:
        """
        C_Q0 = C_T0 lambda0 + sigma Cd0 / 8 of the calm hover, dimensionless.
        """
    @property
    def hover_torque_per_speed2(self) -> float:
        """
        Hover torque Q = this Omega^2, N m s^2 (0 without aerodynamics).
        """
    @property
    def lock_number(self) -> float:
        """
        Lock number gamma = rho a c R^4 / I_b, dimensionless.
        """
    @property
    def motor_resistance(self) -> float:
        """
        Winding resistance R_m that gives rotor_speed_tau about the hover, ohm (NaN for the ideal drivetrain; :ref:`model-drivetrain`).
        """
    @property
    def solidity(self) -> float:
        """
        Solidity sigma = b c / (pi R), dimensionless.
        """
    @property
    def thrust_scale(self) -> float:
        """
        rho pi R^4, kg m: thrust T = C_T thrust_scale Omega^2.
        """
class Controls:
    """
    Commands at the servo input, or (as ``HelicopterState.servo``) the servo outputs.
    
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
    """
    def __init__(self, d_lon: typing.SupportsFloat | typing.SupportsIndex = 0.0, d_lat: typing.SupportsFloat | typing.SupportsIndex = 0.0, rotor_speed: typing.SupportsFloat | typing.SupportsIndex = 0.0, tail_thrust: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def to_array(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        """
        The commands as an array.
        
        Returns
        -------
        numpy.ndarray
            Shape (4,): ``[d_lon, d_lat, rotor_speed, tail_thrust]`` (rad, rad, rad/s, N), the order of
            ``INPUT_NAMES``.
        """
    @property
    def d_lat(self) -> float:
        """
        Lateral cyclic, rad at the rotor (+: tip-path plane right).
        """
    @d_lat.setter
    def d_lat(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def d_lon(self) -> float:
        """
        Longitudinal cyclic, rad at the rotor (+: tip-path plane aft).
        """
    @d_lon.setter
    def d_lon(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rotor_speed(self) -> float:
        """
        Main-rotor speed setpoint, rad/s.
        """
    @rotor_speed.setter
    def rotor_speed(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tail_thrust(self) -> float:
        """
        Tail-rotor thrust setpoint, N along body +y.
        """
    @tail_thrust.setter
    def tail_thrust(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class HelicopterState:
    """
    The full state of the helicopter model (:ref:`model-frames`).
    
    ``HelicopterState()`` is all zeros. ``Helicopter.state`` returns a copy; change its fields and
    pass it to ``Helicopter.reset`` to start from it. The 16 continuous states, in the order of
    ``CONTINUOUS_STATE_NAMES``, are position, body velocity, Euler angles, body rates, the two
    flapping angles, the rotor speed and the tail thrust; ``servo`` holds the servo outputs.
    The old names ``position``, ``velocity`` and ``rates`` still work with a DeprecationWarning.
    """
    def __init__(self) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def euler(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Euler angles (roll, pitch, yaw), 3-2-1, rad.
        """
    @euler.setter
    def euler(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def flap_a(self) -> float:
        """
        Longitudinal flapping a: tip-path-plane tilt aft, rad.
        """
    @flap_a.setter
    def flap_a(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def flap_b(self) -> float:
        """
        Lateral flapping b: tip-path-plane tilt right, rad.
        """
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
        Position (north, east, down) of the CG, m; z = -height.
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
        Body rates (p, q, r), rad/s.
        """
    @rates_body.setter
    def rates_body(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def rotor_speed(self) -> float:
        """
        Main-rotor speed Omega, rad/s.
        """
    @rotor_speed.setter
    def rotor_speed(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def servo(self) -> Controls:
        """
        The servo outputs (the controls at the rotor), a :class:`~snaphover.Controls`.
        """
    @servo.setter
    def servo(self, arg0: Controls) -> None:
        ...
    @property
    def tail_thrust(self) -> float:
        """
        Tail-rotor thrust Y_tr, N along body +y.
        """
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
        Ground-relative velocity (u, v, w) in body axes, m/s.
        """
    @velocity_body.setter
    def velocity_body(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
class RotorOutputs:
    """
    Forces, moments and rotor quantities at one state (read-only).
    
    Returned by ``Helicopter.rotor_outputs``; forces in N and moments in N m, in body axes about
    the CG (:ref:`model-rotor`, :ref:`model-drivetrain`).
    """
    @property
    def blowback(self) -> float:
        """
        Flapping blowback da/du, rad/(m/s).
        """
    @property
    def flap_tau(self) -> float:
        """
        Flapping time constant 16 / (gamma Omega), s (inf when the rotor is stopped).
        """
    @property
    def force(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Aerodynamic and tail-rotor force, body axes, N (3,).
        """
    @property
    def inflow(self) -> float:
        """
        Induced inflow ratio lambda0, dimensionless.
        """
    @property
    def moment(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Moment about the CG, body axes, N m (3,).
        """
    @property
    def motor_current(self) -> float:
        """
        Motor current, A (NaN for the ideal drivetrain).
        """
    @property
    def motor_voltage(self) -> float:
        """
        The ESC's output voltage, V (NaN for the ideal drivetrain).
        """
    @property
    def shaft_torque(self) -> float:
        """
        The drivetrain's torque on the fuselage about body z, N m: the motor's reaction (dc_motor) or Q_mr (ideal).
        """
    @property
    def thrust(self) -> float:
        """
        Main-rotor thrust T, N.
        """
    @property
    def thrust_coefficient(self) -> float:
        """
        Thrust coefficient C_T, dimensionless.
        """
    @property
    def torque(self) -> float:
        """
        Main-rotor aerodynamic torque Q_mr, N m.
        """
class Trim:
    """
    A hover trim of the nonlinear model (:ref:`model-trim`), read-only.
    
    Made by ``Helicopter.trim_hover``: zero ground velocity and body rates at a height and heading
    in a steady wind, with the steady controls that hold it. ``Helicopter.reset(trim)`` starts a
    helicopter in it and ``Helicopter.linearize(trim)`` linearises about it.
    """
    def __repr__(self) -> str:
        ...
    @property
    def controls(self) -> Controls:
        """
        The steady commands (equal to the servo outputs), a :class:`~snaphover.Controls`.
        """
    @property
    def euler(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Trim (roll, pitch, yaw), rad.
        """
    @property
    def flap_a(self) -> float:
        """
        Trim longitudinal flapping, rad.
        """
    @property
    def flap_b(self) -> float:
        """
        Trim lateral flapping, rad.
        """
    @property
    def iterations(self) -> int:
        """
        Newton iterations the solve took.
        """
    @property
    def pitch(self) -> float:
        """
        Trim pitch angle, rad.
        """
    @property
    def residual(self) -> float:
        """
        max abs(xdot) of the continuous states at the trim (their units per s); about 1e-12.
        """
    @property
    def roll(self) -> float:
        """
        Trim roll angle, rad.
        """
    @property
    def rotor_speed(self) -> float:
        """
        Trim rotor speed, rad/s.
        """
    @property
    def state(self) -> HelicopterState:
        """
        The trimmed :class:`~snaphover.HelicopterState`.
        """
    @property
    def tail_thrust(self) -> float:
        """
        Trim tail thrust, N.
        """
    @property
    def wind_ned(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        The steady wind of the trim, NED, m/s (3,).
        """
class Linearization:
    """
    Central-difference Jacobians of the continuous dynamics, xdot = A dx + B du.
    
    The core's form; ``snaphover.Helicopter.linearize`` returns a
    :class:`snaphover.model.Linearization` with named states and the decoupled blocks.
    """
    @property
    def A(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[16, 16]"]:
        """
        (16, 16) state Jacobian, CONTINUOUS_STATE_NAMES order.
        """
    @property
    def B(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[16, 4]"]:
        """
        (16, 4) input Jacobian, inputs the servo outputs (INPUT_NAMES order).
        """
class Helicopter:
    """
    The nonlinear H-610 stepped by fixed-step RK4 (the C++ model).
    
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
        The continuous dynamics xdot = f(x, u, wind).
        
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
        """
    def on_ground(self) -> bool:
        """
        Whether a skid point touches the ground (with ground_contact on).
        """
    def record(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[20, 1]"]:
        """
        The 16 continuous states and the 4 servo outputs (STATE_NAMES order), shape (20,).
        """
    @typing.overload
    def reset(self, state: HelicopterState, delay_fill: Controls) -> None:
        """
        Start from ``state`` with the delay line full of ``delay_fill`` (a Controls); time 0.
        """
    @typing.overload
    def reset(self, trim: Trim) -> None:
        """
        Start in ``trim`` with the delay line full of its controls; time 0.
        """
    def resting_on_ground(self) -> HelicopterState:
        """
        The state level at rest on the skids, rotor stopped, a :class:`~snaphover.HelicopterState`.
        """
    @typing.overload
    def rotor_outputs(self) -> RotorOutputs:
        """
        Thrust, torque, inflow, C_T, ... at the current state in the last step's wind (RotorOutputs).
        """
    @typing.overload
    def rotor_outputs(self, wind_ned: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> RotorOutputs:
        """
        The same in the wind ``wind_ned`` (NED, m/s).
        """
    @typing.overload
    def specific_force_body(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Ideal accelerometer at the CG in the last step's wind: body axes, m/s^2, about (0, 0, -g) in hover.
        """
    @typing.overload
    def specific_force_body(self, wind_ned: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        The same in the wind ``wind_ned`` (NED, m/s).
        """
    def state_is_finite(self) -> bool:
        """
        Whether every state is finite.
        """
    def step(self, command: Controls, wind_ned: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"] = ...) -> bool:
        """
        One RK4 step of ``dt``.
        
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
        """
    def trim_hover(self, height: typing.SupportsFloat | typing.SupportsIndex = 1.0, yaw: typing.SupportsFloat | typing.SupportsIndex = 0.0, wind_ned: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"] = ...) -> Trim:
        """
        The hover trim (:ref:`model-trim`).
        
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
        """
    @property
    def constants(self) -> RotorConstants:
        """
        The derived :class:`~snaphover.model.RotorConstants`.
        """
    @property
    def delay_steps(self) -> int:
        """
        The servo delay in dynamics steps.
        """
    @property
    def dt(self) -> float:
        """
        The dynamics step, s.
        """
    @property
    def params(self) -> HelicopterParams:
        """
        A copy of the parameters, a :class:`~snaphover.HelicopterParams`.
        """
    @property
    def running(self) -> bool:
        """
        True while a run is in progress on another thread.
        """
    @property
    def state(self) -> HelicopterState:
        """
        A copy of the full state, a :class:`~snaphover.HelicopterState`.
        """
    @property
    def state_vector(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[16, 1]"]:
        """
        The 16 continuous states (CONTINUOUS_STATE_NAMES order), SI units and rad.
        """
    @property
    def steps(self) -> int:
        """
        Steps taken since the last reset.
        """
    @property
    def time(self) -> float:
        """
        Simulated time since the last reset, s.
        """
class Rng:
    """
    Seeded random stream, bit-identical on every platform.
    
    xoshiro256** seeded by splitmix64; ``stream`` selects a substream 2^128 steps apart (jumps);
    normals by Marsaglia's polar method with a portable logarithm. The turbulence, IMU noise and
    every other random draw of the simulator come from it.
    
    Parameters
    ----------
    seed : int, default 0
        Seed, 0 to 2^64 - 1.
    stream : int, default 0
        Substream number, 0 to 2^64 - 1 (each costs one jump at construction).
    
    Examples
    --------
    >>> import snaphover as sh
    >>> a, b = sh.Rng(seed=1), sh.Rng(seed=1)
    >>> bool((a.normal(4) == b.normal(4)).all())
    True
    """
    def __init__(self, seed: typing.SupportsInt | typing.SupportsIndex = 0, stream: typing.SupportsInt | typing.SupportsIndex = 0) -> None:
        ...
    def jump(self) -> None:
        """
        Advance by 2^128 steps (to the next substream).
        """
    def next_u64(self) -> int:
        """
        The next 64 raw bits, an int in [0, 2^64).
        """
    @typing.overload
    def normal(self) -> float:
        """
        One standard normal draw.
        """
    @typing.overload
    def normal(self, n: typing.SupportsInt | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
        """
        ``n`` standard normal draws as a float array of shape (n,); ValueError for n < 0.
        """
    def reseed(self, seed: typing.SupportsInt | typing.SupportsIndex, stream: typing.SupportsInt | typing.SupportsIndex = 0) -> None:
        """
        Restart the stream of (``seed``, ``stream``) from its beginning.
        """
    @typing.overload
    def uniform(self) -> float:
        """
        One uniform draw on [0, 1) (the top 53 bits).
        """
    @typing.overload
    def uniform(self, n: typing.SupportsInt | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
        """
        ``n`` uniform draws on [0, 1) as a float array of shape (n,); ValueError for n < 0.
        """
class GustConvection:
    """
    How the gust field is convected past the vehicle (:ref:`model-dryden`).
    
    ``fixed``: at V = max(airspeed, abs(mean wind)) for the whole run (MIL-F-8785C's frozen field);
    ``airspeed``: at the vehicle's airspeed as it flies, at least ``airspeed_floor``.
    
    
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
    Settings of the MIL-F-8785C low-altitude Dryden turbulence (:ref:`model-dryden`).
    
    The plain settings behind :class:`snaphover.Dryden` and ``ClosedLoopConfig.wind``; SI units.
    ``DrydenParams()`` has the defaults, except that ``span`` is 0 (not given: the closed loop uses
    its vehicle's rotor diameter; a generator of its own needs a positive span).
    :meth:`validate` raises ValueError naming a bad field.
    """
    @staticmethod
    def fields() -> tuple:
        """
        The field names, in order (a tuple of str).
        """
    def __init__(self) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def validate(self) -> None:
        """
        Check every field.
        
        Raises
        ------
        ValueError
            Naming the bad field (``DrydenParams.<field>``).
        """
    @property
    def airspeed(self) -> float:
        """
        Air speed, m/s, >= 0: the convection speed with abs(mean wind) (with convection 'airspeed', the initial one); default 5.
        """
    @airspeed.setter
    def airspeed(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def airspeed_floor(self) -> float:
        """
        The least convection speed with convection 'airspeed', m/s, in (0, 1000]; default 0.5.
        """
    @airspeed_floor.setter
    def airspeed_floor(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def convection(self) -> GustConvection:
        """
        A :class:`~snaphover.GustConvection`: 'fixed' (at max(airspeed, abs(mean wind))) or 'airspeed' (the vehicle's airspeed as it flies, at least airspeed_floor); default 'fixed'.
        """
    @convection.setter
    def convection(self, arg0: GustConvection) -> None:
        ...
    @property
    def height(self) -> float:
        """
        Height above ground, m, 0 to 304.8 (1000 ft); raised to min_model_height in the formulas; default 1.
        """
    @height.setter
    def height(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def horizontal_gusts(self) -> bool:
        """
        False: no horizontal gust (u = v = 0); default True.
        """
    @horizontal_gusts.setter
    def horizontal_gusts(self, arg0: bool) -> None:
        ...
    @property
    def mean_wind_ned(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Steady wind (north, east, down), m/s, finite (3,); not part of the gust (the closed loop adds it); default zero.
        """
    @mean_wind_ned.setter
    def mean_wind_ned(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def min_model_height(self) -> float:
        """
        The height below which the formulas use this one, m, 0 to 304.8 (MIL-F-8785C: 10 ft = 3.048 m, the default; 0: the true height).
        """
    @min_model_height.setter
    def min_model_height(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def seed(self) -> int:
        """
        Seed of the generator's Rng, 0 to 2^64 - 1; default 0.
        """
    @seed.setter
    def seed(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def span(self) -> float:
        """
        Span b of the rotational gusts, m, > 0 (the vehicle's rotor diameter 2R); 0: not given.
        """
    @span.setter
    def span(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def vertical_gusts(self) -> bool:
        """
        False: no vertical gust (w = 0; the rotor's inflow sees none); default True.
        """
    @vertical_gusts.setter
    def vertical_gusts(self, arg0: bool) -> None:
        ...
    @property
    def w20(self) -> float:
        """
        Wind speed at 20 ft (6.1 m), m/s, >= 0; sets sigma_w = 0.1 w20; default 5.
        """
    @w20.setter
    def w20(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class DrydenScales:
    """
    The Dryden model's derived numbers for one DrydenParams (read-only).
    
    From ``dryden_scales`` or ``Dryden.scales``: intensities, scale lengths and time
    constants of the (u, v, w) gusts in wind axes, and of the rotational gusts (:ref:`model-dryden`).
    """
    @property
    def convection_speed(self) -> float:
        """
        Convection speed V, m/s: max(airspeed, abs(mean wind)) (convection 'airspeed': the initial one).
        """
    @property
    def model_height(self) -> float:
        """
        The height the formulas use, max(height, min_model_height), m.
        """
    @property
    def rate_time_constant(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Time constants (4b/(pi V), 4b/(pi V), 3b/(pi V)) of the rotational gusts (p, q, r), s (3,).
        """
    @property
    def scale_length(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Scale lengths (L_u, L_v, L_w), m (3,).
        """
    @property
    def sigma(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Intensities (sigma_u, sigma_v, sigma_w), m/s (3,).
        """
    @property
    def sigma_rates(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Stationary standard deviations of the rotational gusts (p, q, r), rad/s (3,).
        """
    @property
    def time_constant(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Time constants L / V of (u, v, w), s (3,).
        """
    @property
    def u_axis_ne(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        """
        Unit (north, east) direction of the longitudinal gust u (2,): the mean wind's, or north.
        """
class DrydenGenerator:
    """
    Exactly discretised Dryden gust generator with a fixed step (:ref:`model-dryden`).
    
    Each filter is discretised once (matrix exponential, Van Loan's noise covariance), so the
    series has the Dryden autocovariance at the sample instants for any step; the initial state is
    drawn from the stationary distribution. ``snaphover.Dryden.generator(dt)`` makes one. One call
    at a time: a call from another thread while :meth:`sample` runs raises RuntimeError.
    
    Parameters
    ----------
    params : DrydenParams
        Valid settings (a positive span).
    dt : float
        The step, s (> 0).
    
    Raises
    ------
    ValueError
        For bad settings or step.
    """
    def __init__(self, params: DrydenParams, dt: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    def gust_ned(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        The current gust in NED, m/s (3,), without advancing.
        """
    def gust_wind_axes(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        The current gust (u, v, w) in wind axes, m/s (3,), without advancing.
        """
    def rates_ned(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        The current rotational gust about NED axes, rad/s (3,).
        """
    def rates_wind_axes(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        The current rotational gust (p, q, r) about the wind axes, rad/s (3,).
        """
    def reset(self) -> None:
        """
        Restart from the seed: the same series again.
        """
    def sample(self, n: typing.SupportsInt | typing.SupportsIndex, ned: bool = False, rates: bool = False) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        ``n`` consecutive steps (the GIL released).
        
        Parameters
        ----------
        n : int
            Number of steps, >= 0.
        ned : bool, default False
            Gusts in NED instead of wind axes.
        rates : bool, default False
            Also return the rotational gusts.
        
        Returns
        -------
        numpy.ndarray
            (n, 3) gusts (u, v, w), m/s, or (n, 6) with the rotational gusts (p, q, r), rad/s.
        """
    def set_convection_speed(self, speed: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        Set the convection speed from the next step on (convection 'airspeed' only).
        
        Parameters
        ----------
        speed : float
            m/s, 0 to 1000; raised to ``airspeed_floor``. The filters are re-discretised, the field kept.
        
        Raises
        ------
        ValueError
            With convection 'fixed', or for a speed out of range.
        """
    def step(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Advance ``dt``; returns the gust in NED (north, east, down), m/s (3,).
        """
    def step_wind_axes(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Advance ``dt``; returns the gust (u, v, w) in wind axes, m/s (3,).
        """
    @property
    def convection_speed(self) -> float:
        """
        The convection speed now, m/s.
        """
    @property
    def dt(self) -> float:
        """
        The step, s.
        """
    @property
    def params(self) -> DrydenParams:
        """
        The settings, a :class:`~snaphover.wind.DrydenParams`.
        """
    @property
    def running(self) -> bool:
        """
        True while a call (sample()) is in progress on another thread.
        """
    @property
    def scales(self) -> DrydenScales:
        """
        The derived :class:`~snaphover.wind.DrydenScales`.
        """
    @property
    def time(self) -> float:
        """
        Time since the start or the last reset, s.
        """
class VibrationParams:
    """
    Settings of the once-per-rev rotor vibration of the camera pose (:ref:`model-vibration`).
    
    The plain settings behind :class:`snaphover.Vibration` and ``ClosedLoopConfig.vibration``.
    :meth:`validate` raises ValueError naming a bad field.
    """
    @staticmethod
    def fields() -> tuple:
        """
        The field names, in order (a tuple of str).
        """
    def __init__(self) -> None:
        ...
    def validate(self) -> None:
        """
        Check every field.
        
        Raises
        ------
        ValueError
            Naming the bad field (``VibrationParams.<field>``).
        """
    @property
    def frequency_hz(self) -> float:
        """
        Frequency, Hz, >= 0; 0 (the default): the rotor speed / (2 pi).
        """
    @frequency_hz.setter
    def frequency_hz(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def horizontal_accel(self) -> float:
        """
        Amplitude on body x and on body y (in quadrature), m/s^2, >= 0; default 2 g.
        """
    @horizontal_accel.setter
    def horizontal_accel(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def horizontal_phase(self) -> float:
        """
        Phase of the horizontal vibration, rad, finite; default 0.
        """
    @horizontal_phase.setter
    def horizontal_phase(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def vertical_accel(self) -> float:
        """
        Amplitude on body z, m/s^2, >= 0; default 3 g.
        """
    @vertical_accel.setter
    def vertical_accel(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def vertical_phase(self) -> float:
        """
        Phase of the vertical vibration, rad, finite; default 0.
        """
    @vertical_phase.setter
    def vertical_phase(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class VibrationModel:
    """
    The once-per-rev camera vibration of one VibrationParams at one rotor speed.
    
    Offsets in body axes, applied only to the pose the camera is rendered from
    (:ref:`model-vibration`). ``snaphover.Vibration.model`` makes one.
    
    Parameters
    ----------
    params : VibrationParams
    rotor_speed : float
        Rotor speed, rad/s (> 0); sets the frequency when ``params.frequency_hz`` is 0.
    """
    def __init__(self, params: VibrationParams, rotor_speed: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    def acceleration_body(self, t: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]"]:
        """
        Accelerations at the times ``t`` (s, shape (n,)): (n, 3), body axes, m/s^2.
        """
    def offset_body(self, t: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]"]:
        """
        Camera offsets at the times ``t`` (s, shape (n,)): (n, 3), body axes, m.
        """
    @property
    def amplitude(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Displacement amplitudes (x, y, z), body axes, m (3,): A / (2 pi f)^2.
        """
    @property
    def frequency_hz(self) -> float:
        """
        The vibration frequency, Hz.
        """
    @property
    def params(self) -> VibrationParams:
        """
        The settings, a :class:`~snaphover.wind.VibrationParams`.
        """
class Camera:
    """
    Downward-looking pinhole camera fixed to the body (:ref:`model-camera`).
    
    Optical axis = camera +z (body down for the default mounting), image up = body forward (+x),
    image right = body right (+y). A point at camera coordinates (X, Y, Z), Z > 0, lands at
    ``col = W/2 + f Y/Z``, ``row = H/2 - f X/Z`` with ``f = (W/2)/tan(fov/2)`` (horizontal fov);
    pixel (r, c) has its centre at (c + 0.5, r + 0.5).
    
    Parameters
    ----------
    width, height : int, default 400
        Image size in pixels, 1 to 16384 each.
    fov : float, default pi/3
        Horizontal field of view in radians, 1 to 150 deg (``Camera.MIN_FOV``, ``Camera.MAX_FOV``;
        default 60 deg), the unit of ``ClosedLoopConfig.camera_fov`` and of the scenario setting
        ``camera_fov``.
    mount_offset : (3,) float, default (0, 0, 0)
        Camera centre in body axes, metres.
    mount_euler : (3,) float, default (0, 0, 0)
        Camera (roll, pitch, yaw) relative to the body, radians, 3-2-1.
    
    Raises
    ------
    ValueError
        For a size or field of view out of range, or a mounting that is not 3 finite numbers,
        naming the argument.
    
    Examples
    --------
    >>> import math
    >>> import snaphover as sh
    >>> camera = sh.Camera(400, 400, math.radians(60))
    >>> round(camera.focal_px, 3)
    346.41
    >>> camera.project([0.1, 0.0, 0.0], position=[0.0, 0.0, -1.0], euler=[0.0, 0.0, 0.0]).round(2)
    array([200.  , 165.36])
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
        
        Parameters
        ----------
        points_ned : (N, 3) or (3,) float
            World points, NED, m.
        position : (3,) float
            Body position, NED, m.
        euler : (3,) float
            Body (roll, pitch, yaw), rad.
        
        Returns
        -------
        numpy.ndarray
            (N, 2), or (2,) for one point: (col, row) in px; NaN for points on or behind the camera
            plane.
        
        Raises
        ------
        ValueError
            For arrays of the wrong shape or not finite, naming the argument.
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
        """
        Horizontal field of view, deg.
        """
    @property
    def height(self) -> int:
        """
        Image height, px.
        """
    @property
    def mount_euler(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Camera (roll, pitch, yaw) relative to the body, rad (3,).
        """
    @property
    def mount_offset(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Camera centre in body axes, m (3,).
        """
    @property
    def principal_point(self) -> tuple[float, float]:
        """
        (col, row) of the optical axis: (W/2, H/2), px.
        """
    @property
    def shape(self) -> tuple[int, int]:
        """
        (height, width) of the image, px.
        """
    @property
    def width(self) -> int:
        """
        Image width, px.
        """
class Ground:
    """
    Textured ground plane z = 0, laid like a map and mirrored into an endless field (:ref:`model-camera`).
    
    Texel (row i, col j) covers north x in [-(i+1) s, -i s] and east y in [j s, (j+1) s] with
    s = metres_per_texel: texel (0, 0)'s corner is at the world origin, columns run east, rows run
    south. The texture repeats mirrored in x and y (the paper's tiling), so there are no seams.
    Build it with :meth:`from_image`, :meth:`from_tiles` or :meth:`default` (there is no other
    constructor).
    
    Examples
    --------
    >>> import numpy as np
    >>> import snaphover as sh
    >>> sh.Ground.from_image(np.zeros((64, 64), np.uint8), metres_per_texel=0.01).tile_size
    (0.64, 0.64)
    """
    DEFAULT_METRES_PER_TEXEL: typing.ClassVar[float] = 0.002
    @staticmethod
    def default(metres_per_texel: typing.SupportsFloat | typing.SupportsIndex = 0.002) -> Ground:
        """
        The shipped grass photograph (512 x 512 gray, CC0) as ground.
        
        Parameters
        ----------
        metres_per_texel : float, default 0.002
            Size of one texel on the ground, m (> 0): 2 mm makes a 1.024 m tile.
        
        Returns
        -------
        Ground
        """
    @staticmethod
    def from_image(image: typing.Any, metres_per_texel: typing.SupportsFloat | typing.SupportsIndex = 0.002) -> Ground:
        """
        Ground from an image array or file.
        
        Parameters
        ----------
        image : numpy.ndarray or str or os.PathLike
            A uint8 array, (H, W) gray or (H, W, 3) RGB, or the path of an image file in any format
            Pillow reads: gray stays gray, colour becomes RGB with alpha dropped, 16-bit samples keep
            their high byte.
        metres_per_texel : float, default 0.002
            Size of one texel on the ground, m (> 0).
        
        Returns
        -------
        Ground
        
        Raises
        ------
        ValueError
            For an array of another dtype or shape, an empty one, a missing or unreadable file, or a bad
            ``metres_per_texel``.
        """
    @staticmethod
    def from_tiles(tiles: collections.abc.Sequence, grid: tuple[typing.SupportsInt | typing.SupportsIndex, typing.SupportsInt | typing.SupportsIndex] = (6, 6), metres_per_texel: typing.SupportsFloat | typing.SupportsIndex = 0.002) -> Ground:
        """
        Ground from equal tiles laid row-major in a grid (the paper: 6 x 6 tiles of 256 x 256).
        
        Parameters
        ----------
        tiles : sequence of numpy.ndarray
            ``rows * cols`` uint8 arrays of one shape, (h, w) or (h, w, 3).
        grid : (int, int), default (6, 6)
            (rows, cols) of tiles.
        metres_per_texel : float, default 0.002
            Size of one texel on the ground, m (> 0).
        
        Returns
        -------
        Ground
        
        Raises
        ------
        ValueError
            For no tiles, a count that does not fill the grid, tiles of different shapes, or a bad
            array (naming ``tiles[k]``).
        """
    def __repr__(self) -> str:
        ...
    @property
    def metres_per_texel(self) -> float:
        """
        Size of one texel on the ground, m.
        """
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
    The camera's view of a Ground (:ref:`model-camera`).
    
    Mipmapped trilinear sampling of the mirrored texture, drawn on the CPU or by OpenGL (llvmpipe
    through EGL or OSMesa, or a GPU). Builds the mip pyramid once (the GL backends also make a
    context and upload the texture, about 0.1 s): create it once and reuse it. Several renderers
    may live in one process, of any backends; each can be used from any thread, one call at a
    time. Rendering (and construction) release the GIL. With multiprocessing and a GL backend,
    create renderers inside the worker processes: llvmpipe's threads do not survive a fork.
    
    Parameters
    ----------
    camera : snaphover.Camera
        The camera (copied).
    ground : snaphover.Ground
        The ground (its texture is copied into the renderer).
    backend : str or None, default None
        ``"auto"`` (a hardware EGL device where there is one, else ``"cpu"``), ``"cpu"`` (no
        OpenGL: the ground sampled on the CPU, the same picture within a gray level or two),
        ``"egl"`` (llvmpipe: EGL's software device or surfaceless platform), ``"egl-gpu"`` (the
        first hardware EGL device), ``"osmesa"``; None (or ""): the ``SNAPHOVER_GL`` environment
        variable, else ``"auto"``.
    threads : int, default 1
        The cpu backend's threads per frame, 1 to 64 (any count gives the same image; the GL
        backends ignore it).
    
    Raises
    ------
    ValueError
        For another backend name or thread count.
    RuntimeError
        Naming the library to install when the backend cannot start.
    
    Examples
    --------
    >>> import snaphover as sh
    >>> renderer = sh.Renderer(sh.Camera(), sh.Ground.default(), backend="auto")
    >>> image = renderer.render(position=[0.0, 0.0, -1.0], euler=[0.0, 0.0, 0.0])
    >>> image.shape, image.dtype.name
    ((400, 400), 'uint8')
    """
    def __init__(self, camera: Camera, ground: Ground, backend: typing.Any = None, threads: typing.SupportsInt | typing.SupportsIndex = 1) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def mip_levels(self) -> list:
        """
        The texture's mip pyramid as this renderer's backend holds it (GL: read back from the driver).
        
        Returns
        -------
        list of numpy.ndarray
            uint8 (h, w, 4) RGBA levels, the full-size one first.
        """
    def render(self, position: typing.Any, euler: typing.Any, out: typing.Any = None, rgb: bool = False) -> numpy.typing.NDArray[numpy.uint8]:
        """
        Render the view from a body pose.
        
        Row 0 is the top of the image (body forward). Pixels that see no ground (above the horizon)
        are 0. The GIL is released while drawing.
        
        Parameters
        ----------
        position : (3,) float
            Body position, NED, m; the camera must be above the ground (z < 0).
        euler : (3,) float
            Body (roll, pitch, yaw), rad.
        out : numpy.ndarray, optional
            An array to fill and return instead of a new one: uint8, C-contiguous, writeable, of the
            result's shape.
        rgb : bool, default False
            Return the 24-bit RGB render instead of the intensity.
        
        Returns
        -------
        numpy.ndarray
            uint8 (H, W) intensity, gray = (R + G + B + 1) // 3 (the channel average rounded to
            nearest) of the 24-bit render, or (H, W, 3) RGB with ``rgb=True``.
        
        Raises
        ------
        ValueError
            For a pose that is not 3 finite numbers each, a camera not above the ground, or a bad
            ``out``.
        """
    @property
    def backend(self) -> str:
        """
        The backend in use: 'cpu', 'osmesa', 'egl' or 'egl-gpu'.
        """
    @property
    def camera(self) -> Camera:
        """
        The :class:`~snaphover.Camera`.
        """
    @property
    def gl_info(self) -> dict:
        """
        This renderer's context: a dict of str, backend, vendor, renderer and version.
        """
    @property
    def metres_per_texel(self) -> float:
        """
        The ground's texel size, m.
        """
    @property
    def shape(self) -> tuple[int, int]:
        """
        (height, width) of the images, px.
        """
    @property
    def threads(self) -> int:
        """
        The cpu backend's threads per frame, 1 to 64.
        """
class I2AMode:
    """
    Which registration an I2A runs (:ref:`model-i2a`).
    
    ``paper``: the paper's single step (biased on large shifts); ``accurate``: coarse-to-fine
    iterative registration on an image pyramid.
    
    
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
    Settings of Srinivasan's Image Interpolation Algorithm (:ref:`model-i2a`).
    
    ``I2AParams()`` (and :meth:`paper`) are the paper's snapshot settings, single step;
    :meth:`accurate` adds the coarse-to-fine registration. Sizes are in pixels of the source
    image. :meth:`validate` raises ValueError naming a bad field; ``snaphover.I2A`` takes these
    fields by name.
    """
    @staticmethod
    def accurate() -> I2AParams:
        """
        The paper's prefilter and grid with coarse-to-fine registration (row_stride 4, fine_prefilter 8).
        """
    @staticmethod
    def fields() -> tuple:
        """
        The field names, in order (a tuple of str).
        """
    @staticmethod
    def paper() -> I2AParams:
        """
        The paper's snapshot settings: 32 px prefilter, 128 px patch, D = 32 px, 16 x 16 grid, single step.
        """
    def __init__(self) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def min_image_size(self) -> int:
        """
        The smallest image side these settings accept, px: prefilter - 1 + 2 D + patch (D: shift, or refine_shift in accurate mode).
        """
    def validate(self) -> None:
        """
        Check every field.
        
        Raises
        ------
        ValueError
            Naming the bad field.
        """
    @property
    def fine_prefilter(self) -> int:
        """
        Accurate mode: width of the lighter boxcar of translation()'s final iterations, px, 0 (none, the default; accurate(): 8) to prefilter.
        """
    @fine_prefilter.setter
    def fine_prefilter(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def finest_level(self) -> int:
        """
        Accurate mode: the level the iterations stop at, 0 (full resolution, the default) to levels.
        """
    @finest_level.setter
    def finest_level(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def grid(self) -> int:
        """
        The flow field is sampled on a grid x grid of patch centres, 1 to 16384; default 16.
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
        Accurate mode: pyramid levels above the prefiltered image (each halves the size), 0 to 10; default 4.
        """
    @levels.setter
    def levels(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_iterations(self) -> int:
        """
        Accurate mode: Gauss-Newton iterations per level, 1 to 1000; default 8.
        """
    @max_iterations.setter
    def max_iterations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def min_eigen_ratio(self) -> float:
        """
        Validity of a solve: the least ratio smaller / larger eigenvalue of the gradient matrix, in [0, 1); default 1e-3.
        """
    @min_eigen_ratio.setter
    def min_eigen_ratio(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def min_gradient(self) -> float:
        """
        Validity of a solve: the least rms gradient of its weaker eigen-direction, intensity/px, >= 0; default 1e-4.
        """
    @min_gradient.setter
    def min_gradient(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def mode(self) -> I2AMode:
        """
        An :class:`~snaphover.I2AMode`: paper (single step, the default) or accurate (coarse to fine).
        """
    @mode.setter
    def mode(self, arg0: I2AMode) -> None:
        ...
    @property
    def patch(self) -> int:
        """
        Width P of the P x P box window of the per-pixel solve, px, 1 to 16384; default 128.
        """
    @patch.setter
    def patch(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def prefilter(self) -> int:
        """
        Width N of the N x N boxcar prefilter, px, 1 to 16384 (1: none); default 32.
        """
    @prefilter.setter
    def prefilter(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def refine_shift(self) -> int:
        """
        Accurate mode: reference shift of the flow field's residual solve, px, 1 to 16384; default 2.
        """
    @refine_shift.setter
    def refine_shift(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def row_stride(self) -> int:
        """
        Accurate mode: full-resolution iterations sum every row_stride-th row, 1 to 16384; default 1 (accurate(): 4).
        """
    @row_stride.setter
    def row_stride(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def search_radius(self) -> int:
        """
        Accurate mode: exhaustive integer search radius at the coarsest level, px of that level, 0 to 256; default 5.
        """
    @search_radius.setter
    def search_radius(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def shift(self) -> int:
        """
        Reference shift D of the per-pixel solve, px, 1 to 16384; default 32.
        """
    @shift.setter
    def shift(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def tolerance(self) -> float:
        """
        Accurate mode: a level stops below this update, source px, > 0; default 0.02.
        """
    @tolerance.setter
    def tolerance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class PreparedImage:
    """
    An image prefiltered once by an I2A, reusable as reference and as current image.
    
    Made by ``snaphover.I2A.prepare``. Level 0 is the boxcar-filtered image, (rows - N + 1) x
    (cols - N + 1) for a prefilter N, its pixel (i, j) the mean of source rows i..i+N-1 and
    columns j..j+N-1; level k averages 2 x 2 blocks of level k - 1 (accurate mode).
    """
    def fine(self) -> typing.Any:
        """
        A copy of the fine_prefilter boxcar image (accurate mode), float32 (rows, cols); None without one.
        """
    def level(self, k: typing.SupportsInt | typing.SupportsIndex = 0) -> numpy.typing.NDArray[numpy.float32]:
        """
        A copy of pyramid level ``k``.
        
        Parameters
        ----------
        k : int, default 0
            The level, 0 (the boxcar-filtered image) to ``n_levels - 1``.
        
        Returns
        -------
        numpy.ndarray
            float32 (rows, cols), intensity.
        
        Raises
        ------
        ValueError
            For a level out of range.
        """
    @property
    def fine_prefilter(self) -> int:
        """
        The fine boxcar width, px (0: none).
        """
    @property
    def n_levels(self) -> int:
        """
        Number of pyramid levels held, level 0 included.
        """
    @property
    def prefilter(self) -> int:
        """
        The boxcar width it was prepared with, px.
        """
    @property
    def shape(self) -> tuple[int, int]:
        """
        (rows, cols) of the source image, px.
        """
class Translation:
    """
    The core's registration result; ``snaphover.I2A.translation`` returns :class:`snaphover.Translation`.
    """
    def __repr__(self) -> str:
        ...
    @property
    def dx(self) -> float:
        """
        Content displacement, +columns, px (NaN if invalid).
        """
    @property
    def dy(self) -> float:
        """
        Content displacement, +rows, px (NaN if invalid).
        """
    @property
    def iterations(self) -> int:
        """
        Gauss-Newton iterations summed over the levels (0 in paper mode).
        """
    @property
    def valid(self) -> bool:
        """
        False for a textureless pair or no overlap.
        """
class Similarity:
    """
    A global similarity between two images (:ref:`model-snapshot`).
    
    Content at image point x of the reference appears at c + t + (1 + scale) R(rotation) (x - c)
    in the current image, c the image centre. ``snaphover.I2A.similarity`` returns one; a
    translation alone is ``Similarity(dx, dy)``.
    
    Parameters
    ----------
    dx, dy : float
        Translation t of the image centre, +columns and +rows, px.
    scale : float, default 0
        Scale change s, magnification - 1 (> -1; > 0: the current image is closer).
    rotation : float, default 0
        Rotation, rad, from +columns towards +rows (clockwise on screen).
    """
    def __init__(self, dx: typing.SupportsFloat | typing.SupportsIndex, dy: typing.SupportsFloat | typing.SupportsIndex, scale: typing.SupportsFloat | typing.SupportsIndex = 0.0, rotation: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def dx(self) -> float:
        """
        Translation of the image centre, +columns, px.
        """
    @property
    def dy(self) -> float:
        """
        Translation of the image centre, +rows, px.
        """
    @property
    def rotation(self) -> float:
        """
        Rotation, rad, from +columns towards +rows.
        """
    @property
    def scale(self) -> float:
        """
        Scale change s, magnification - 1; -scale is the loom of a frame pair.
        """
    @property
    def valid(self) -> bool:
        """
        Whether the fit succeeded (finite, scale > -1).
        """
class FlowField:
    """
    Optic flow sampled on a grid of patch centres (or dense: every patch position).
    
    Made by ``snaphover.I2A.flow_field``. Every array is (grid_rows, grid_cols); positions are
    source image coordinates, pixel (r, c) centred at (c + 0.5, r + 0.5).
    """
    def count_valid(self) -> int:
        """
        The number of valid vectors.
        """
    @property
    def centre_x(self) -> float:
        """
        Image centre, column coordinate, px.
        """
    @property
    def centre_y(self) -> float:
        """
        Image centre, row coordinate, px.
        """
    @property
    def u(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Content displacement, +columns, px; NaN where invalid.
        """
    @property
    def v(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Content displacement, +rows, px; NaN where invalid.
        """
    @property
    def valid(self) -> numpy.typing.NDArray[numpy.bool]:
        """
        Whether each vector passed the validity test (bool).
        """
    @property
    def x(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Patch centres, column coordinate, px.
        """
    @property
    def y(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Patch centres, row coordinate, px.
        """
class I2ACore:
    """
    The C++ I2A engine (:ref:`model-i2a`); ``snaphover.I2A`` wraps it with checks.
    
    Displacements are of image content from ``ref`` to ``cur``: +columns, +rows, px. The
    registrations release the GIL.
    
    Parameters
    ----------
    params : I2AParams, default I2AParams.paper()
        Valid settings.
    
    Raises
    ------
    ValueError
        For bad settings, naming the field.
    """
    def __init__(self, params: I2AParams = ...) -> None:
        ...
    def flow_field(self, ref: PreparedImage, cur: PreparedImage, dense: bool = False, guess: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"] = ..., level: typing.SupportsInt | typing.SupportsIndex = 0) -> FlowField:
        """
        The FlowField on the grid (``dense``: every patch position), from ``guess`` (px), computed at pyramid ``level`` (accurate mode; vectors in source px).
        """
    def prepare(self, image: numpy.ndarray) -> PreparedImage:
        """
        Prefilter an image once.
        
        Parameters
        ----------
        image : numpy.ndarray
            2-D uint8 or floating-point (float64 is converted to float32), (rows, cols).
        
        Returns
        -------
        PreparedImage
        
        Raises
        ------
        ValueError
            For another number of dimensions or dtype.
        """
    @typing.overload
    def similarity(self, ref: PreparedImage, cur: PreparedImage, guess: Similarity) -> Similarity:
        """
        Global similarity started from a previous pair's Similarity (tracking; an invalid one is a cold start).
        """
    @typing.overload
    def similarity(self, ref: PreparedImage, cur: PreparedImage, guess: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"] = ...) -> Similarity:
        """
        Global similarity started from the translation ``guess`` (px).
        """
    def translation(self, ref: PreparedImage, cur: PreparedImage, guess: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"] = ...) -> Translation:
        """
        Mean content displacement from ``ref`` to ``cur`` (Translation; NaN and valid False for a textureless pair); ``guess`` (px) centres the coarse search (accurate mode).
        """
    def translation_from(self, ref: PreparedImage, cur: PreparedImage, guess: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"], start_level: typing.SupportsInt | typing.SupportsIndex) -> Translation:
        """
        Tracking: registered from ``guess`` (px) at pyramid level ``start_level``, without the coarse search.
        """
    @property
    def params(self) -> I2AParams:
        """
        The settings, an :class:`~snaphover.I2AParams`.
        """
class LockParams:
    """
    The lock check of a snapshot registration (:ref:`model-snapshot`).
    
    A match is trusted when the normalised cross-correlation (NCC) of its registered overlap at
    pyramid ``level`` reaches ``min_correlation`` and the overlap covers at least
    ``min_overlap`` of that level's image; a suspect match is re-registered from zero, then with
    a wide search. :meth:`validate` raises ValueError naming a bad field.
    """
    def __init__(self) -> None:
        ...
    def validate(self) -> None:
        """
        Check every field.
        
        Raises
        ------
        ValueError
            Naming the bad field (``lock.<field>``).
        """
    @property
    def enabled(self) -> bool:
        """
        Check every match (default True); False trusts every match.
        """
    @enabled.setter
    def enabled(self, arg0: bool) -> None:
        ...
    @property
    def level(self) -> int:
        """
        Pyramid level of the check, 0 to 10; default 3.
        """
    @level.setter
    def level(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def min_correlation(self) -> float:
        """
        NCC of the registered overlap below which a match is suspect, in (-1, 1); default 0.8.
        """
    @min_correlation.setter
    def min_correlation(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def min_overlap(self) -> float:
        """
        The least overlap, a fraction of the level's image, in (0, 1]; default 0.2.
        """
    @min_overlap.setter
    def min_overlap(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def wide_search_radius(self) -> int:
        """
        Coarse search radius of the wide re-acquisition, px of the coarsest level, >= 1; default 12.
        """
    @wide_search_radius.setter
    def wide_search_radius(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class LockState:
    """
    How a snapshot match passed the lock check.
    
    ``tracking``: the warm-started match passed; ``reacquired``: a registration from zero (or the
    wide search) did; ``lost``: nothing passed (the match is NaN).
    
    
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
    """
    One registration against the snapshot and its lock check (read-only).
    
    ``snaphover.Snapshot.last_match`` returns the last one.
    """
    def __repr__(self) -> str:
        ...
    @property
    def correlation(self) -> float:
        """
        NCC of the registered overlap, in [-1, 1] (NaN: none).
        """
    @property
    def fit(self) -> Similarity:
        """
        The registration, a :class:`~snaphover.Similarity` (dx, dy in px; NaN when lost).
        """
    @property
    def state(self) -> LockState:
        """
        The :class:`~snaphover.LockState`.
        """
    @property
    def valid(self) -> bool:
        """
        Whether the match passed (state is not lost).
        """
class SnapshotTracker:
    """
    Registration against a stored snapshot that knows when it is lost (:ref:`model-snapshot`).
    
    The engine of ``snaphover.Snapshot`` and of the closed loop. Each match warm-starts from the
    last trusted one and is checked by :class:`~snaphover.vision.LockParams`. One call at a time: a call from
    another thread while :meth:`match` runs raises RuntimeError.
    
    Parameters
    ----------
    params : I2AParams
        The registration's settings (accurate mode for the warm start to mean anything).
    lock : LockParams
        The lock check.
    similarity : bool
        Register a global similarity instead of a translation.
    """
    def __init__(self, params: I2AParams, lock: LockParams, similarity: bool) -> None:
        ...
    def capture(self, image: PreparedImage) -> None:
        """
        Store the PreparedImage ``image`` as the snapshot; forgets the last match.
        """
    def match(self, image: PreparedImage, scale_hint: typing.SupportsFloat | typing.SupportsIndex = 0.0, rotation_hint: typing.SupportsFloat | typing.SupportsIndex = 0.0, motion: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"] = ...) -> SnapshotMatch:
        """
        Register ``image`` against the snapshot (the GIL released).
        
        Parameters
        ----------
        image : PreparedImage
        scale_hint, rotation_hint : float, default 0
            Translation mode: the image scale change (> -1) and rotation (rad) the check assumes.
        motion : (2,) float, default (nan, nan)
            Content displacement (px) since the frame of the last match (e.g. the frame-to-frame
            flow); moves the warm start. NaN: unknown.
        
        Returns
        -------
        SnapshotMatch
        
        Raises
        ------
        RuntimeError
            Before the first capture.
        """
    @property
    def captured(self) -> bool:
        """
        Whether a snapshot is stored.
        """
    @property
    def last(self) -> SnapshotMatch:
        """
        A copy of the last SnapshotMatch.
        """
    @property
    def lock(self) -> LockParams:
        """
        The LockParams.
        """
    @property
    def running(self) -> bool:
        """
        True while match() is in progress on another thread.
        """
class PidGains:
    """
    Gains and limits of one PID (:ref:`model-control`).
    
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
    """
    __hash__: typing.ClassVar[None] = None
    @staticmethod
    def fields() -> tuple:
        """
        The field names, in order (a tuple of str).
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
        The gains as plain JSON-ready data.
        
        Returns
        -------
        dict
            ``{field: float}``; an infinite limit is None.
        """
    def validate(self) -> None:
        """
        Check every field.
        
        Raises
        ------
        ValueError
            For a negative or NaN value, naming the field.
        """
    @property
    def integral_limit(self) -> float:
        """
        Bound on abs(ki * integral), output units, >= 0 (inf: none).
        """
    @integral_limit.setter
    def integral_limit(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def kd(self) -> float:
        """
        Derivative gain, output units per unit error rate (s), >= 0.
        """
    @kd.setter
    def kd(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def ki(self) -> float:
        """
        Integral gain, output units per unit error per s, >= 0.
        """
    @ki.setter
    def ki(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def kp(self) -> float:
        """
        Proportional gain, output units per unit error, >= 0.
        """
    @kp.setter
    def kp(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def output_limit(self) -> float:
        """
        Symmetric output limit, output units, >= 0 (inf: none).
        """
    @output_limit.setter
    def output_limit(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tau_d(self) -> float:
        """
        Derivative low-pass time constant, s, >= 0 (0: none).
        """
    @tau_d.setter
    def tau_d(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class Pid:
    """
    Discrete PID controller (:ref:`model-control`).
    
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
    """
    def __init__(self, gains: PidGains = ...) -> None:
        ...
    def reset(self) -> None:
        """
        Clear the integrator, the derivative filter and the error history.
        """
    @typing.overload
    def update(self, error: typing.SupportsFloat | typing.SupportsIndex, dt: typing.SupportsFloat | typing.SupportsIndex) -> float:
        """
        One step with error ``error`` over ``dt`` s (> 0); the derivative is taken from successive errors (zero on the first call). Returns the output.
        """
    @typing.overload
    def update(self, error: typing.SupportsFloat | typing.SupportsIndex, error_rate: typing.SupportsFloat | typing.SupportsIndex, dt: typing.SupportsFloat | typing.SupportsIndex) -> float:
        """
        One step with a measured error rate (e.g. -gyro rate, per s) as the derivative input. Returns the output; ValueError for a non-finite input or dt <= 0.
        """
    @property
    def filtered_rate(self) -> float:
        """
        The low-passed error rate D, error units per s.
        """
    @property
    def gains(self) -> PidGains:
        """
        The :class:`~snaphover.PidGains` (settable; validated).
        """
    @gains.setter
    def gains(self, arg1: PidGains) -> None:
        ...
    @property
    def integral(self) -> float:
        """
        The error integral I, error units times s.
        """
    @property
    def last_output(self) -> float:
        """
        The last output, output units.
        """
    @property
    def saturated(self) -> bool:
        """
        Whether the last output was clipped by output_limit.
        """
class ControllerTrim:
    """
    The hover operating point the controller's outputs are offsets about (:ref:`model-control`).
    
    Made from a model trim by :meth:`from_trim`. ``ControllerTrim()`` is all zeros, which fails
    :meth:`validate` until a trim is set.
    """
    @staticmethod
    def fields() -> tuple:
        """
        The field names, in order (a tuple of str).
        """
    @staticmethod
    def from_trim(trim: Trim, linearization: typing.Any = None, params: HelicopterParams | None = None) -> ControllerTrim:
        """
        The controller's operating point from a model trim, the closed loop's own mapping.
        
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
        """
    def __init__(self) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def validate(self) -> None:
        """
        Check every field.
        
        Raises
        ------
        ValueError
            Naming the bad field (``ControllerConfig.trim.<field>``).
        """
    @property
    def d_lat(self) -> float:
        """
        Hover lateral cyclic, rad, finite.
        """
    @d_lat.setter
    def d_lat(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def d_lon(self) -> float:
        """
        Hover longitudinal cyclic, rad, finite.
        """
    @d_lon.setter
    def d_lon(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def measured_rotor_speed(self) -> float:
        """
        The rotor speed at the trim, rad/s, >= 0 (0: the command); the gust observer's zero point.
        """
    @measured_rotor_speed.setter
    def measured_rotor_speed(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def pitch(self) -> float:
        """
        Hover pitch angle, rad, finite.
        """
    @pitch.setter
    def pitch(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def roll(self) -> float:
        """
        Hover roll angle, rad, finite.
        """
    @roll.setter
    def roll(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rotor_speed(self) -> float:
        """
        Hover rotor-speed command, rad/s, > 0.
        """
    @rotor_speed.setter
    def rotor_speed(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tail_feedforward_inertia(self) -> float:
        """
        Tail thrust per rotor acceleration, N s^2/rad, >= 0: the drivetrain's spin-up reaction I_r / l_tr (dc_motor), 0 for the ideal drivetrain.
        """
    @tail_feedforward_inertia.setter
    def tail_feedforward_inertia(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tail_feedforward_lead(self) -> float:
        """
        Lead of that feedforward's lead-lag, s, >= 0 (the tail-motor lag; 0 when tau is 0).
        """
    @tail_feedforward_lead.setter
    def tail_feedforward_lead(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tail_feedforward_tau(self) -> float:
        """
        Lag of that feedforward's lead-lag (1 + lead s)/(1 + tau s), s, >= 0 (the rotor-speed lag; 0: no shaping).
        """
    @tail_feedforward_tau.setter
    def tail_feedforward_tau(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tail_per_rotor_speed(self) -> float:
        """
        Yaw-torque feedforward: tail thrust per rotor-speed command above trim, N/(rad/s), finite.
        """
    @tail_per_rotor_speed.setter
    def tail_per_rotor_speed(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tail_thrust(self) -> float:
        """
        Hover tail-rotor thrust, N, >= 0.
        """
    @tail_thrust.setter
    def tail_thrust(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class GustFeedforward:
    """
    Rotor-load gust feedforward, beyond the paper (:ref:`model-control`).
    
    The accelerometer's thrust and the rotor speed give the main rotor's gust torque and thrust,
    cancelled by tail thrust and rotor speed, each through (1 + lead s)/(1 + lag s). Off in
    ``ControllerConfig()``; the scenarios turn it on.
    """
    @staticmethod
    def fields() -> tuple:
        """
        The field names, in order (a tuple of str).
        """
    def __init__(self) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def validate(self) -> None:
        """
        Check every field.
        
        Raises
        ------
        ValueError
            Naming the bad field.
        """
    @property
    def height(self) -> bool:
        """
        Rotor speed -= gust thrust / (dT/dOmega); default False.
        """
    @height.setter
    def height(self, arg0: bool) -> None:
        ...
    @property
    def height_lag(self) -> float:
        """
        Lag of the rotor-speed correction, s, > 0; default 0.03.
        """
    @height_lag.setter
    def height_lag(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def height_lead(self) -> float:
        """
        Lead of the rotor-speed correction, s, >= 0; default 0.1.
        """
    @height_lead.setter
    def height_lead(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def yaw(self) -> bool:
        """
        Tail thrust += gust torque / tail arm; default False.
        """
    @yaw.setter
    def yaw(self, arg0: bool) -> None:
        ...
    @property
    def yaw_lag(self) -> float:
        """
        Lag of the tail correction, s, > 0; default 0.01.
        """
    @yaw_lag.setter
    def yaw_lag(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def yaw_lead(self) -> float:
        """
        Lead of the tail correction, s, >= 0; default 0.05.
        """
    @yaw_lead.setter
    def yaw_lead(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class RotorLoadModel:
    """
    Hover rotor relations of one helicopter, for the gust feedforward (:ref:`model-rotor`).
    
    Uniform inflow at zero advance ratio: C_T from the accelerometer and the rotor speed, C_Q(C_T),
    C_T at an axial inflow ratio, and the torque and thrust of a coefficient.
    
    Parameters
    ----------
    params : snaphover.HelicopterParams, default HelicopterParams()
    """
    def __init__(self, params: HelicopterParams = ...) -> None:
        ...
    def axial_thrust_coefficient(self, mu_z: typing.SupportsFloat | typing.SupportsIndex) -> float:
        """
        C_T at the axial inflow ratio mu_z = w_air / (Omega R) (positive descending).
        """
    def thrust(self, thrust_coefficient: typing.SupportsFloat | typing.SupportsIndex, rotor_speed: typing.SupportsFloat | typing.SupportsIndex) -> float:
        """
        Main-rotor thrust, N, of a thrust coefficient at a rotor speed (rad/s).
        """
    def thrust_coefficient(self, specific_force_z: typing.SupportsFloat | typing.SupportsIndex, rotor_speed: typing.SupportsFloat | typing.SupportsIndex) -> float:
        """
        C_T from the body-z specific force (m/s^2, -T/m in hover) and the rotor speed (rad/s).
        """
    def torque(self, torque_coefficient: typing.SupportsFloat | typing.SupportsIndex, rotor_speed: typing.SupportsFloat | typing.SupportsIndex) -> float:
        """
        Main-rotor torque, N m, of a torque coefficient at a rotor speed (rad/s).
        """
    def torque_coefficient(self, thrust_coefficient: typing.SupportsFloat | typing.SupportsIndex) -> float:
        """
        C_Q at the thrust coefficient C_T in hover (any axial flow).
        """
class ControllerConfig:
    """
    All gains and limits of the cascaded controller (:ref:`model-control`).
    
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
    """
    __hash__: typing.ClassVar[None] = None
    @staticmethod
    def default() -> ControllerConfig:
        """
        The shipped (ITAE-tuned) gains, the package's data/controller_gains.json.
        """
    @staticmethod
    def from_dict(data: typing.Any) -> ControllerConfig:
        """
        A configuration from :meth:`to_dict` data.
        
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
        """
    @staticmethod
    def from_json(text: str) -> ControllerConfig:
        """
        Parse :meth:`to_json` text.
        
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
        """
    @staticmethod
    def load(path: typing.Any) -> ControllerConfig:
        """
        Read a configuration written by :meth:`save` from ``path``; ValueError for bad contents.
        """
    @staticmethod
    def pid_names() -> tuple:
        """
        The six PIDs' names, in order (a tuple of str).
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
        An independent copy.
        """
    def save(self, path: typing.Any) -> None:
        """
        Write :meth:`to_json` text to ``path`` (str or os.PathLike), UTF-8.
        """
    def to_dict(self) -> dict:
        """
        The configuration as plain JSON-ready data.
        
        Returns
        -------
        dict
            ``{pid: {field: value}, "trim": {...}, "gust": {...}, "rotor_command_lag": float}``;
            infinite limits are None.
        """
    def to_json(self, indent: typing.SupportsInt | typing.SupportsIndex = 2) -> str:
        """
        The configuration as JSON text (strict JSON: infinite limits are null).
        
        Parameters
        ----------
        indent : int, default 2
        
        Returns
        -------
        str
        """
    def validate(self) -> None:
        """
        Check every PID, the trim and the feedforward.
        
        Raises
        ------
        ValueError
            Naming the bad field (``ControllerConfig.<pid>.<field>``, ...).
        """
    @typing.overload
    def with_trim(self, trim: ControllerTrim) -> ControllerConfig:
        """
        A copy whose outputs are offsets about the ControllerTrim ``trim``.
        """
    @typing.overload
    def with_trim(self, trim: Trim, linearization: typing.Any = None, params: HelicopterParams | None = None) -> ControllerConfig:
        """
        A copy whose outputs are offsets about the model Trim ``trim`` (ControllerTrim.from_trim(trim, linearization, params)).
        """
    @property
    def gust(self) -> GustFeedforward:
        """
        The rotor-load :class:`~snaphover.control.GustFeedforward` (off by default).
        """
    @gust.setter
    def gust(self, arg0: GustFeedforward) -> None:
        ...
    @property
    def height(self) -> PidGains:
        """
        PidGains: height error (m) -> rotor-speed offset (rad/s); D input -climb rate.
        """
    @height.setter
    def height(self, arg0: PidGains) -> None:
        ...
    @property
    def pitch(self) -> PidGains:
        """
        PidGains: pitch error (rad) -> d_lon (rad); D input -q.
        """
    @pitch.setter
    def pitch(self, arg0: PidGains) -> None:
        ...
    @property
    def roll(self) -> PidGains:
        """
        PidGains: roll error (rad) -> d_lat (rad); D input -p.
        """
    @roll.setter
    def roll(self, arg0: PidGains) -> None:
        ...
    @property
    def rotor_command_lag(self) -> float:
        """
        First-order lag on the rotor-speed command, s, >= 0 and at most trim.tail_feedforward_lead (0: none); the yaw feedforward's lead is reduced by it.
        """
    @rotor_command_lag.setter
    def rotor_command_lag(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def trim(self) -> ControllerTrim:
        """
        The :class:`~snaphover.ControllerTrim` the outputs are offsets about.
        """
    @trim.setter
    def trim(self, arg0: ControllerTrim) -> None:
        ...
    @property
    def x(self) -> PidGains:
        """
        PidGains: forward error (m) -> -pitch command (rad); D input -forward velocity.
        """
    @x.setter
    def x(self, arg0: PidGains) -> None:
        ...
    @property
    def y(self) -> PidGains:
        """
        PidGains: right error (m) -> roll command (rad); D input -right velocity.
        """
    @y.setter
    def y(self, arg0: PidGains) -> None:
        ...
    @property
    def yaw(self) -> PidGains:
        """
        PidGains: heading error (rad) -> -tail-thrust offset (N); D input -r.
        """
    @yaw.setter
    def yaw(self, arg0: PidGains) -> None:
        ...
class AttitudeCommand:
    """
    The outer loop's attitude command to the inner loop.
    
    Parameters
    ----------
    roll, pitch : float, default 0
        Commanded roll and pitch angles, rad.
    """
    def __init__(self, roll: typing.SupportsFloat | typing.SupportsIndex = 0.0, pitch: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def pitch(self) -> float:
        """
        Commanded pitch, rad.
        """
    @pitch.setter
    def pitch(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def roll(self) -> float:
        """
        Commanded roll, rad.
        """
    @roll.setter
    def roll(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class CascadedController:
    """
    Cascaded PID hover controller (:ref:`model-control`).
    
    Outer position and velocity loop at the camera rate (:meth:`update_outer`), inner attitude,
    height and yaw loops at the dynamics rate (:meth:`update_inner`). Every PID takes the measured
    rate as its derivative input, so reference steps cause no derivative kick; each output is an
    offset about ``config.trim``.
    
    Parameters
    ----------
    config : ControllerConfig, default ControllerConfig()
    rotor : RotorLoadModel, default RotorLoadModel()
        The helicopter whose rotor relations the gust feedforward uses.
    """
    def __init__(self, config: ControllerConfig = ..., rotor: RotorLoadModel = ...) -> None:
        ...
    def observe_rotor_load(self, specific_force_z: typing.SupportsFloat | typing.SupportsIndex, rotor_speed: typing.SupportsFloat | typing.SupportsIndex, climb_rate: typing.SupportsFloat | typing.SupportsIndex, dt: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        One IMU sample for the gust feedforward: accelerometer body-z specific force (m/s^2), rotor speed (rad/s), climb rate (m/s up), step ``dt`` (s); call before update_inner. A no-op unless config.gust enables a correction.
        """
    def reset(self) -> None:
        """
        Clear all PID states and return the attitude command to trim.
        """
    def update_inner(self, euler: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], rates: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], height_error: typing.SupportsFloat | typing.SupportsIndex, climb_rate: typing.SupportsFloat | typing.SupportsIndex, yaw_error: typing.SupportsFloat | typing.SupportsIndex, dt: typing.SupportsFloat | typing.SupportsIndex) -> Controls:
        """
        The inner loops (dynamics rate).
        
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
        """
    def update_outer(self, position_error_ne: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"], velocity_ne: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"], yaw: typing.SupportsFloat | typing.SupportsIndex, dt: typing.SupportsFloat | typing.SupportsIndex) -> AttitudeCommand:
        """
        The outer loop (camera rate).
        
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
        """
    @property
    def attitude_command(self) -> AttitudeCommand:
        """
        The AttitudeCommand the inner loop flies (settable: holds an attitude without the outer loop).
        """
    @attitude_command.setter
    def attitude_command(self, arg1: AttitudeCommand) -> None:
        ...
    @property
    def config(self) -> ControllerConfig:
        """
        The ControllerConfig it runs.
        """
    @property
    def height_pid(self) -> Pid:
        """
        The height Pid (a view).
        """
    @property
    def pitch_pid(self) -> Pid:
        """
        The pitch Pid (a view).
        """
    @property
    def position_feedback(self) -> bool:
        """
        Position feedback on (default) or off (velocity damping only); switching it on clears the x and y integrators.
        """
    @position_feedback.setter
    def position_feedback(self, arg1: bool) -> None:
        ...
    @property
    def roll_pid(self) -> Pid:
        """
        The roll Pid (a view).
        """
    @property
    def x_pid(self) -> Pid:
        """
        The forward-position Pid (a view).
        """
    @property
    def y_pid(self) -> Pid:
        """
        The right-position Pid (a view).
        """
    @property
    def yaw_pid(self) -> Pid:
        """
        The heading Pid (a view).
        """
class TelemetryTooLarge(ValueError):
    """
    A run refused before its first frame: its telemetry (estimate, bytes) would exceed its limit (limit, bytes; ClosedLoopConfig.max_telemetry_bytes).
    """
    estimate: typing.ClassVar[int] = 0
    limit: typing.ClassVar[int] = 0
class HeightFilterParams:
    """
    Settings of the 3D snapshot height filter (:ref:`model-loom`, paper eq 11-15).
    
    Parameters
    ----------
    alpha : float, default 0.1
        Eq 14 weight of the loom climb rate, [0, 1].
    beta : float, default 0.1
        Eq 15 weight of the snapshot range, [0, 1].
    loom_scale_by_estimate : bool, default False
        Scale the loom by the current height estimate instead of the snapshot height Z0.
    
    Raises
    ------
    ValueError
        For a weight outside [0, 1], naming it.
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
        """
        Raise ValueError naming a weight outside [0, 1].
        """
    @property
    def alpha(self) -> float:
        """
        Eq 14 weight of the loom climb rate, [0, 1]; default 0.1.
        """
    @alpha.setter
    def alpha(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def beta(self) -> float:
        """
        Eq 15 weight of the snapshot range, [0, 1]; default 0.1.
        """
    @beta.setter
    def beta(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def loom_scale_by_estimate(self) -> bool:
        """
        Scale the loom by the current height estimate instead of Z0; default False.
        """
    @loom_scale_by_estimate.setter
    def loom_scale_by_estimate(self, arg0: bool) -> None:
        ...
class VelocityFilterParams:
    """
    IMU-aided optic-flow velocity for the outer loop, beyond the paper.
    
    The accelerometer's horizontal acceleration integrated at the IMU rate, pulled towards the
    flow velocity by ``gain`` each frame: a complementary filter with time constant about
    frame period / gain.
    
    Parameters
    ----------
    gain : float, default 0
        Per-frame weight of the flow velocity, [0, 1]; 0: off (the raw flow velocity, as in the
        paper).
    
    Raises
    ------
    ValueError
        For a gain outside [0, 1].
    """
    def __init__(self, gain: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def validate(self) -> None:
        """
        Raise ValueError for a gain outside [0, 1].
        """
    @property
    def gain(self) -> float:
        """
        Per-frame weight of the flow velocity, [0, 1]; 0 (default): off.
        """
    @gain.setter
    def gain(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class FlowVelocityFilter:
    """
    Horizontal velocity (north, east; m/s) from the accelerometer and the optic-flow velocity.
    
    Parameters
    ----------
    params : VelocityFilterParams, default VelocityFilterParams()
    """
    def __init__(self, params: VelocityFilterParams = ...) -> None:
        ...
    def correct(self, flow_velocity_ne: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"]) -> None:
        """
        One frame with the flow velocity (north, east), m/s: the mean velocity since the last frame; the first call sets the estimate, a non-finite one is skipped.
        """
    def predict(self, acceleration_ne: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"], dt: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        One IMU step of ``dt`` s (> 0) with the horizontal acceleration (north, east), m/s^2.
        """
    def reset(self) -> None:
        """
        Forget the estimate (the next correction sets it).
        """
    @property
    def initialised(self) -> bool:
        """
        Whether a correction has set the estimate.
        """
    @property
    def velocity(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        """
        The estimate (north, east), m/s (2,).
        """
class SnapshotHeightFilter:
    """
    The 3D snapshot height filter (:ref:`model-loom`, paper eq 11-15).
    
    Height Z (m, up) and climb rate w (m/s, up), predicted from the vertical accelerometer at the
    IMU rate and corrected at the camera rate by the frame-to-frame loom and by the range from the
    snapshot scale change.
    
    Parameters
    ----------
    params : HeightFilterParams, default HeightFilterParams()
    gravity : float, default 9.80665
        The vehicle's gravity, m/s^2 (> 0).
    """
    @staticmethod
    def range_from_scale_change(z0: typing.SupportsFloat | typing.SupportsIndex, scale_change: typing.SupportsFloat | typing.SupportsIndex) -> float:
        """
        Eq 13: the height z0 / (1 + s), m, of an image scaled by (1 + s) against a snapshot taken at ``z0`` (m); ValueError for s <= -1.
        """
    def __init__(self, params: HeightFilterParams = ..., gravity: typing.SupportsFloat | typing.SupportsIndex = 9.81) -> None:
        ...
    def correct_climb_rate(self, loom_per_second: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        Eq 14 with the frame-to-frame loom, 1/s (> 0 climbing).
        """
    def correct_height(self, range: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        Eq 15 with a range measurement, m.
        """
    def predict(self, specific_force_down: typing.SupportsFloat | typing.SupportsIndex, dt: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        Eq 11-12: one IMU step of ``dt`` s with the NED-down specific force (m/s^2, -g at rest).
        """
    def reset(self, z0: typing.SupportsFloat | typing.SupportsIndex, climb_rate: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        """
        Start at the snapshot with the scale height ``z0`` (m, > 0) and ``climb_rate`` (m/s, up).
        """
    @property
    def climb_rate(self) -> float:
        """
        Climb rate estimate w, m/s (up).
        """
    @property
    def gravity(self) -> float:
        """
        The vehicle's gravity, m/s^2.
        """
    @property
    def height(self) -> float:
        """
        Height estimate Z, m (up).
        """
    @property
    def initialised(self) -> bool:
        """
        Whether reset() has started it.
        """
    @property
    def params(self) -> HeightFilterParams:
        """
        The HeightFilterParams.
        """
    @property
    def z0(self) -> float:
        """
        The snapshot height that sets the scale, m.
        """
class LoomHeightIntegrator:
    """
    Bootstrapped take-off: height integrated from frame-to-frame loom (:ref:`model-loom`).
    
    Parameters
    ----------
    initial_height : float, default 1
        The known starting height, m (> 0).
    """
    def __init__(self, initial_height: typing.SupportsFloat | typing.SupportsIndex = 1.0) -> None:
        ...
    def reset(self, initial_height: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        Start again from ``initial_height`` (m, > 0).
        """
    def update(self, loom_per_frame: typing.SupportsFloat | typing.SupportsIndex) -> float:
        """
        One frame: h <- h / (1 - L_frame); returns the new height, m. ValueError for L_frame >= 1.
        """
    @property
    def frames(self) -> int:
        """
        Frames integrated since the last reset.
        """
    @property
    def height(self) -> float:
        """
        The height estimate, m.
        """
class VisionMeasurement:
    """
    What the vision front end measured in one frame.
    
    Displacements are of image content, +columns and +rows, in px (derotated when configured);
    a quantity not measured this frame is NaN. ``VisionMeasurement()`` is the empty measurement.
    """
    def __init__(self) -> None:
        ...
    @property
    def flow_px(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        """
        Frame-to-frame flow against the last delivered frame, px per frame (2,).
        """
    @flow_px.setter
    def flow_px(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"]) -> None:
        ...
    @property
    def flow_valid(self) -> bool:
        """
        Whether flow_px is valid.
        """
    @flow_valid.setter
    def flow_valid(self, arg0: bool) -> None:
        ...
    @property
    def frame_dropped(self) -> bool:
        """
        No image this frame (a camera dropout).
        """
    @frame_dropped.setter
    def frame_dropped(self, arg0: bool) -> None:
        ...
    @property
    def loom_frame(self) -> float:
        """
        Loom per frame interval, 1/frame (> 0 climbing), where measured.
        """
    @loom_frame.setter
    def loom_frame(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def scale_change(self) -> float:
        """
        Image scale change s against the snapshot (> 0: lower than at the snapshot).
        """
    @scale_change.setter
    def scale_change(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def snapshot_correlation(self) -> float:
        """
        NCC of the snapshot registration's overlap, [-1, 1].
        """
    @snapshot_correlation.setter
    def snapshot_correlation(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def snapshot_lock(self) -> LockState:
        """
        The lock check's :class:`~snaphover.LockState`.
        """
    @snapshot_lock.setter
    def snapshot_lock(self, arg0: LockState) -> None:
        ...
    @property
    def snapshot_px(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        """
        Displacement against the snapshot, px (2,).
        """
    @snapshot_px.setter
    def snapshot_px(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"]) -> None:
        ...
    @property
    def snapshot_valid(self) -> bool:
        """
        Whether snapshot_px is valid.
        """
    @snapshot_valid.setter
    def snapshot_valid(self, arg0: bool) -> None:
        ...
class Estimate:
    """
    What the estimators make of a measurement (read-only; NaN where none).
    """
    @property
    def flow_velocity(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        """
        This frame's flow velocity (north, east), m/s (2,).
        """
    @property
    def snapshot_position(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        """
        Position (north, east) from the first snapshot point, m (2,).
        """
class ExternalEstimate:
    """
    The user's estimate the External sources use (``ClosedLoop.set_estimate``; read-only).
    """
    @property
    def climb_rate(self) -> float:
        """
        Climb rate, m/s (up).
        """
    @property
    def height(self) -> float:
        """
        Height, m.
        """
    @property
    def position_ne(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        """
        Position (north, east), m (2,).
        """
    @property
    def velocity_ne(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        """
        Velocity (north, east), m/s (2,).
        """
class FrameObservation:
    """
    What one camera frame produced (``ClosedLoop.step_frame``; read-only).
    
    The image, the frame's IMU samples, the built-in vision's measurement and estimate, and the
    truth kept apart (so that an agent can be denied it).
    """
    def __repr__(self) -> str:
        ...
    @property
    def estimate(self) -> dict:
        """
        The built-in estimators at t_k, a dict: snapshot_position (north, east, m), flow_velocity and velocity (north, east, m/s; the latter what the outer loop damps with), height (m) and climb_rate (m/s up; NaN with a truth height).
        """
    @property
    def frame(self) -> int:
        """
        The frame number k.
        """
    @property
    def image(self) -> numpy.typing.NDArray[numpy.uint8]:
        """
        The frame the vision saw, uint8 (H, W); shape (0, 0) without a camera.
        """
    @property
    def imu(self) -> dict:
        """
        The frame's dynamics-rate IMU samples over [t_k, t_k+1), a dict: accel (body, m/s^2), gyro (body, rad/s), attitude (roll, pitch, yaw, rad), each (steps_per_frame, 3), noise and bias as configured.
        """
    @property
    def status(self) -> str:
        """
        The run's status after the frame: 'running', 'ok' (the last frame) or why it stopped.
        """
    @property
    def t(self) -> float:
        """
        The frame's time t_k, s.
        """
    @property
    def truth(self) -> dict:
        """
        The true state at t_k, a dict: position (NED, m), velocity (NED, m/s), euler (rad), rates (body, rad/s).
        """
    @property
    def vision(self) -> VisionMeasurement:
        """
        The built-in front end's :class:`~snaphover.VisionMeasurement`.
        """
class HorizontalSource:
    """
    Source of the outer loop's position and velocity.
    
    ``truth``; ``vision`` (the snapshot and the optic flow); ``external`` (``ClosedLoop.set_estimate``).
    
    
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
    
    ``truth`` (the height sensor, 2D); ``snapshot`` (the 3D snapshot filter, :ref:`model-loom`);
    ``bootstrap`` (loom integration, then the 3D filter: take-off); ``external``
    (``ClosedLoop.set_estimate``).
    
    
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
    The height converting image angles to metres.
    
    ``fixed``: assumed_height, or Z0 once a vision snapshot sets it; ``estimate``: the current
    height estimate.
    
    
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
    What follows a lost snapshot (:ref:`model-snapshot`).
    
    ``hold_velocity``: position feedback pauses and every frame re-acquires against the same
    snapshot; ``resnapshot``: the frame becomes the snapshot, its offset the last trusted position
    carried on by the velocity estimate.
    
    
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
    What follows a vision loss (no valid measurement for max_vision_gap).
    
    ``stop``: the run ends; ``continue``: it flies on (the estimators on the IMU) and the final
    status reports the loss. ``continue`` is a Python keyword: use
    ``VisionLostAction.__members__["continue"]``.
    
    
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
    
    ``never`` (only events or ``take_snapshot``); ``time`` (the first frame with t >=
    snapshot_time); ``speed_below`` (the first frame with flow speed below snapshot_threshold,
    after snapshot_time); ``takeoff_complete`` (the height reference at its target for
    snapshot_delay).
    
    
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
    What an Event does with its value.
    
    ``take_snapshot`` (value ignored); ``position_feedback``, ``velocity_feedback`` (value != 0:
    on); ``horizontal_source`` (0: truth, 1: vision); ``height_target`` (a new target height, m);
    ``yaw_reference`` (rad); ``camera_dropout`` (s of dropped frames from the event's time).
    ``height_reference`` is the deprecated name of ``height_target``.
    
    
    Members:
    
      take_snapshot
    
      position_feedback
    
      velocity_feedback
    
      horizontal_source
    
      height_target : a new target height (m); the reference moves to it
    
      height_reference : deprecated: height_target
    
      yaw_reference : a new heading reference (rad)
    
      camera_dropout : seconds of dropped camera frames from the event's time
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
    A scheduled change of a run, applied at the first frame with t >= time.
    
    Parameters
    ----------
    time : float
        When, s (>= 0).
    kind : snaphover.EventKind
        What it does.
    value : float, default 0
        Its value, in the unit the kind says (see :class:`~snaphover.EventKind`).
    
    Examples
    --------
    >>> import snaphover as sh
    >>> sh.Event(2.0, sh.EventKind.height_target, 1.5)
    Event(time=2.000000, kind=EventKind.height_target, value=1.500000)
    """
    def __init__(self, time: typing.SupportsFloat | typing.SupportsIndex, kind: EventKind, value: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def kind(self) -> EventKind:
        """
        The :class:`~snaphover.EventKind`.
        """
    @kind.setter
    def kind(self, arg0: EventKind) -> None:
        ...
    @property
    def time(self) -> float:
        """
        When, s (>= 0): the first frame with t_k >= time.
        """
    @time.setter
    def time(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def value(self) -> float:
        """
        Its value (finite), in the unit of its kind.
        """
    @value.setter
    def value(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class ImuParams:
    """
    The inertial sensors: truth plus bias plus seeded white noise (standard deviation per sample).
    
    ``ClosedLoopConfig.imu``; all zeros by default (ideal sensors). :meth:`validate` raises
    ValueError naming a bad field.
    """
    def __init__(self) -> None:
        ...
    def validate(self) -> None:
        """
        Raise ValueError naming a bad field (``imu.<field>``).
        """
    @property
    def accel_bias(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Accelerometer bias, body axes, m/s^2, finite (3,).
        """
    @accel_bias.setter
    def accel_bias(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def accel_noise(self) -> float:
        """
        Accelerometer noise, m/s^2, >= 0; default 0.
        """
    @accel_noise.setter
    def accel_noise(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def attitude_bias(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Attitude bias (roll, pitch, yaw), rad, finite (3,).
        """
    @attitude_bias.setter
    def attitude_bias(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def attitude_noise(self) -> float:
        """
        Attitude noise, rad, >= 0; default 0.
        """
    @attitude_noise.setter
    def attitude_noise(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def gyro_bias(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Gyro bias (p, q, r), rad/s, finite (3,).
        """
    @gyro_bias.setter
    def gyro_bias(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def gyro_noise(self) -> float:
        """
        Gyro noise, rad/s, >= 0; default 0.
        """
    @gyro_noise.setter
    def gyro_noise(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def seed(self) -> int:
        """
        Seed of the noise, 0 to 2^64 - 1; default 0.
        """
    @seed.setter
    def seed(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class RenderSettings:
    """
    How the camera's images are rendered (``ClosedLoopConfig.render``).
    """
    def __init__(self) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def backend(self) -> str:
        """
        'auto', 'cpu', 'osmesa', 'egl' or 'egl-gpu'; '' (default): $SNAPHOVER_GL, else auto (a hardware EGL device where there is one, else cpu).
        """
    @backend.setter
    def backend(self, arg0: str) -> None:
        ...
    @property
    def threads(self) -> int:
        """
        The cpu backend's threads per frame, 1 to 64 (default 1; any count gives the same image).
        """
    @threads.setter
    def threads(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class ClosedLoopConfig:
    """
    Everything one closed-loop run needs (:ref:`model-scenarios`).
    
    Timing, vehicle and initial condition, disturbances and sensors, camera and ground, vision,
    estimation, events, references, control and divergence limits; plain data, checked as a
    whole by :meth:`validate` (and by ``ClosedLoop``), which raises ValueError naming the bad
    field. ``ClosedLoopConfig()`` holds the C++ defaults; the scenarios (``snaphover.Scenario``)
    build configurations from named settings.
    """
    def __copy__(self) -> ClosedLoopConfig:
        ...
    def __deepcopy__(self, memo: dict) -> ClosedLoopConfig:
        ...
    def __init__(self) -> None:
        ...
    def resolved_flow_field_level(self) -> int:
        """
        flow_field_level with auto (-1) resolved for this camera and flow I2A (0 for a paper-mode flow).
        """
    def telemetry_estimate(self) -> dict:
        """
        The telemetry the whole run records.
        
        Returns
        -------
        dict
            Bytes per table (``camera``, ``dynamics``, ``images``, ``states``) and their ``total``, and
            the rows of each (``camera_rows``, ...): the estimate ``max_telemetry_bytes`` is checked
            against.
        """
    def telemetry_limit(self) -> int:
        """
        The limit ``max_telemetry_bytes`` sets now.
        
        Returns
        -------
        int
            Bytes (0: no limit; for -1, half the memory available now).
        """
    def validate(self) -> None:
        """
        Check the whole configuration.
        
        Raises
        ------
        ValueError
            Naming the first bad field (``render.backend``, ``imu.gyro_noise``, ``events[2].time``, ...).
        """
    @property
    def assumed_height(self) -> float:
        """
        The fixed scale height (2D) and Z0 of the 3D snapshot, m, > 0; default 1.
        """
    @assumed_height.setter
    def assumed_height(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def camera_enabled(self) -> bool:
        """
        Render and run the vision; False: truth feedback only, the vision telemetry NaN; default True.
        """
    @camera_enabled.setter
    def camera_enabled(self, arg0: bool) -> None:
        ...
    @property
    def camera_fov(self) -> float:
        """
        Horizontal field of view, rad, 1 to 150 deg; default 60 deg.
        """
    @camera_fov.setter
    def camera_fov(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def camera_height(self) -> int:
        """
        Image height, px, >= 16; default 400.
        """
    @camera_height.setter
    def camera_height(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def camera_width(self) -> int:
        """
        Image width, px, >= 16; default 400.
        """
    @camera_width.setter
    def camera_width(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def climb_rate(self) -> float:
        """
        Rate the height reference moves at, m/s, >= 0 (0, the default: it jumps).
        """
    @climb_rate.setter
    def climb_rate(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def controller(self) -> ControllerConfig:
        """
        The gains, a :class:`~snaphover.ControllerConfig`.
        """
    @controller.setter
    def controller(self, arg0: ControllerConfig) -> None:
        ...
    @property
    def controller_trim_from_model(self) -> bool:
        """
        Set the controller's trim from the model's hover trim (ControllerTrim.from_trim); default True.
        """
    @controller_trim_from_model.setter
    def controller_trim_from_model(self, arg0: bool) -> None:
        ...
    @property
    def derotate(self) -> bool:
        """
        Subtract the IMU attitude change from flow and snapshot (not in the paper); default False.
        """
    @derotate.setter
    def derotate(self, arg0: bool) -> None:
        ...
    @property
    def dt(self) -> float:
        """
        Dynamics step, s, > 0; default 0.001.
        """
    @dt.setter
    def dt(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def duration(self) -> float:
        """
        Simulated time, s, > 0 and at most 86400; default 10.
        """
    @duration.setter
    def duration(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def events(self) -> list[Event]:
        """
        The scheduled :class:`~snaphover.Event` list (a copy: assign a new list).
        """
    @events.setter
    def events(self, arg0: collections.abc.Sequence[Event]) -> None:
        ...
    @property
    def flow(self) -> I2AParams:
        """
        I2A settings of the frame-to-frame flow (I2AParams; default the paper's).
        """
    @flow.setter
    def flow(self, arg0: I2AParams) -> None:
        ...
    @property
    def flow_field_level(self) -> int:
        """
        Vision heights: pyramid level of the frame-to-frame flow field, 0 (full resolution, the default) to flow.levels, or -1 (auto).
        """
    @flow_field_level.setter
    def flow_field_level(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def flow_similarity(self) -> bool:
        """
        Vision heights: loom from one I2A similarity fit per frame pair instead of a flow field; default False.
        """
    @flow_similarity.setter
    def flow_similarity(self, arg0: bool) -> None:
        ...
    @property
    def frame_rate(self) -> float:
        """
        Camera frames per second, > 0 and at most 1000, with 1 / (dt frame_rate) whole; default 50.
        """
    @frame_rate.setter
    def frame_rate(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def height_filter(self) -> HeightFilterParams:
        """
        The 3D snapshot height filter's HeightFilterParams.
        """
    @height_filter.setter
    def height_filter(self, arg0: HeightFilterParams) -> None:
        ...
    @property
    def height_source(self) -> HeightSource:
        """
        Source of the height loop's height, a :class:`~snaphover.HeightSource`; default truth.
        """
    @height_source.setter
    def height_source(self, arg0: HeightSource) -> None:
        ...
    @property
    def height_target(self) -> float:
        """
        Target height, m, > 0; the reference moves there from initial_height at climb_rate; default 1.
        """
    @height_target.setter
    def height_target(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def helicopter(self) -> HelicopterParams:
        """
        The vehicle, a :class:`~snaphover.HelicopterParams`.
        """
    @helicopter.setter
    def helicopter(self, arg0: HelicopterParams) -> None:
        ...
    @property
    def horizontal_source(self) -> HorizontalSource:
        """
        Source of the outer loop's position and velocity, a :class:`~snaphover.HorizontalSource`; default vision.
        """
    @horizontal_source.setter
    def horizontal_source(self, arg0: HorizontalSource) -> None:
        ...
    @property
    def imu(self) -> ImuParams:
        """
        The inertial sensors, an ImuParams.
        """
    @imu.setter
    def imu(self, arg0: ImuParams) -> None:
        ...
    @property
    def initial_height(self) -> float:
        """
        Height of the initial hover trim, m, > min_height; default 1.
        """
    @initial_height.setter
    def initial_height(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def initial_position_ne(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        """
        Initial (north, east) position, m, finite (2,); default zero.
        """
    @initial_position_ne.setter
    def initial_position_ne(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"]) -> None:
        ...
    @property
    def initial_velocity_ned(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Initial ground velocity, NED, m/s, finite (3,); default zero.
        """
    @initial_velocity_ned.setter
    def initial_velocity_ned(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def initial_yaw(self) -> float:
        """
        Heading of the initial trim, rad, finite; default 0.
        """
    @initial_yaw.setter
    def initial_yaw(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_attitude(self) -> float:
        """
        Divergence beyond this abs(roll) or abs(pitch), rad, in (0, 1.5); default 1.
        """
    @max_attitude.setter
    def max_attitude(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_distance(self) -> float:
        """
        Fly-away beyond this horizontal distance from the start, m, > 0; default 20.
        """
    @max_distance.setter
    def max_distance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_telemetry_bytes(self) -> int:
        """
        The most the recorded telemetry may take, bytes: a loop whose whole run would record more is refused when built (:class:`~snaphover.TelemetryTooLarge`); 0: no limit; -1 (default): half the memory available then (telemetry_limit()).
        """
    @max_telemetry_bytes.setter
    def max_telemetry_bytes(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_vision_gap(self) -> float:
        """
        A vision-fed loop with no valid flow or snapshot this long has lost vision, s, > 0; default 0.5.
        """
    @max_vision_gap.setter
    def max_vision_gap(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def metres_per_texel(self) -> float:
        """
        Texel size on the ground, m, > 0; default 0.002.
        """
    @metres_per_texel.setter
    def metres_per_texel(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def min_height(self) -> float:
        """
        Ground contact below this height, m, >= 0; default 0.02.
        """
    @min_height.setter
    def min_height(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def overlap_render(self) -> bool:
        """
        Render the next frame on a worker thread while the vision runs; default True.
        """
    @overlap_render.setter
    def overlap_render(self, arg0: bool) -> None:
        ...
    @property
    def position_feedback_after_snapshot(self) -> bool:
        """
        Switch position feedback on when the snapshot is taken; default True.
        """
    @position_feedback_after_snapshot.setter
    def position_feedback_after_snapshot(self, arg0: bool) -> None:
        ...
    @property
    def record_dynamics(self) -> bool:
        """
        Record the dyn_* telemetry at the dynamics rate; default True.
        """
    @record_dynamics.setter
    def record_dynamics(self, arg0: bool) -> None:
        ...
    @property
    def record_dynamics_every(self) -> int:
        """
        A dyn_* row every k-th dynamics step (steps 0, k, 2k, ...), >= 1; default 1 (every step). Nothing else of the run changes.
        """
    @record_dynamics_every.setter
    def record_dynamics_every(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def record_frames(self) -> int:
        """
        Keep the camera image of every n-th frame in the telemetry (image_t, image_frame, image_pixels), >= 0 (0, the default: none).
        """
    @record_frames.setter
    def record_frames(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def record_states(self) -> bool:
        """
        Record the full helicopter state (Helicopter.record rows) at every step; default False.
        """
    @record_states.setter
    def record_states(self, arg0: bool) -> None:
        ...
    @property
    def render(self) -> RenderSettings:
        """
        How the images are rendered, a RenderSettings (backend, threads).
        """
    @render.setter
    def render(self, arg0: RenderSettings) -> None:
        ...
    @property
    def resnapshot_px(self) -> float:
        """
        Re-take the snapshot beyond this displacement, px, >= 0 (0, the default: never).
        """
    @resnapshot_px.setter
    def resnapshot_px(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def resnapshot_scale(self) -> float:
        """
        Re-take the snapshot beyond this abs(image scale change), in [0, 1) (0, the default: never).
        """
    @resnapshot_scale.setter
    def resnapshot_scale(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def scale_mode(self) -> ScaleMode:
        """
        The height converting angles to metres, a :class:`~snaphover.ScaleMode`; default fixed.
        """
    @scale_mode.setter
    def scale_mode(self, arg0: ScaleMode) -> None:
        ...
    @property
    def snapshot(self) -> I2AParams:
        """
        I2A settings of the snapshot (I2AParams; default the paper's).
        """
    @snapshot.setter
    def snapshot(self, arg0: I2AParams) -> None:
        ...
    @property
    def snapshot_delay(self) -> float:
        """
        Time at the target height before takeoff_complete takes the snapshot, s, >= 0; default 0.5.
        """
    @snapshot_delay.setter
    def snapshot_delay(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def snapshot_lock(self) -> LockParams:
        """
        Lock check of the snapshot registration, a :class:`~snaphover.vision.LockParams`.
        """
    @snapshot_lock.setter
    def snapshot_lock(self, arg0: LockParams) -> None:
        ...
    @property
    def snapshot_lost_action(self) -> SnapshotLostAction:
        """
        What follows a lost snapshot, a :class:`~snaphover.SnapshotLostAction`; default hold_velocity.
        """
    @snapshot_lost_action.setter
    def snapshot_lost_action(self, arg0: SnapshotLostAction) -> None:
        ...
    @property
    def snapshot_threshold(self) -> float:
        """
        Flow speed below which speed_below takes the snapshot, m/s, > 0; default 0.1.
        """
    @snapshot_threshold.setter
    def snapshot_threshold(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def snapshot_time(self) -> float:
        """
        Snapshot time (trigger time; the earliest for speed_below), s, >= 0; default 3.
        """
    @snapshot_time.setter
    def snapshot_time(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def snapshot_trigger(self) -> SnapshotTrigger:
        """
        When the snapshot is taken, a :class:`~snaphover.SnapshotTrigger`; default time.
        """
    @snapshot_trigger.setter
    def snapshot_trigger(self, arg0: SnapshotTrigger) -> None:
        ...
    @property
    def steps_per_frame(self) -> int:
        """
        Dynamics steps per camera frame, 1 / (dt frame_rate).
        """
    @property
    def texture(self) -> numpy.typing.NDArray[numpy.uint8]:
        """
        Ground texture, uint8 (rows, cols) or (rows, cols, 3); needed when the camera is on.
        """
    @texture.setter
    def texture(self, arg1: typing.Any) -> None:
        ...
    @property
    def total_frames(self) -> int:
        """
        Camera frames in the run.
        """
    @property
    def use_similarity(self) -> bool:
        """
        Register the snapshot as a tracked I2A similarity (centre shift, scale, rotation); default False.
        """
    @use_similarity.setter
    def use_similarity(self, arg0: bool) -> None:
        ...
    @property
    def velocity_feedback_time(self) -> float:
        """
        Optic-flow damping on from this time, s, >= 0; default 0.
        """
    @velocity_feedback_time.setter
    def velocity_feedback_time(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def velocity_filter(self) -> VelocityFilterParams:
        """
        The IMU-aided flow velocity's VelocityFilterParams (gain 0: the raw flow velocity).
        """
    @velocity_filter.setter
    def velocity_filter(self, arg0: VelocityFilterParams) -> None:
        ...
    @property
    def vibration(self) -> VibrationParams:
        """
        The rotor vibration, a VibrationParams (frequency 0: the trim rotor speed).
        """
    @vibration.setter
    def vibration(self, arg0: VibrationParams) -> None:
        ...
    @property
    def vibration_enabled(self) -> bool:
        """
        Vibrate the camera pose as ``vibration`` says; default True.
        """
    @vibration_enabled.setter
    def vibration_enabled(self, arg0: bool) -> None:
        ...
    @property
    def vision_lost_action(self) -> VisionLostAction:
        """
        What follows a vision loss, a :class:`~snaphover.VisionLostAction`: stop (the default) or continue.
        """
    @vision_lost_action.setter
    def vision_lost_action(self, arg0: VisionLostAction) -> None:
        ...
    @property
    def wind(self) -> DrydenParams:
        """
        The turbulence, a DrydenParams (height <= 0: initial_height; span <= 0: the rotor diameter).
        """
    @wind.setter
    def wind(self, arg0: DrydenParams) -> None:
        ...
    @property
    def wind_enabled(self) -> bool:
        """
        Fly in the Dryden turbulence of ``wind``; default True.
        """
    @wind_enabled.setter
    def wind_enabled(self, arg0: bool) -> None:
        ...
    @property
    def wind_series(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]"]:
        """
        Wind added to the mean wind and the gusts, NED, m/s, finite: (0, 3) none, (1, 3) constant, or at least one row per dynamics step; set from (3,) or (n, 3), or None.
        """
    @wind_series.setter
    def wind_series(self, arg1: typing.Any) -> None:
        ...
class ClosedLoop:
    """
    The multi-rate vision-in-the-loop simulation (:ref:`model-scenarios`).
    
    Every camera frame: render the view, run the vision, update the estimators and the outer
    loop; every dynamics step in between: the IMU, the inner loops and the nonlinear helicopter in
    the wind. Construction trims the helicopter and builds the stages (GIL released). ``run`` and
    ``step_frame`` run on one thread at a time; a second call, or a command, meanwhile raises
    RuntimeError ("busy"); ``telemetry``, ``status``, ``finished``, ``diverged``, ``time`` and
    ``frame`` may be read from any thread. ``snaphover.Scenario.run`` drives one and returns a
    ``snaphover.SimResult``.
    
    Parameters
    ----------
    config : snaphover.ClosedLoopConfig
        The run (copied; validated).
    
    Raises
    ------
    ValueError
        For a bad configuration, naming the field.
    RuntimeError
        When the renderer cannot start or the vehicle has no hover trim.
    """
    def __init__(self, config: ClosedLoopConfig) -> None:
        ...
    def clear_attitude_command(self) -> None:
        """
        Back to the built-in outer loop.
        """
    def clear_controls(self) -> None:
        """
        Back to the built-in controller.
        """
    def run(self, n_frames: typing.SupportsInt | typing.SupportsIndex = -1) -> int:
        """
        Advance up to ``n_frames`` camera frames (GIL released).
        
        Parameters
        ----------
        n_frames : int, default -1
            Frames to run; -1: to the end of the duration.
        
        Returns
        -------
        int
            The number of frames run (fewer when the run stops: see ``status``).
        """
    def set_attitude_command(self, roll: typing.SupportsFloat | typing.SupportsIndex, pitch: typing.SupportsFloat | typing.SupportsIndex, yaw: typing.SupportsFloat | typing.SupportsIndex, height: typing.SupportsFloat | typing.SupportsIndex | None = None) -> None:
        """
        A user outer loop from the next frame on: roll and pitch command (rad, abs < max_attitude) and heading reference (rad), height reference (m) if given; the built-in attitude, heading and height loops fly it. Holds until replaced or cleared.
        """
    def set_controls(self, d_lon: typing.SupportsFloat | typing.SupportsIndex, d_lat: typing.SupportsFloat | typing.SupportsIndex, rotor_speed: typing.SupportsFloat | typing.SupportsIndex, tail_thrust: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        Raw servo commands from the next frame on (rad, rad, rad/s, N; within the servo limits), instead of the controller; they hold until replaced or cleared.
        """
    def set_estimate(self, position_ne: typing.Any = None, velocity_ne: typing.Any = None, height: typing.SupportsFloat | typing.SupportsIndex | None = None, climb_rate: typing.SupportsFloat | typing.SupportsIndex | None = None) -> None:
        """
        A user estimate for the external sources, used from the next frame.
        
        A part not given keeps its last value (before the first: the initial position, at rest, at
        the initial height).
        
        Parameters
        ----------
        position_ne : (2,) float, optional
            Position (north, east), m.
        velocity_ne : (2,) float, optional
            Velocity (north, east), m/s.
        height : float, optional
            Height, m (> 0).
        climb_rate : float, optional
            Climb rate, m/s (up).
        
        Raises
        ------
        ValueError
            For a bad value (nothing changes).
        """
    def set_height_target(self, height: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        A new target height, m (> 0); the reference moves to it at climb_rate.
        """
    def set_horizontal_source(self, source: HorizontalSource) -> None:
        """
        The outer loop's :class:`~snaphover.HorizontalSource` from the next frame.
        """
    def set_position_feedback(self, on: bool) -> None:
        """
        Position feedback on or off from the next frame.
        """
    def set_velocity_feedback(self, on: bool) -> None:
        """
        Optic-flow velocity damping on or off from the next frame.
        """
    def step_frame(self) -> FrameObservation:
        """
        Advance exactly one camera frame (the same telemetry as run(), bit for bit).
        
        Returns
        -------
        snaphover.FrameObservation
        
        Raises
        ------
        RuntimeError
            With the status, once the run has finished or diverged.
        """
    def take_snapshot(self) -> None:
        """
        Take the snapshot at the next frame.
        """
    def telemetry(self) -> dict:
        """
        All telemetry channels so far, consistent even while run() goes on in another thread.
        
        The arrays are read-only views of the loop's own rows (no copy), which stay valid and unchanged
        after the loop runs on or is gone.
        
        Returns
        -------
        dict
            ``{name: numpy.ndarray}``: the camera-rate channels, ``dyn_*`` at the dynamics rate (with
            ``config.record_dynamics``, every ``config.record_dynamics_every``-th step), and with
            ``config.record_frames`` the kept images: ``image_t`` (s), ``image_frame``,
            ``image_pixels`` (n, rows, cols) uint8.
        """
    @property
    def config(self) -> ClosedLoopConfig:
        """
        The run's ClosedLoopConfig.
        """
    @property
    def diverged(self) -> bool:
        """
        Whether the run stopped early (ground contact, tilt, fly-away, non-finite state, vision lost).
        """
    @property
    def dynamics_steps(self) -> int:
        """
        Dynamics steps done.
        """
    @property
    def external_estimate(self) -> ExternalEstimate:
        """
        The :class:`~snaphover.ExternalEstimate` the external sources use now.
        """
    @property
    def finished(self) -> bool:
        """
        Whether the run has ended (its duration, or a stop).
        """
    @property
    def focal_px(self) -> float:
        """
        The camera's focal length, px.
        """
    @property
    def frame(self) -> int:
        """
        Frames run so far.
        """
    @property
    def gl_info(self) -> typing.Any:
        """
        The camera's renderer: a dict of str (backend, vendor, renderer, version); None without a camera.
        """
    @property
    def has_snapshot(self) -> bool:
        """
        Whether a snapshot has been taken.
        """
    @property
    def image(self) -> numpy.typing.NDArray[numpy.uint8]:
        """
        The latest camera frame, uint8 (rows, cols); empty without a camera.
        """
    @property
    def running(self) -> bool:
        """
        True while run() or step_frame() is in progress (on any thread).
        """
    @property
    def snapshot_time(self) -> float:
        """
        When the snapshot was taken, s (NaN: not yet).
        """
    @property
    def state_history(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (rows, 20) Helicopter.record rows (config.record_states), a read-only view: the initial state, then one row per dynamics step.
        """
    @property
    def status(self) -> str:
        """
        'running', 'ok', or why the run stopped.
        """
    @property
    def time(self) -> float:
        """
        Simulated time, s.
        """
    @property
    def timing(self) -> dict:
        """
        Wall-clock split of the time spent in run(), a dict of s (render, vision, dynamics, ...) and counts.
        """
    @property
    def trim_controls(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        """
        The initial trim's controls (d_lon, d_lat, rotor_speed, tail_thrust), rad, rad, rad/s, N.
        """
    @property
    def trim_euler(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        The initial trim's (roll, pitch, yaw), rad.
        """
    @property
    def vision_losses(self) -> int:
        """
        Gaps without a valid flow or snapshot that outlasted max_vision_gap.
        """
    @property
    def vision_lost_at(self) -> float:
        """
        When the first vision loss began, s (NaN: none).
        """
    @property
    def vision_lost_time(self) -> float:
        """
        Time without a vision estimate in the losses (from each gap's last valid frame), s.
        """
def _deterministic_log(arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Any:
    """
    The portable natural logarithm used by Rng.normal (exposed for tests).
    """
def attitude_shift_px(euler: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], euler_ref: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], focal_px: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
    """
    Content shift (px, +columns, +rows) at the image centre caused by the attitude change from ``euler_ref`` to ``euler`` (rad each), focal length ``focal_px`` (px): the derotation.
    """
def available_memory() -> int:
    """
    The bytes of memory this process may still take (Linux: MemAvailable, or what is left of a container's cgroup limit if less); 0 if unknown.
    """
def derived_seed(seed: typing.SupportsInt | typing.SupportsIndex, stream: typing.SupportsInt | typing.SupportsIndex) -> int:
    """
    A component's seed from a run's seed and a stream number (one splitmix64 step).
    
    Parameters
    ----------
    seed, stream : int
        0 to 2^64 - 1.
    
    Returns
    -------
    int
    """
def dryden_psd(scales: DrydenScales, frequency_hz: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]"]:
    """
    Analytic one-sided power spectral densities of the gusts (u, v, w) per Hz.
    
    Parameters
    ----------
    scales : DrydenScales
    frequency_hz : (n,) float
        Frequencies, Hz, >= 0.
    
    Returns
    -------
    numpy.ndarray
        (n, 3), (m/s)^2/Hz, one row per frequency; the integral over [0, inf) is sigma^2.
    """
def dryden_rate_psd(scales: DrydenScales, frequency_hz: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]"]:
    """
    Analytic one-sided PSDs of the rotational gusts (p, q, r) per Hz.
    
    Parameters
    ----------
    scales : DrydenScales
    frequency_hz : (n,) float
        Frequencies, Hz, >= 0.
    
    Returns
    -------
    numpy.ndarray
        (n, 3), (rad/s)^2/Hz, one row per frequency.
    """
def dryden_scales(params: DrydenParams) -> DrydenScales:
    """
    The derived intensities, scale lengths and convection speed of ``params``.
    
    Parameters
    ----------
    params : DrydenParams
        Valid settings (a positive span).
    
    Returns
    -------
    DrydenScales
    """
def gl_backend_choices() -> list[str]:
    """
    Every backend name, a list of str: auto, cpu, osmesa, egl, egl-gpu.
    """
def gl_backends_built() -> list[str]:
    """
    The backends compiled into this build, a list of str: cpu, then osmesa and egl where found.
    """
def gl_info(backend: str = '') -> dict:
    """
    What a renderer of ``backend`` gets (one small context, made and destroyed).
    
    Parameters
    ----------
    backend : str, default ''
        A backend name, or '' for ``$SNAPHOVER_GL``, else 'auto'.
    
    Returns
    -------
    dict
        ``{"backend", "vendor", "renderer", "version"}``, str each.
    
    Raises
    ------
    ValueError
        For an unknown name.
    RuntimeError
        Naming the library to install when the backend cannot start.
    """
def height_ratio(scale_change: typing.SupportsFloat | typing.SupportsIndex) -> float:
    """
    h / h_snap = 1 / (1 + s) for a level pinhole camera (s > -1).
    """
def image_to_body(px: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 2]"], focal_px: typing.SupportsFloat | typing.SupportsIndex, height: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 2]"]:
    """
    (n, 2) content displacements (+columns, +rows, px) -> (n, 2) body (x, y) translations, m, of a level camera at ``height`` (m) with focal length ``focal_px`` (px).
    """
def image_to_ned(px: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 2]"], focal_px: typing.SupportsFloat | typing.SupportsIndex, height: typing.SupportsFloat | typing.SupportsIndex, yaw: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 2]"]:
    """
    (n, 2) content displacements (+columns, +rows, px) -> (n, 2) (north, east) translations, m, at heading ``yaw`` (rad).
    """
def loom(field: FlowField) -> float:
    """
    Loom L = Zdot/Z per frame interval of a frame-to-frame FlowField (:ref:`model-loom`); NaN if no mirror pair is valid.
    """
def mean_flow(field: FlowField) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
    """
    Mean (u, v) of the valid vectors of a FlowField, px (2,); NaN if none.
    """
def registration_correlation(ref: PreparedImage, cur: PreparedImage, fit: Similarity, level: typing.SupportsInt | typing.SupportsIndex) -> tuple[float, float]:
    """
    The lock check's numbers for one registration.
    
    Parameters
    ----------
    ref, cur : PreparedImage
    fit : Similarity
        ``cur`` mapped by this (a translation is ``Similarity(dx, dy)``).
    level : int
        Pyramid level of the check.
    
    Returns
    -------
    tuple of float
        (NCC, overlap as a fraction of the level's image); NaN if the overlap is empty or
        textureless.
    """
def resolve_gl_backend(backend: str) -> str:
    """
    The backend name a request means.
    
    Parameters
    ----------
    backend : str
        A name of :data:`~snaphover.render.GL_BACKEND_CHOICES`, or '' for ``$SNAPHOVER_GL``, else 'auto'.
    
    Returns
    -------
    str
    
    Raises
    ------
    ValueError
        For an unknown name (saying where it came from).
    """
def scale_change(field: FlowField) -> float:
    """
    Image scale change s = (u_R - u_L) / (2 d) of a snapshot-to-current FlowField (= -loom).
    """
def wrap_angle(angle: typing.SupportsFloat | typing.SupportsIndex) -> float:
    """
    An angle (rad) wrapped to [-pi, pi).
    """
CONTINUOUS_STATE_NAMES: list = ['x', 'y', 'z', 'u', 'v', 'w', 'phi', 'theta', 'psi', 'p', 'q', 'r', 'a', 'b', 'rotor_speed', 'tail_thrust']
HOVER_HEIGHT: float = 1.0
INPUT_NAMES: list = ['d_lon', 'd_lat', 'rotor_speed', 'tail_thrust']
STANDARD_GRAVITY: float = 9.81
STATE_NAMES: list = ['x', 'y', 'z', 'u', 'v', 'w', 'phi', 'theta', 'psi', 'p', 'q', 'r', 'a', 'b', 'rotor_speed', 'tail_thrust', 'servo_d_lon', 'servo_d_lat', 'servo_rotor_speed', 'servo_tail_thrust']
__version__: str = '0.2.0'
