"""A Gymnasium environment of the snapshot hover: ``snaphover/SnapshotHover-v0``.

One ``step`` is one camera frame (20 ms): the action is given to the closed loop
(``ClosedLoop.set_attitude_command`` / ``set_estimate`` / ``set_controls``) and reaches the
rotor through the 40 ms servo delay like the built-in commands (:ref:`model-actuators`); the
observation is that frame's :class:`~snaphover.FrameObservation`, reduced to the keys asked for. Needs the ``[gym]``
extra (``gymnasium``); ``import snaphover`` alone does not import it.

Options (``gymnasium.make(..., **options)``):

* ``scenario``: ``"snapshot-2d"`` (default), ``"snapshot-3d"`` or ``"takeoff"``; ``seed`` of
  ``reset`` seeds its gusts and IMU; ``overrides`` any scenario settings (dotted keys).
* ``action``: ``"attitude"`` (roll and pitch offsets from the hover trim, rad, within
  +-``max_tilt``; heading and height held at their references; body axes as everywhere: a
  positive roll banks right and accelerates the vehicle to its right, a positive pitch raises
  the nose and accelerates it backwards), ``"velocity"`` (a north/east
  velocity set-point, m/s within +-``max_speed``, flown by the built-in outer loop on its own
  velocity estimate) or ``"raw"`` (servo commands as offsets from the trim, scaled to [-1, 1];
  the resulting command is kept inside the servo limits where the trim is off-centre).
* ``observation``: a subset of ``("image", "imu", "vision", "estimate")``.
* ``image_size``: (rows, cols) of the observed image, sampled from the 400 x 400 camera frame
  (nearest pixel); the vision runs on the full frame.
* ``render_mode="rgb_array"``: ``render()`` returns the camera's RGB view of the frame.

Reward: minus the distance (m) of the body from the hover point (the start's north/east and the
height target), minus ``action_penalty`` times the squared norm of the normalised action.
``terminated`` when the run diverges (ground contact, tilt, fly-away); ``truncated`` at the
scenario's duration. Missing measurements (NaN) appear as 0 with their validity flag 0.

Examples
--------
>>> import gymnasium
>>> import numpy as np
>>> import snaphover.gym
>>> env = gymnasium.make("snaphover/SnapshotHover-v0", action="attitude", overrides={"duration": 1.0})
>>> observation, info = env.reset(seed=0)
>>> sorted(observation), info
(['estimate', 'image', 'imu', 'vision'], {'t': 0.0, 'status': 'running', 'seed': 0})
>>> steps = 0
>>> while True:
...     observation, reward, terminated, truncated, info = env.step(np.zeros(2, np.float32))
...     steps += 1
...     if terminated or truncated:
...         break
>>> steps, truncated, info["t"]
(49, True, 0.98)
>>> env.close()
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, Dict, Mapping, Optional, Sequence, Tuple, cast

import gymnasium
import numpy as np
import numpy.typing as npt
from gymnasium import spaces

from . import _core, scenarios

if TYPE_CHECKING:
    from .settings import Scenario

__all__ = ["SnapshotHoverEnv", "ENV_ID", "register_envs"]

#: The environment's Gymnasium id (registered by :func:`register_envs` when this module is
#: imported).
ENV_ID = "snaphover/SnapshotHover-v0"
OBSERVATION_KEYS = ("image", "imu", "vision", "estimate")
ACTIONS = ("attitude", "velocity", "raw")


def _finite(values: npt.ArrayLike, n: int) -> Tuple[np.ndarray, np.ndarray]:
    """(values with NaN as 0, 1 where finite) as float32."""
    v = np.asarray(values, dtype=float).reshape(n)
    ok = np.isfinite(v)
    return np.where(ok, v, 0.0).astype(np.float32), ok.astype(np.float32)


class SnapshotHoverEnv(gymnasium.Env):
    """Hover over a rendered ground by vision: a scenario's closed loop, one camera frame a step.

    The module docstring describes the actions, observations and reward; make one with
    ``gymnasium.make(ENV_ID, **options)`` (:data:`ENV_ID`) or directly.

    Parameters
    ----------
    scenario : str, optional
        ``"snapshot-2d"`` (default), ``"snapshot-3d"`` or ``"takeoff"``
        (:mod:`snaphover.scenarios`).
    action : str, optional
        ``"attitude"`` (default): roll and pitch offsets from the hover trim, +-``max_tilt``
        at +-1; ``"velocity"``: a north/east velocity set-point, +-``max_speed`` at +-1,
        flown by the built-in outer loop; ``"raw"``: the four servo commands as offsets from
        the trim, scaled to [-1, 1].
    observation : sequence of str, optional
        A non-empty subset of ``("image", "imu", "vision", "estimate")`` (default: all).
    image_size : (int, int), optional
        Rows and columns of the observed image, each in [1, 4096] (default (64, 64)),
        sampled from the camera frame (nearest pixel).
    overrides : mapping of str to object, optional
        Settings of the scenario by dotted key (:meth:`Scenario.set
        <snaphover.settings.Scenario.set>`), e.g. ``{"duration": 5.0, "w20": 0.0}``.
    max_tilt : float, optional
        rad, > 0: the attitude offset of a unit action (default 0.15).
    max_speed : float, optional
        m/s, > 0: the velocity set-point of a unit action (default 1.0).
    action_penalty : float, optional
        >= 0: the reward's weight on the action's squared norm (default 0.01).
    render_mode : {None, "rgb_array"}, optional
        ``"rgb_array"``: :meth:`render` returns the camera's RGB view.

    Attributes
    ----------
    observation_space : gymnasium.spaces.Dict
        ``image`` (rows, cols) uint8; ``imu`` (steps per frame, 9) float32: accelerometer
        (m/s^2), gyro (rad/s) and attitude (rad) of each dynamics step; ``vision`` (10,)
        float32: flow (px/frame, 2), snapshot displacement (px, 2), loom (1/frame), scale
        change, then the validity flags of flow, snapshot, loom and scale change;
        ``estimate`` (10,) float32: snapshot position (m, 2), velocity (m/s, 2), height (m),
        climb rate (m/s), then the validity flags of the four.
    action_space : gymnasium.spaces.Box
        [-1, 1]^2 (``"attitude"``, ``"velocity"``) or [-1, 1]^4 (``"raw"``), float32.

    Raises
    ------
    ValueError
        If an option is not one of its choices or out of its range, or a setting in
        ``overrides`` is wrong.
    """

    #: Gymnasium's description of the environment: the render modes and the frame rate (Hz).
    metadata = {"render_modes": ["rgb_array"], "render_fps": 50}

    def __init__(self, scenario: str = "snapshot-2d", action: str = "attitude",
                 observation: Sequence[str] = OBSERVATION_KEYS, image_size: Tuple[int, int] = (64, 64),
                 overrides: Optional[Mapping[str, Any]] = None, max_tilt: float = 0.15, max_speed: float = 1.0,
                 action_penalty: float = 0.01, render_mode: Optional[str] = None) -> None:
        if scenario not in scenarios.SCENARIOS:
            raise ValueError(f"scenario must be one of {sorted(scenarios.SCENARIOS)}, got {scenario!r}")
        if action not in ACTIONS:
            raise ValueError(f"action must be one of {ACTIONS}, got {action!r}")
        observation = tuple(observation)
        unknown = set(observation) - set(OBSERVATION_KEYS)
        if unknown or not observation:
            raise ValueError(f"observation must be a non-empty subset of {OBSERVATION_KEYS}, got {observation!r}")
        rows, cols = (int(image_size[0]), int(image_size[1]))
        if not (1 <= rows <= 4096 and 1 <= cols <= 4096):
            raise ValueError(f"image_size must be two sizes in [1, 4096], got {image_size!r}")
        for name, value in (("max_tilt", max_tilt), ("max_speed", max_speed)):
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be positive and finite, got {value!r}")
        if not (math.isfinite(action_penalty) and action_penalty >= 0):
            raise ValueError(f"action_penalty must be non-negative and finite, got {action_penalty!r}")
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        self.scenario_name, self.action_kind, self.observation_keys = scenario, action, observation
        self.image_size = (rows, cols)
        self.overrides = dict(overrides or {})
        self.max_tilt, self.max_speed, self.action_penalty = float(max_tilt), float(max_speed), float(action_penalty)
        self.render_mode = render_mode

        probe = self._scenario(0)
        config = probe.config
        self._steps_per_frame = int(config.steps_per_frame)
        self._height_target = config.height_target
        self._start_ne = np.asarray(config.initial_position_ne, dtype=float)
        parts: Dict[str, spaces.Space[Any]] = {}
        if "image" in observation:
            parts["image"] = spaces.Box(0, 255, (rows, cols), np.uint8)
        if "imu" in observation:  # accel (3), gyro (3), attitude (3) per dynamics step
            parts["imu"] = spaces.Box(-np.inf, np.inf, (self._steps_per_frame, 9), np.float32)
        if "vision" in observation:  # flow px (2), snapshot px (2), loom /frame, scale change, 4 flags
            parts["vision"] = spaces.Box(-np.inf, np.inf, (10,), np.float32)
        if "estimate" in observation:  # snapshot position (2), velocity (2), height, climb rate, 4 flags
            parts["estimate"] = spaces.Box(-np.inf, np.inf, (10,), np.float32)
        self.observation_space = spaces.Dict(parts)
        self.action_space = spaces.Box(-1.0, 1.0, (4,) if action == "raw" else (2,), np.float32)
        self._loop: Optional[_core.ClosedLoop] = None
        self._last: Optional[_core.FrameObservation] = None
        self._renderer: Optional[_core.Renderer] = None

    # -- Gymnasium API -----------------------------------------------------------------------
    def reset(self, *, seed: Optional[int] = None,
              options: Optional[Dict[str, Any]] = None) -> Tuple[Dict[str, np.ndarray], Dict[str, Any]]:
        """Start an episode: a new closed loop of the scenario, run for its first frame.

        Parameters
        ----------
        seed : int, optional
            The run's seed, in [0, 2**64): its gusts and IMU noise; the same seed gives the
            same episode bit for bit. Without one, the environment's generator draws it.
        options : dict, optional
            Unused.

        Returns
        -------
        observation : dict of str to ndarray
            The first frame's observation.
        info : dict
            ``t`` (s), the loop's ``status`` and the run's ``seed``.

        Raises
        ------
        ValueError
            If ``seed`` is out of range or the scenario's settings are wrong.
        """
        super().reset(seed=seed)
        run_seed = int(self.np_random.integers(0, 2**31 - 1)) if seed is None else int(seed)
        scenario = self._scenario(run_seed)
        if self.action_kind == "velocity":
            scenario.set("horizontal_source", "external")
        self._loop = scenario.build()
        self._trim = np.asarray(self._loop.trim_controls, dtype=float)
        self._trim_euler = np.asarray(self._loop.trim_euler, dtype=float)
        if self.action_kind == "velocity":
            self._loop.set_position_feedback(False)
        self._last = self._loop.step_frame()
        return self._observation(self._last), {"t": self._last.t, "status": self._last.status, "seed": run_seed}

    def step(self, action: npt.ArrayLike) -> Tuple[Dict[str, np.ndarray], float, bool, bool, Dict[str, Any]]:
        """Apply an action from this frame on, and run one camera frame (20 ms).

        Parameters
        ----------
        action : array_like
            In the action space: [-1, 1] per component (the module docstring says what each
            kind means).

        Returns
        -------
        observation : dict of str to ndarray
            The new frame's observation.
        reward : float
            Minus the body's distance (m) from the hover point, minus ``action_penalty``
            times the action's squared norm.
        terminated : bool
            The run diverged (ground contact, tilt, fly-away).
        truncated : bool
            The run reached the scenario's duration.
        info : dict
            ``t`` (s) and the loop's ``status``.

        Raises
        ------
        ValueError
            If the action is not finite or lies outside [-1, 1] (wrap the environment in
            ``gymnasium.wrappers.ClipAction`` to clip it).
        RuntimeError
            Before :meth:`reset`.
        """
        if self._loop is None:
            raise RuntimeError("call reset() before step()")
        a = np.asarray(action, dtype=float).reshape(self.action_space.shape)
        if not np.all(np.isfinite(a)):
            raise ValueError(f"action must be finite, got {a!r}")
        if np.any(np.abs(a) > 1.0):
            raise ValueError(f"action must lie in the action space [-1, 1], got {a!r} "
                             "(wrap the env in gymnasium.wrappers.ClipAction to clip it)")
        self._apply(a)
        self._last = self._loop.step_frame()
        truth = self._last.truth
        offset = np.array([truth["position"][0] - self._start_ne[0], truth["position"][1] - self._start_ne[1],
                           -truth["position"][2] - self._height_target])
        reward = -float(np.linalg.norm(offset)) - self.action_penalty * float(a @ a)
        terminated = bool(self._loop.diverged)
        truncated = bool(self._loop.finished and not terminated)
        info = {"t": self._last.t, "status": self._last.status}
        return self._observation(self._last), reward, terminated, truncated, info

    def render(self) -> Optional[np.ndarray]:
        """The camera's RGB view of the current frame (with ``render_mode="rgb_array"``).

        Drawn with the scenario's renderer settings (``render.backend``, by default
        ``$SNAPHOVER_GL``, else auto: :mod:`snaphover.settings`).

        Returns
        -------
        ndarray or None
            (rows, cols, 3) uint8 at the camera's full size; None without
            ``render_mode="rgb_array"`` or before :meth:`reset`.

        Examples
        --------
        >>> import gymnasium
        >>> import snaphover.gym
        >>> env = gymnasium.make("snaphover/SnapshotHover-v0", render_mode="rgb_array", overrides={"duration": 1.0})
        >>> _ = env.reset(seed=1)
        >>> env.render().shape
        (400, 400, 3)
        """
        if self.render_mode != "rgb_array" or self._loop is None:
            return None
        if self._renderer is None:
            c = self._loop.config
            camera = _core.Camera(c.camera_width, c.camera_height, c.camera_fov)
            ground = _core.Ground.from_image(np.asarray(c.texture), metres_per_texel=c.metres_per_texel)
            # The loop's renderer settings (render.backend, render.threads), so that the view is
            # drawn by the backend that drew the vision's images.
            self._renderer = _core.Renderer(camera, ground, backend=c.render.backend, threads=c.render.threads)
        tel = self._loop.telemetry()
        k = cast(_core.FrameObservation, self._last).frame  # reset() set it with the loop
        return self._renderer.render(tel["camera_position"][k], tel["euler"][k], rgb=True)

    def close(self) -> None:
        """Release the closed loop and the renderer (the environment can be reset again)."""
        self._loop = None
        self._renderer = None

    # -- internals ---------------------------------------------------------------------------
    def _scenario(self, seed: int) -> Scenario:
        return scenarios.get(self.scenario_name, seed=seed, overrides=self.overrides)

    def _apply(self, a: np.ndarray) -> None:
        loop = cast(_core.ClosedLoop, self._loop)  # step() checked it
        if self.action_kind == "attitude":
            roll, pitch = self._trim_euler[0] + self.max_tilt * a[0], self._trim_euler[1] + self.max_tilt * a[1]
            loop.set_attitude_command(roll, pitch, float(self._trim_euler[2]), self._height_target)
        elif self.action_kind == "velocity":
            # The built-in outer loop damps the velocity it is given: give it the estimate's
            # difference from the set-point (position feedback off), and it flies the set-point.
            estimate = cast(_core.FrameObservation, self._last).estimate["velocity"]  # set with the loop
            velocity = np.where(np.isfinite(estimate), estimate, 0.0) - self.max_speed * a
            loop.set_estimate(velocity_ne=velocity)
        else:
            p = loop.config.helicopter
            scale = np.array([p.cyclic_limit, p.cyclic_limit, 0.2 * self._trim[2], p.tail_thrust_limit])
            u = self._trim + 0.5 * scale * a
            u[2] = min(max(u[2], p.rotor_speed_min), p.rotor_speed_max)
            u[:2] = np.clip(u[:2], -p.cyclic_limit, p.cyclic_limit)
            u[3] = min(max(u[3], -p.tail_thrust_limit), p.tail_thrust_limit)
            loop.set_controls(*u)

    def _observation(self, o: "_core.FrameObservation") -> Dict[str, np.ndarray]:
        out: Dict[str, np.ndarray] = {}
        if "image" in self.observation_keys:
            image = o.image
            rows, cols = self.image_size
            r = (np.arange(rows) * image.shape[0]) // rows
            c = (np.arange(cols) * image.shape[1]) // cols
            out["image"] = np.ascontiguousarray(image[np.ix_(r, c)])
        if "imu" in self.observation_keys:
            imu = o.imu
            out["imu"] = np.hstack([imu["accel"], imu["gyro"], imu["attitude"]]).astype(np.float32)
        if "vision" in self.observation_keys:
            v = o.vision
            values, ok = _finite([*v.flow_px, *v.snapshot_px, v.loom_frame, v.scale_change], 6)
            flags = np.array([v.flow_valid, v.snapshot_valid, ok[4], ok[5]], dtype=np.float32)
            out["vision"] = np.concatenate([values, flags])
        if "estimate" in self.observation_keys:
            e = o.estimate
            values, ok = _finite([*e["snapshot_position"], *e["velocity"], e["height"], e["climb_rate"]], 6)
            flags = np.array([ok[0] * ok[1], ok[2] * ok[3], ok[4], ok[5]], dtype=np.float32)
            out["estimate"] = np.concatenate([values, flags])
        return out


def register_envs() -> None:
    """Register :data:`ENV_ID` with Gymnasium (again: nothing happens).

    Importing this module calls it; Gymnasium 0.29 also calls it through the package's
    ``gymnasium.envs`` entry point.
    """
    if ENV_ID not in gymnasium.registry:
        gymnasium.register(id=ENV_ID, entry_point="snaphover.gym:SnapshotHoverEnv", max_episode_steps=None)


register_envs()
