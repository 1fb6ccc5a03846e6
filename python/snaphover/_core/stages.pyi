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
    @property
    def accel(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def euler(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def rates(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
class ImuModel:
    """
    Truth plus bias plus seeded white noise.
    """
    def __init__(self, params: snaphover._core.ImuParams) -> None:
        ...
    def sample(self, euler: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], rates: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], specific_force: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> ImuSample:
        ...
class Mission:
    """
    Events, triggers, references and feedback modes of a run.
    """
    def __init__(self, config: snaphover._core.ClosedLoopConfig, on_position_feedback: collections.abc.Callable[[bool], None] = None) -> None:
        ...
    def begin_frame(self, t: typing.SupportsFloat | typing.SupportsIndex, has_snapshot: bool, flow_valid: bool, flow_velocity: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"]) -> bool:
        """
        Fires what is due at t; True when the snapshot must be taken in this frame.
        """
    def request_snapshot(self) -> None:
        ...
    def set_height_target(self, height: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    def snapshot_taken(self) -> None:
        ...
    def step_reference(self, t: typing.SupportsFloat | typing.SupportsIndex, dt: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def frame_dropped(self) -> bool:
        ...
    @property
    def height_reference(self) -> float:
        ...
    @property
    def horizontal_source(self) -> snaphover._core.HorizontalSource:
        ...
    @property
    def position_feedback(self) -> bool:
        ...
    @property
    def velocity_feedback(self) -> bool:
        ...
    @property
    def yaw_reference(self) -> float:
        ...
class Estimation:
    """
    The closed loop's estimators, px to m, and the re-take rule.
    """
    def __init__(self, config: snaphover._core.ClosedLoopConfig, focal_px: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    def correct(self, measurement: snaphover._core.VisionMeasurement, euler: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], has_snapshot: bool, true_height: typing.SupportsFloat | typing.SupportsIndex, t: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    def retake_due(self, measurement: snaphover._core.VisionMeasurement, has_snapshot: bool) -> str:
        """
        'none', 'displaced' or 'lost'
        """
    def snapshot_taken(self, t: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def estimate(self) -> snaphover._core.Estimate:
        ...
    @property
    def height(self) -> float:
        ...
    @property
    def velocity(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        ...
class WindSchedule:
    """
    The winds of every dynamics step, drawn frame by frame in order.
    """
    def __init__(self, config: snaphover._core.ClosedLoopConfig, frames_kept: typing.SupportsInt | typing.SupportsIndex = 1, convection_lag: typing.SupportsInt | typing.SupportsIndex = -1) -> None:
        ...
    def convection_speed(self, k: typing.SupportsInt | typing.SupportsIndex) -> float:
        """
        the convection speed (m/s) of a kept frame's gusts (NaN: none)
        """
    def draw_until(self, frame_end: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def frame(self, k: typing.SupportsInt | typing.SupportsIndex) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]]:
        """
        the steps_per_frame winds (NED m/s) of a drawn frame still kept
        """
    def record_airspeed(self, k: typing.SupportsInt | typing.SupportsIndex, airspeed: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        the airspeed (m/s) at the start of frame k, in frame order
        """
def check_render_ahead(lookahead: typing.SupportsInt | typing.SupportsIndex, delay_steps: typing.SupportsInt | typing.SupportsIndex, steps_per_frame: typing.SupportsInt | typing.SupportsIndex) -> None:
    """
    the render-ahead invariant: raises unless lookahead >= 1 and lookahead * steps_per_frame <= delay_steps
    """
def render_lookahead_frames(delay_steps: typing.SupportsInt | typing.SupportsIndex, steps_per_frame: typing.SupportsInt | typing.SupportsIndex, max_frames: typing.SupportsInt | typing.SupportsIndex) -> int:
    """
    frames the servo delay lets the loop render ahead
    """
