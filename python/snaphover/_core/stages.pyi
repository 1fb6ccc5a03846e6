"""
The closed loop's stages, one at a time (cpp/sim/).
"""
from __future__ import annotations
import collections.abc
import numpy
import numpy.typing
import snaphover._core
from snaphover._core import Estimate
from snaphover._core import VisionMeasurement
import typing
__all__: list[str] = ['Estimate', 'Estimation', 'ImuModel', 'ImuSample', 'Mission', 'VisionMeasurement', 'WindSchedule', 'check_render_ahead', 'render_lookahead_frames']
class ImuSample:
    """
    One IMU sample (read-only).
    """
    @property
    def accel(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Specific force, body axes, m/s^2 (3,).
        """
    @property
    def euler(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Attitude (roll, pitch, yaw), 3-2-1, rad (3,).
        """
    @property
    def rates(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Gyro rates (p, q, r), body axes, rad/s (3,).
        """
class ImuModel:
    """
    The IMU: truth plus bias plus seeded white noise.
    
    Parameters
    ----------
    params : snaphover._core.ImuParams
    """
    def __init__(self, params: snaphover._core.ImuParams) -> None:
        ...
    def sample(self, euler: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], rates: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], specific_force: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> ImuSample:
        """
        One ImuSample of the true attitude (rad), body rates (rad/s) and specific force (body, m/s^2).
        """
class Mission:
    """
    Events, triggers, references and feedback modes of a run.
    
    Parameters
    ----------
    config : snaphover.ClosedLoopConfig
        The run (copied; validated).
    on_position_feedback : callable, optional
        Called with True or False when position feedback is switched.
    """
    def __init__(self, config: snaphover._core.ClosedLoopConfig, on_position_feedback: collections.abc.Callable[[bool], None] = None) -> None:
        ...
    def begin_frame(self, t: typing.SupportsFloat | typing.SupportsIndex, has_snapshot: bool, flow_valid: bool, flow_velocity: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"]) -> bool:
        """
        Fire what is due at ``t`` (s), given whether there is a snapshot and this frame's flow (valid flag, velocity (north, east) in m/s); returns True when the snapshot must be taken in this frame.
        """
    def request_snapshot(self) -> None:
        """
        Take the snapshot at the next frame.
        """
    def set_height_target(self, height: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        A new target height, m (> 0).
        """
    def snapshot_taken(self) -> None:
        """
        Tell it the snapshot was taken.
        """
    def step_reference(self, t: typing.SupportsFloat | typing.SupportsIndex, dt: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        Move the height reference over one step of ``dt`` s at time ``t`` (s).
        """
    @property
    def frame_dropped(self) -> bool:
        """
        Whether this frame is in a camera dropout.
        """
    @property
    def height_reference(self) -> float:
        """
        The height reference now, m.
        """
    @property
    def horizontal_source(self) -> snaphover._core.HorizontalSource:
        """
        The outer loop's HorizontalSource now.
        """
    @property
    def position_feedback(self) -> bool:
        """
        Whether position feedback is on.
        """
    @property
    def velocity_feedback(self) -> bool:
        """
        Whether optic-flow damping is on.
        """
    @property
    def yaw_reference(self) -> float:
        """
        The heading reference now, rad.
        """
class Estimation:
    """
    The closed loop's estimators, px to m, and the re-take rule.
    
    Parameters
    ----------
    config : snaphover.ClosedLoopConfig
        The run (copied; validated).
    focal_px : float
        The camera's focal length, px (> 0).
    """
    def __init__(self, config: snaphover._core.ClosedLoopConfig, focal_px: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    def correct(self, measurement: snaphover._core.VisionMeasurement, euler: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], has_snapshot: bool, true_height: typing.SupportsFloat | typing.SupportsIndex, t: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        Correct the estimators with one frame's VisionMeasurement, the attitude (rad), whether there is a snapshot, the true height (m; truth height source) and the time (s).
        """
    def retake_due(self, measurement: snaphover._core.VisionMeasurement, has_snapshot: bool) -> str:
        """
        Whether the snapshot must be re-taken after this measurement: 'none', 'displaced' or 'lost'.
        """
    def snapshot_taken(self, t: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        Tell it the snapshot was taken at ``t`` (s).
        """
    @property
    def estimate(self) -> snaphover._core.Estimate:
        """
        The current Estimate (north, east; m and m/s).
        """
    @property
    def height(self) -> float:
        """
        The height estimate, m.
        """
    @property
    def velocity(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        """
        The velocity the outer loop damps with (north, east), m/s.
        """
class WindSchedule:
    """
    The winds of every dynamics step, drawn frame by frame in order.
    
    Parameters
    ----------
    config : snaphover.ClosedLoopConfig
        The run (copied; validated).
    frames_kept : int, default 1
        How many drawn frames are kept for :meth:`frame`.
    convection_lag : int, default -1
        Frames between a recorded airspeed and the gusts it convects, >= frames_kept - 1 (-1:
        frames_kept - 1).
    """
    def __init__(self, config: snaphover._core.ClosedLoopConfig, frames_kept: typing.SupportsInt | typing.SupportsIndex = 1, convection_lag: typing.SupportsInt | typing.SupportsIndex = -1) -> None:
        ...
    def convection_speed(self, k: typing.SupportsInt | typing.SupportsIndex) -> float:
        """
        The convection speed (m/s) of kept frame ``k``'s gusts (NaN: none).
        """
    def draw_until(self, frame_end: typing.SupportsInt | typing.SupportsIndex) -> None:
        """
        Draw the winds of every frame before ``frame_end``.
        """
    def frame(self, k: typing.SupportsInt | typing.SupportsIndex) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]]:
        """
        The steps_per_frame winds (NED, m/s), (steps_per_frame, 3), of drawn frame ``k`` still kept.
        """
    def record_airspeed(self, k: typing.SupportsInt | typing.SupportsIndex, airspeed: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        Record the airspeed (m/s) at the start of frame ``k``, in frame order.
        """
def check_render_ahead(lookahead: typing.SupportsInt | typing.SupportsIndex, delay_steps: typing.SupportsInt | typing.SupportsIndex, steps_per_frame: typing.SupportsInt | typing.SupportsIndex) -> None:
    """
    The render-ahead invariant: raises ValueError unless lookahead >= 1 and lookahead * steps_per_frame <= delay_steps.
    """
def render_lookahead_frames(delay_steps: typing.SupportsInt | typing.SupportsIndex, steps_per_frame: typing.SupportsInt | typing.SupportsIndex, max_frames: typing.SupportsInt | typing.SupportsIndex) -> int:
    """
    The frames the servo delay (``delay_steps`` dynamics steps) lets the loop render ahead, at most ``max_frames``.
    """
