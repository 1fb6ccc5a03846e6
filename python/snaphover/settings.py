"""The settings language of a scenario, and the :class:`Scenario` that speaks it.

A :class:`Scenario` holds a name, a seed and a :class:`~snaphover.ClosedLoopConfig`, takes its
settings by keyword, by dotted key or on the config directly, writes them back as JSON
(:meth:`Scenario.settings`) and runs them (:meth:`Scenario.run`). The scenario library (the
paper's experiments and their gains) is :mod:`snaphover.scenarios`.

Keys are attribute paths into the config (``wind.w20``, ``height_filter.alpha``,
``flow.prefilter``; in keywords ``__`` stands for ``.``), plus these shortcuts:

``seed``
    the run's seed, an integer in [0, 2**64).
``w20``
    ``wind.w20``, the Dryden turbulence's wind speed at 20 ft (m/s, >= 0).
``alpha``, ``beta``
    ``height_filter.alpha`` and ``height_filter.beta``, the 3D height filter's gains
    (:ref:`model-loom`).
``mean_wind``
    ``wind.mean_wind_ned``, the steady wind (m/s, NED).
``texture``
    the ground: an image file's path, or a (rows, cols) uint8 array.
``resolution``
    a square camera of this many pixels a side.
``fov_deg``
    ``camera_fov`` in degrees.
``i2a_mode``, ``flow.mode``, ``snapshot.mode``
    ``"paper"`` (the paper's single I2A step) or ``"accurate"`` (coarse to fine) for both the
    frame-to-frame flow and the snapshot, or for one of them (:ref:`model-i2a`).
``gains``
    the controller: a :class:`~snaphover.ControllerConfig`, the path of a JSON file of one,
    or a dict of one.
``render.backend``
    the renderer: ``"auto"``, ``"cpu"``, ``"osmesa"``, ``"egl"`` or ``"egl-gpu"``; ``""``,
    the default, takes ``$SNAPHOVER_GL``, else auto (a hardware EGL device where there is
    one, else cpu; :ref:`model-camera`).
``render.threads``
    the cpu backend's threads per frame (default 1).
``record_frames``
    keep every n-th camera image in the result (0, the default: none).
``conditions``
    ``"baseline"`` (the model as it ships, the default) or ``"paper"`` (the gust conditions
    under which this model gives the paper's gust swings, an inference about the paper's
    unpublished model); see :data:`CONDITIONS`.

Enumerations take their names as strings (``height_source="snapshot"``,
``vision_lost_action="continue"``). A real setting takes an int or a float, never a bool
(``duration=True`` is refused); a count or size takes an integer only (``flow.patch=2.5`` is
refused, not truncated); a switch takes a bool (or 0 / 1). Every mistake raises
``ValueError`` naming the key.

Examples
--------
>>> import snaphover as sh
>>> s = sh.scenarios.snapshot_2d(duration=1.0, w20=3.0)
>>> s.set("controller.x.kp", 0.5).set("snapshot.patch", 96).set("i2a_mode", "accurate")
Scenario('snapshot-2d', seed=0, duration=1.0 s, frames=50)
>>> s.config.wind.w20, s.config.controller.x.kp
(3.0, 0.5)
>>> s.set("wind.w2O", 1.0)
Traceback (most recent call last):
...
ValueError: unknown setting 'wind.w2O'
"""
from __future__ import annotations

import copy
import math
import pathlib
from typing import Any, Callable, Dict, Mapping, Optional, Union

import numpy as np

from . import _checks, _core
from .results import SimResult

__all__ = ["Scenario", "result_from_loop", "check_seed", "derived_seed", "MAX_SEED", "CONDITIONS",
           "conditions_settings"]

#: The largest seed, 2**64 - 1: seeds are unsigned 64-bit integers (:func:`check_seed`).
MAX_SEED = _checks.MAX_SEED
check_seed = _checks.seed


def derived_seed(seed: int, stream: int) -> int:
    """A component's seed, derived from the run's seed (SplitMix64 of seed and stream).

    Every (seed, stream) pair in [0, 2**64) x [0, 2**64) gives its own seed, none of them
    another run's (``seed + k`` would wrap at 2**64 and collide). A scenario seeds its gusts
    with the run's seed and its IMU with stream 1.

    Parameters
    ----------
    seed : int
        The run's seed, in [0, 2**64).
    stream : int
        The component's stream number, in [0, 2**64).

    Returns
    -------
    int
        The component's seed, in [0, 2**64).

    Raises
    ------
    ValueError
        If ``seed`` or ``stream`` is not an integer in [0, 2**64).

    Examples
    --------
    >>> from snaphover.settings import derived_seed
    >>> derived_seed(7, 1) == derived_seed(7, 1) != derived_seed(8, 1)
    True
    """
    return int(_core.derived_seed(check_seed(seed), check_seed(stream)))


#: Named sets of conditions for ``Scenario.set("conditions", name)``
#: (:func:`conditions_settings` gives their settings):
#:
#: * ``"baseline"``: the model as it ships (changes nothing; the default; ``"spec"``, its
#:   former name, still works for one release with a DeprecationWarning);
#: * ``"paper"``: gusts convected at the vehicle's airspeed (floor 0.5 m/s), no vertical gust
#:   through the rotor disc, no delay on the rotor-speed and tail channels, and the height and
#:   yaw loops retuned by ITAE for that vehicle: the combination under which the 2D run's gust
#:   swings come out as the paper's (:doc:`/results/paper_gusts`; the package's
#:   ``data/paper_conditions.json``, written by ``scripts/paper_gusts.py``). An inference
#:   about the paper's unpublished model, not a statement of it (:ref:`model-scenarios`).
CONDITIONS = ("baseline", "paper")
PAPER_CONDITIONS_FILE = "paper_conditions.json"


def conditions_settings(name: str) -> Dict[str, Any]:
    """The settings a named set of :data:`CONDITIONS` applies, as dotted keys.

    Parameters
    ----------
    name : str
        One of :data:`CONDITIONS`.

    Returns
    -------
    dict of str to object
        ``{dotted key: value}`` for :meth:`Scenario.set` (empty for ``"baseline"``).

    Raises
    ------
    ValueError
        If ``name`` is not one of :data:`CONDITIONS`.

    Examples
    --------
    >>> from snaphover.settings import conditions_settings
    >>> conditions_settings("baseline")
    {}
    >>> conditions_settings("paper")["wind.convection"]
    'airspeed'
    """
    if name == "spec":
        import warnings

        warnings.warn('conditions "spec" is renamed "baseline"; the old name will be removed',
                      DeprecationWarning, stacklevel=2)
        name = "baseline"
    if name not in CONDITIONS:
        raise ValueError(f"conditions must be one of {list(CONDITIONS)}, got {name!r}")
    if name == "baseline":
        return {}
    import json
    from importlib import resources

    text = resources.files("snaphover").joinpath("data", PAPER_CONDITIONS_FILE).read_text(encoding="utf-8")
    return dict(json.loads(text)["settings"])


# The shortcuts' and every field's unit, range and meaning for the docs' table of settings: _setting_info.py.
_ALIASES = {
    "w20": "wind.w20",
    "mean_wind": "wind.mean_wind_ned",
    "alpha": "height_filter.alpha",
    "beta": "height_filter.beta",
}


def _default_texture(metres_per_texel: float) -> np.ndarray:
    from .render import default_texture_path

    return _load_texture(default_texture_path(), metres_per_texel)


def _load_texture(path: Union[str, pathlib.Path],
                  metres_per_texel: float = _core.Ground.DEFAULT_METRES_PER_TEXEL) -> np.ndarray:
    path = pathlib.Path(path)
    if not path.is_file():
        raise ValueError(f"texture file {str(path)!r} does not exist")
    return np.asarray(_core.Ground.from_image(str(path), metres_per_texel=metres_per_texel).texture)


def _parse_value(text: str) -> Any:
    """A command-line value: a Python literal if it parses as one, else the string."""
    import ast

    try:
        return ast.literal_eval(text)
    except (ValueError, SyntaxError):
        lowered = text.strip().lower()
        if lowered in ("true", "false"):
            return lowered == "true"
        return text


def _jsonable(value: Any, depth: int = 0) -> Any:
    if isinstance(value, (bool, int, str)) or value is None:
        return value
    if isinstance(value, float):
        return value if math.isfinite(value) else str(value)
    if isinstance(value, np.ndarray):
        return _jsonable(value.tolist(), depth)
    if isinstance(value, (list, tuple)):
        return [_jsonable(v, depth + 1) for v in value]
    if hasattr(value, "__members__") and hasattr(value, "name"):  # pybind11 enum
        return value.name
    if depth > 4:
        return repr(value)
    out = {}
    # A struct with a field list (its C++ visitor) gives those fields; others every attribute
    # (deprecated aliases are not fields, so they are not read).
    fields = getattr(type(value), "fields", None)
    names = sorted(fields()) if callable(fields) else dir(value)
    for name in names:
        if name.startswith("_") or name in ("texture",):
            continue
        try:
            attr = getattr(value, name)
        except Exception:  # noqa: BLE001 - a property that cannot be read is simply skipped
            continue
        if callable(attr):
            continue
        out[name] = _jsonable(attr, depth + 1)
    return out


class Scenario:
    """One closed-loop experiment: a name, a seed and a :class:`~snaphover.ClosedLoopConfig`.

    The scenario library's factories (:mod:`snaphover.scenarios`) make the paper's
    experiments; settings change by keyword, by dotted key (:meth:`set`, :meth:`update`; the
    keys are those of :mod:`snaphover.settings`) or on ``config`` directly. :meth:`run`
    builds the C++ :class:`~snaphover.ClosedLoop`, runs it to its end (the C++ call releases
    the GIL) and returns its :class:`~snaphover.results.SimResult`; :meth:`build` gives the
    loop to step frame by frame yourself, and :meth:`result` its result.

    Parameters
    ----------
    name : str
        The scenario's name (the library's: ``"snapshot-2d"``, ``"snapshot-3d"``,
        ``"takeoff"``; free text for your own).
    config : ClosedLoopConfig
        Every setting of the run; kept, not copied (copy it to keep the original).
    seed : int, optional
        The run's seed, in [0, 2**64): it seeds the gusts and (through
        :func:`derived_seed`) the IMU noise. Default 0.
    description : str, optional
        Free text.

    Attributes
    ----------
    name : str
        As given.
    config : ClosedLoopConfig
        The settings; edit them in place or through :meth:`set`.
    seed : int
        The run's seed.
    description : str
        As given (the library's: the factory's summary).
    texture_source : str
        Where the ground texture came from (its path, ``"array (rows, cols)"`` or the shipped
        ``grass.png``), as :meth:`settings` reports it.
    loop : ClosedLoop or None
        The loop of the last :meth:`run` (None before one).

    Raises
    ------
    ValueError
        If ``seed`` is not an integer in [0, 2**64).

    Examples
    --------
    Run a library scenario, 1 s of it:

    >>> import snaphover as sh
    >>> scenario = sh.scenarios.snapshot_3d(seed=1, duration=1.0)
    >>> result = scenario.run()
    >>> result.status, len(result.t)
    ('ok', 50)

    Step the same loop frame by frame, the way a script that acts on each frame does:

    >>> loop = scenario.build()
    >>> while not loop.finished:
    ...     observation = loop.step_frame()
    >>> observation.frame, observation.status
    (49, 'ok')
    >>> stepped = scenario.result(loop)
    >>> bool((stepped.position == result.position).all())   # deterministic per seed
    True
    """

    def __init__(self, name: str, config: "_core.ClosedLoopConfig", seed: int = 0, description: str = "") -> None:
        self.name = name
        self.config = config
        self.seed = check_seed(seed)
        self.description = description
        self.texture_source = "grass.png (shipped)"
        self.loop: Optional["_core.ClosedLoop"] = None

    def __repr__(self) -> str:
        c = self.config
        return f"Scenario({self.name!r}, seed={self.seed}, duration={c.duration} s, frames={c.total_frames})"

    def copy(self) -> "Scenario":
        """An independent copy: the config is copied, the seed and texture source kept.

        Returns
        -------
        Scenario
            The copy (without ``loop``).
        """
        other = Scenario(self.name, copy.copy(self.config), self.seed, self.description)
        other.texture_source = self.texture_source
        return other

    # Settings ------------------------------------------------------------------------------
    def set(self, key: str, value: Any) -> "Scenario":
        """Set one setting by dotted key.

        Parameters
        ----------
        key : str
            An attribute path into the config (``"wind.w20"``, ``"controller.x.kp"``;
            ``__`` may stand for ``.``) or a shortcut of :mod:`snaphover.settings`
            (``"seed"``, ``"texture"``, ``"i2a_mode"``, ``"gains"``, ...).
        value : object
            The value, of the setting's type: a number for a real setting (not a bool), an
            integer for a count or size, a bool (or 0 / 1) for a switch, a name for an
            enumeration, a sequence of the right length for a vector.

        Returns
        -------
        Scenario
            ``self``, so that calls chain.

        Raises
        ------
        ValueError
            If the key is unknown or read-only, or the value has the wrong type or shape (a
            value out of its range is refused when the loop is built: :meth:`build`).

        Examples
        --------
        >>> import snaphover as sh
        >>> s = sh.scenarios.snapshot_2d()
        >>> s.set("w20", 2.5).set("height_source", "snapshot").set("resolution", 200).config.camera_width
        200
        >>> s.set("flow.patch", 2.5)
        Traceback (most recent call last):
        ...
        ValueError: flow.patch must be an integer, got 2.5
        """
        key = key.replace("__", ".")
        key = _ALIASES.get(key, key)
        c = self.config
        if key == "seed":
            self.seed = check_seed(value)
        elif key == "texture":
            if isinstance(value, (str, pathlib.Path)):
                c.texture = _load_texture(value, c.metres_per_texel)
                self.texture_source = str(value)
            else:
                array = np.asarray(value)
                if array.dtype != np.uint8:
                    raise ValueError(f"a texture array must be uint8, got {array.dtype}")
                c.texture = array
                self.texture_source = f"array {array.shape}"
        elif key == "resolution":
            c.camera_width = c.camera_height = _checks.integer(key, value)
        elif key == "fov_deg":
            c.camera_fov = math.radians(_checks.number(key, value))
        elif key in ("i2a_mode", "flow.mode", "snapshot.mode"):
            if value not in ("paper", "accurate"):
                raise ValueError(f"{key} must be 'paper' or 'accurate', got {value!r}")
            params = getattr(_core.I2AParams, value)()
            if key in ("i2a_mode", "flow.mode"):
                c.flow = params
            if key in ("i2a_mode", "snapshot.mode"):
                c.snapshot = getattr(_core.I2AParams, value)()
        elif key == "gains":
            c.controller = _controller_config(value)
        elif key == "height_filter.gravity":
            raise ValueError("height_filter.gravity is no longer a setting: the height filter uses the vehicle's "
                             "gravity, helicopter.gravity")
        elif key == "conditions":
            for k, v in conditions_settings(value).items():
                self.set(k, v)
        elif key == "render.backend":
            if not isinstance(value, str):
                raise ValueError(f"render.backend must be a string, got {value!r}")
            if value:  # '' keeps the default: $SNAPHOVER_GL, else auto
                try:
                    _core.resolve_gl_backend(value)
                except ValueError as exc:
                    raise ValueError(f"render.{exc}") from None
            c.render.backend = value
        else:
            self._set_path(key, value)
        return self

    def update(self, settings: Optional[Mapping[str, Any]] = None, **kwargs: Any) -> "Scenario":
        """Set several settings, in order: those of ``settings``, then the keywords.

        Parameters
        ----------
        settings : mapping of str to object, optional
            ``{key: value}`` as :meth:`set` takes them.
        **kwargs
            More settings by keyword (``__`` for ``.``: ``wind__w20=3.0``).

        Returns
        -------
        Scenario
            ``self``.

        Raises
        ------
        ValueError
            As :meth:`set`.
        """
        for k, v in {**(settings or {}), **kwargs}.items():
            self.set(k, v)
        return self

    def _set_path(self, key: str, value: Any) -> None:
        parts = key.split(".")
        # Nested structs are reached by reference, so setting the leaf edits the config.
        target = self.config
        for i, part in enumerate(parts[:-1]):
            if not hasattr(target, part):
                raise ValueError(f"unknown setting {key!r}: {'.'.join(parts[: i + 1])!r} does not exist")
            target = getattr(target, part)
        leaf = parts[-1]
        if not hasattr(target, leaf) or callable(getattr(target, leaf)):
            raise ValueError(f"unknown setting {key!r}")
        current = getattr(target, leaf)
        if isinstance(value, str) and hasattr(type(current), "__members__"):
            members = type(current).__members__
            if value not in members:
                raise ValueError(f"{key} must be one of {sorted(members)}, got {value!r}")
            value = members[value]
        elif isinstance(current, np.ndarray):
            value = np.asarray(value, dtype=float)
            if value.shape != current.shape:
                raise ValueError(f"{key} must have shape {current.shape}, got {value.shape}")
        elif isinstance(current, bool):
            if not (isinstance(value, (bool, np.bool_)) or (isinstance(value, (int, np.integer)) and value in (0, 1))):
                raise ValueError(f"{key} must be true or false (or 1 or 0), got {value!r}")
            value = bool(value)
        elif isinstance(current, int):
            # 63 bits here: a field that is a C++ int (all but the 64-bit max_telemetry_bytes)
            # refuses a value beyond 31 bits when it is set, below.
            value = _checks.integer(key, value, bits=63)
        elif isinstance(current, float):
            value = _checks.number(key, value)
        try:
            setattr(target, leaf, value)
        except TypeError as exc:
            message = f"cannot set {key} to {value!r}: {exc}"
            if isinstance(value, int) and not isinstance(value, bool):
                try:
                    _checks.integer(key, value)   # a C++ int field: a value beyond 31 bits says so
                except ValueError as narrower:
                    message = str(narrower)
            raise ValueError(message) from None
        except AttributeError:  # a read-only property, e.g. steps_per_frame, total_frames
            raise ValueError(f"{key} cannot be set: it follows from other settings") from None

    def settings(self) -> Dict[str, Any]:
        """The whole configuration as JSON-serialisable nested dicts.

        Returns
        -------
        dict
            Every field of ``config`` (nested structs as dicts, enumerations by name,
            arrays as lists, non-finite numbers as strings), the texture by its source, and
            ``seed`` and ``scenario``. :class:`~snaphover.results.SimResult` keeps it as its
            ``config``.
        """
        out: Dict[str, Any] = _jsonable(self.config)
        out["texture"] = self.texture_source
        out["seed"] = self.seed
        out["scenario"] = self.name
        return out

    # Running -------------------------------------------------------------------------------
    def build(self) -> "_core.ClosedLoop":
        """The C++ closed loop of this scenario, seeded, before its first frame.

        The config is copied (later changes to ``config`` do not reach the loop); the
        gusts get ``seed`` and the IMU :func:`derived_seed` of it; a camera without a
        texture gets the shipped one.

        Returns
        -------
        ClosedLoop
            Step it with :meth:`~snaphover.ClosedLoop.step_frame` or
            :meth:`~snaphover.ClosedLoop.run`, then :meth:`result`; or hand it to
            :meth:`run`.

        Raises
        ------
        ValueError
            If a setting is out of its range (the C++ check of the whole configuration) or a
            texture file does not exist.
        RuntimeError
            If the vehicle has no hover trim.
        """
        c = copy.copy(self.config)
        c.wind.seed = self.seed
        c.imu.seed = derived_seed(self.seed, 1)  # its own stream, for every seed (seed + k wraps at 2^64)
        if c.camera_enabled and c.texture.size == 0:
            c.texture = _default_texture(c.metres_per_texel)
        return _core.ClosedLoop(c)

    def run(self, progress: bool = False, chunk_frames: int = 25,
            callback: Optional[Callable[["_core.ClosedLoop"], None]] = None,
            loop: Optional["_core.ClosedLoop"] = None) -> SimResult:
        """Run to the end (or until the run diverges) and return the telemetry.

        Parameters
        ----------
        progress : bool, optional
            Show a tqdm progress bar of the camera frames.
        chunk_frames : int, optional
            With a progress bar or a callback, run this many frames (>= 1) between updates.
        callback : callable, optional
            Called with the loop after every chunk of frames (e.g. to switch modes from
            Python: ``loop.set_position_feedback(False)``).
        loop : ClosedLoop, optional
            A loop :meth:`build` made that has not run yet (e.g. to check the settings before
            preparing an output directory); default: build one.

        Returns
        -------
        SimResult
            The telemetry, ``status`` (``"ok"`` or why the run stopped early), the seed and
            :meth:`settings`.

        Raises
        ------
        ValueError
            If a setting is out of its range (see :meth:`build`), or ``loop`` has already run.

        Examples
        --------
        >>> import snaphover as sh
        >>> result = sh.scenarios.snapshot_2d(seed=3, duration=1.0).run()
        >>> result.ok, result.summary()["initial_speed"]
        (True, 2.0)
        """
        if loop is None:
            loop = self.build()
        elif loop.frame != 0:
            raise ValueError("Scenario.run(loop=...) needs a loop that has not run yet (from build())")
        self.loop = loop
        total = loop.config.total_frames
        bar = None
        if progress:
            from tqdm.auto import tqdm

            bar = tqdm(total=total, desc=self.name, unit="frame", leave=False)
        chunk = total if (bar is None and callback is None) else max(1, int(chunk_frames))
        try:
            while not loop.finished:
                n = loop.run(chunk)
                if bar is not None:
                    bar.update(n)
                if callback is not None:
                    callback(loop)
        finally:
            if bar is not None:
                bar.close()
        return result_from_loop(loop, self.name, self.seed, self.settings())

    def result(self, loop: "_core.ClosedLoop") -> SimResult:
        """The result of a loop built from this scenario and stepped by you.

        ``loop = scenario.build()``, then ``loop.step_frame()`` until ``loop.finished`` (or
        as far as you like): the same telemetry, status and settings as :meth:`run` returns.

        Parameters
        ----------
        loop : ClosedLoop
            The loop, finished or stopped anywhere.

        Returns
        -------
        SimResult
            Its telemetry so far.

        Raises
        ------
        TypeError
            If ``loop`` is not a :class:`~snaphover.ClosedLoop`.
        """
        if not isinstance(loop, _core.ClosedLoop):
            raise TypeError(f"result() takes the ClosedLoop this scenario built, got {type(loop).__name__}")
        return result_from_loop(loop, self.name, self.seed, self.settings())


def result_from_loop(loop: "_core.ClosedLoop", scenario: str, seed: int, config: Mapping[str, Any]) -> SimResult:
    """The :class:`~snaphover.results.SimResult` of a finished or stopped closed loop.

    :meth:`Scenario.result` is this for a scenario's loop.

    Parameters
    ----------
    loop : ClosedLoop
        The loop.
    scenario : str
        The scenario's name, kept in the result.
    seed : int
        The run's seed, kept in the result.
    config : mapping
        The run's settings (JSON-serialisable, e.g. :meth:`Scenario.settings`); the loop's
        wall-clock ``timing`` and its OpenGL ``gl`` information are added.

    Returns
    -------
    SimResult
        The loop's telemetry, status, snapshot time and vision-loss times.
    """
    arrays = loop.telemetry()
    config = dict(config)
    config["timing"] = dict(loop.timing)
    # The loss counters apply where the horizontal loop was vision-fed (telemetry vision_gap
    # finite somewhere); a run that stopped on its first frame has no row but still lost it.
    gap = arrays.get("vision_gap")
    vision_fed = loop.vision_losses > 0 or (gap is not None and bool(np.isfinite(gap).any()))
    if loop.gl_info is not None:
        config["gl"] = dict(loop.gl_info)  # which OpenGL made the images
    return SimResult(arrays, status=loop.status, scenario=scenario, snapshot_time=loop.snapshot_time,
                     seed=seed, config=config, vision_lost_at=loop.vision_lost_at,
                     vision_lost_time=loop.vision_lost_time if vision_fed else math.nan)


def _controller_config(value: Any) -> "_core.ControllerConfig":
    from . import control

    if isinstance(value, _core.ControllerConfig):
        return value
    if isinstance(value, (str, pathlib.Path)):
        if not pathlib.Path(value).is_file():
            raise ValueError(f"gains file {str(value)!r} does not exist")
        try:
            return control.ControllerConfig.load(value)
        except ValueError as exc:
            raise ValueError(f"gains file {str(value)!r}: {exc}") from None
    if isinstance(value, Mapping):
        return control.ControllerConfig.from_dict(value)
    raise ValueError(f"gains must be a ControllerConfig, a JSON path or a dict, got {type(value).__name__}")
