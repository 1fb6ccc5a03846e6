"""Closed-loop telemetry as named NumPy arrays: :class:`SimResult`.

A result holds two time bases:

* **camera rate** (one row per rendered frame, 50 Hz by default): ``t``, ``position``,
  ``velocity``, ``euler``, ``flow_velocity`` (one frame pair's optic flow), ``velocity_estimate``
  (what the outer loop damps with: the IMU-aided filter of it, or the flow itself),
  ``snapshot_position``,
  ``snapshot_displacement_px``, ``height_estimate``, ``vertical_velocity_estimate``, ``loom``,
  ``rotor_speed``, ...;
* **dynamics rate** (one row per integration step, 1 kHz by default; every k-th step with
  ``ClosedLoopConfig.record_dynamics_every`` = k, none with ``record_dynamics`` off): the same
  truth under the ``dyn_`` prefix (``dyn_t``, ``dyn_position``, ``dyn_velocity``, ``dyn_euler``,
  ...);
* **kept images** (only with ``ClosedLoopConfig.record_frames`` = n > 0: every n-th frame)
  under the ``image_`` prefix: ``image_t`` (s), ``image_frame`` (frame number, the row of the
  camera-rate arrays) and ``image_pixels`` (count, rows, cols) uint8, the camera's view
  (:func:`snaphover.plotting.camera_video` makes a video of them).

Conventions (:ref:`model-frames`): positions and velocities are NED (x north, y east, z down)
in m and m/s; Euler angles (roll, pitch, yaw) in rad; ``height_estimate`` and
``vertical_velocity_estimate`` are *up* (height above ground, climb rate); NaN marks samples
where a quantity is not estimated (before the snapshot, or in a scenario without it).

Memory: a run records about 17 MB a simulated minute with the default rates (1.3 MB at the
camera rate, 15.8 MB at the dynamics rate; ``ClosedLoopConfig.telemetry_estimate()`` gives any
configuration's), held once: the arrays are read-only views of the loop's own rows. A run whose
telemetry would exceed ``ClosedLoopConfig.max_telemetry_bytes`` (default: half the available
memory) is refused before its first frame with :class:`~snaphover.TelemetryTooLarge`.

``status`` is ``"ok"`` for a run that reached its end, otherwise a readable reason (for example
``"ground contact at t = 2.340 s (height -0.001 m)"``, ``"vision lost at t = 0.520 s: no
texture ..."``); a run that flew on after losing vision (``vision_lost_action="continue"``)
ends ``"ok; vision lost at t = ... s: <cause>; ... s without a vision estimate in 1 loss ..."``.

Examples
--------
>>> import snaphover as sh
>>> result = sh.scenarios.snapshot_2d(seed=1, duration=1.0).run()
>>> result.position.shape, result.dyn_position.shape      # 50 Hz and 1 kHz
((50, 3), (1000, 3))
>>> float(result.t[1] - result.t[0])   # s
0.02
"""
from __future__ import annotations

import json
import math
import pathlib
import zipfile
from typing import IO, Any, Dict, Iterator, List, Mapping, Optional, Tuple, Union

import numpy as np

__all__ = ["SimResult", "ESTIMATE_WINDOWS", "json_safe", "dumps_json"]

PathLike = Union[str, "pathlib.Path"]

# The time bases: (base array, prefix of the arrays on it). Arrays without a prefix of another
# base are at the camera rate.
_TIME_BASES = (("t", ""), ("dyn_t", "dyn_"), ("image_t", "image_"))

# Scalar (non-array) fields carried by every result.
_SCALARS = ("status", "scenario", "snapshot_time", "seed", "vision_lost_at", "vision_lost_time")


class SimResult(Mapping[str, np.ndarray]):
    """Telemetry of one closed-loop run: a read-only mapping of names to NumPy arrays.

    Arrays are also attributes (``result.position`` is ``result["position"]``); the module
    docstring lists them and their time bases. Made by
    :meth:`Scenario.run <snaphover.settings.Scenario.run>` and
    :meth:`~snaphover.settings.Scenario.result`; saved and loaded by :meth:`save` and
    :meth:`load`.

    Parameters
    ----------
    arrays : mapping of str to array_like
        Named arrays; every camera-rate array has ``len(arrays["t"])`` rows, every
        ``dyn_``-prefixed one ``len(arrays["dyn_t"])`` rows and every ``image_``-prefixed one
        ``len(arrays["image_t"])`` rows. They are made read-only.
    status : str, optional
        ``"ok"`` or the reason the run stopped early.
    scenario : str, optional
        Name of the scenario that produced it (free text).
    snapshot_time : float, optional
        Time (s) at which the snapshot was taken; NaN if none was.
    seed : int, optional
        The run's seed (``-1`` if unknown).
    config : mapping, optional
        JSON-serialisable settings of the run, saved alongside the arrays.
    vision_lost_at : float, optional
        When vision was first lost (s: the frame at which a vision-fed loop had gone without a
        valid flow or snapshot measurement for longer than ``max_vision_gap``); NaN if never.
    vision_lost_time : float, optional
        The seconds without a vision estimate in all losses (from each one's last valid
        frame); 0 if vision was never lost; NaN if unknown or the run is not vision-fed.

    Attributes
    ----------
    status, scenario, snapshot_time, seed, vision_lost_at, vision_lost_time
        As given.
    config : dict
        As given (a copy).

    Raises
    ------
    ValueError
        If an array has the wrong number of rows for its time base, or is named like a scalar
        field (``status``, ``seed``, ...).

    Examples
    --------
    >>> import numpy as np
    >>> from snaphover.results import SimResult
    >>> r = SimResult({"t": np.arange(3) * 0.02, "position": np.zeros((3, 3))}, scenario="mine")
    >>> r
    SimResult(scenario='mine', status='ok', frames=3, duration=0.040 s, snapshot_time=nan s, seed=-1)
    >>> sorted(r), r.height
    (['position', 't'], array([-0., -0., -0.]))
    """

    def __init__(
        self,
        arrays: Mapping[str, Any],
        *,
        status: str = "ok",
        scenario: str = "",
        snapshot_time: float = math.nan,
        seed: int = -1,
        config: Optional[Mapping[str, Any]] = None,
        vision_lost_at: float = math.nan,
        vision_lost_time: float = math.nan,
    ) -> None:
        data: Dict[str, np.ndarray] = {}
        for name, value in arrays.items():
            if name in _SCALARS or name == "config_json":
                raise ValueError(f"array name {name!r} is reserved for a scalar field")
            array = np.asarray(value)
            array.setflags(write=False)
            data[name] = array
        prefixes = [prefix for _, prefix in _TIME_BASES if prefix]
        for base, prefix in _TIME_BASES:
            if base not in data:
                continue
            n = len(data[base])
            for name, array in data.items():
                in_base = (name.startswith(prefix) if prefix
                           else not any(name.startswith(p) for p in prefixes))
                if in_base and array.ndim > 0 and len(array) != n:
                    raise ValueError(
                        f"array {name!r} has {len(array)} rows, expected {n} (the length of {base!r})"
                    )
        self._arrays = data
        self.status = str(status)
        self.scenario = str(scenario)
        self.snapshot_time = float(snapshot_time)
        self.seed = int(seed)
        self.vision_lost_at = float(vision_lost_at)
        self.vision_lost_time = float(vision_lost_time)
        self.config: Dict[str, Any] = dict(config or {})

    # Mapping protocol ---------------------------------------------------------------------
    def __getitem__(self, name: str) -> np.ndarray:
        return self._arrays[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._arrays)

    def __len__(self) -> int:
        return len(self._arrays)

    def __getattr__(self, name: str) -> np.ndarray:
        # Only called when normal lookup fails, so methods and scalars take precedence.
        arrays: Optional[Dict[str, np.ndarray]] = self.__dict__.get("_arrays")
        if arrays is not None and name in arrays:
            return arrays[name]
        raise AttributeError(f"SimResult has no field {name!r}; fields: {sorted(arrays or ())}")

    def __dir__(self) -> List[str]:
        return sorted(set(super().__dir__()) | set(self._arrays))

    def __repr__(self) -> str:
        n = len(self._arrays.get("t", ()))
        duration = float(self._arrays["t"][-1]) if n else 0.0
        return (
            f"SimResult(scenario={self.scenario!r}, status={self.status!r}, frames={n}, "
            f"duration={duration:.3f} s, snapshot_time={self.snapshot_time:.3f} s, seed={self.seed})"
        )

    @property
    def ok(self) -> bool:
        """Whether the run reached its planned end with vision throughout.

        False for a run that stopped early and for one that flew on after losing vision
        (status ``"ok; vision lost at t = ..."``, ``vision_lost_action = "continue"``).
        """
        return self.status == "ok"

    # Persistence -------------------------------------------------------------------------
    def save(self, path: PathLike) -> pathlib.Path:
        """Write all arrays, the scalars and the config to one compressed ``.npz`` file.

        The config is stored as strict JSON (:func:`dumps_json`: NaN and inf become ``null``,
        so they load back as None). The file is written atomically (a temporary file beside
        it, then renamed): an interrupted save never leaves a half-written file. Missing
        folders are created.

        Parameters
        ----------
        path : str or pathlib.Path
            The file; ``.npz`` is appended if it does not end so (as NumPy does).

        Returns
        -------
        pathlib.Path
            The path written.

        Raises
        ------
        OSError
            If the file cannot be written.

        Examples
        --------
        >>> import pathlib, tempfile
        >>> import snaphover as sh
        >>> result = sh.scenarios.snapshot_2d(seed=1, duration=1.0).run()
        >>> with tempfile.TemporaryDirectory() as folder:
        ...     path = result.save(pathlib.Path(folder) / "run")
        ...     loaded = sh.SimResult.load(path)
        >>> path.name, loaded.status, loaded.seed, bool((loaded.position == result.position).all())
        ('run.npz', 'ok', 1, True)
        """
        path = pathlib.Path(path)
        if path.suffix != ".npz":
            path = path.with_name(path.name + ".npz")
        path.parent.mkdir(parents=True, exist_ok=True)
        from ._files import atomic_write

        # Atomically: an interrupted save leaves the old file (or none), never half a new one.
        with atomic_write(path) as handle:
            self._write_npz(handle)
        return path

    def _write_npz(self, handle: IO[bytes]) -> None:
        np.savez_compressed(
            handle,
            status=np.array(self.status),
            scenario=np.array(self.scenario),
            snapshot_time=np.array(self.snapshot_time),
            seed=np.array(self.seed),
            vision_lost_at=np.array(self.vision_lost_at),
            vision_lost_time=np.array(self.vision_lost_time),
            config_json=np.array(dumps_json(self.config)),
            **self._arrays,  # type: ignore[arg-type]  # numpy's stub: a key could be its allow_pickle (bool)
        )

    @classmethod
    def load(cls, path: PathLike) -> "SimResult":
        """Read a result written by :meth:`save`.

        Parameters
        ----------
        path : str or pathlib.Path
            The ``.npz`` file.

        Returns
        -------
        SimResult
            The arrays, scalars and config as saved (non-finite config numbers as None).

        Raises
        ------
        FileNotFoundError
            If there is no such file.
        ValueError
            If the file is not such a result (damaged, truncated, another format, a missing
            field); the message names the file and what is wrong.

        Examples
        --------
        See :meth:`save`.
        """
        path = pathlib.Path(path)
        if not path.is_file():
            raise FileNotFoundError(f"no result file {str(path)!r}")
        try:
            with np.load(path, allow_pickle=False) as npz:
                missing = [k for k in ("status", "scenario", "snapshot_time", "seed") if k not in npz.files]
                if missing:
                    raise ValueError(f"it has no {', '.join(missing)}")
                arrays = {k: npz[k] for k in npz.files if k not in _SCALARS and k != "config_json"}
                return cls(
                    arrays,
                    status=str(npz["status"]),
                    scenario=str(npz["scenario"]),
                    snapshot_time=float(npz["snapshot_time"]),
                    seed=int(npz["seed"]),
                    # (absent in files of older versions: unknown)
                    vision_lost_at=float(npz["vision_lost_at"]) if "vision_lost_at" in npz.files else math.nan,
                    vision_lost_time=float(npz["vision_lost_time"]) if "vision_lost_time" in npz.files else math.nan,
                    config=json.loads(str(npz["config_json"])) if "config_json" in npz.files else {},
                )
        except ValueError as err:
            raise ValueError(f"{str(path)!r} is not a snaphover result: {err}") from err
        except (OSError, EOFError, KeyError, zipfile.BadZipFile, json.JSONDecodeError) as err:
            raise ValueError(f"{str(path)!r} is not a readable snaphover result (damaged or truncated?): "
                             f"{type(err).__name__}: {err}") from err

    # Analysis ------------------------------------------------------------------------------
    @property
    def height(self) -> np.ndarray:
        """True height above the ground (m, up) at camera rate: ``-position[:, 2]``."""
        return -self._arrays["position"][:, 2]

    @property
    def horizontal_speed(self) -> np.ndarray:
        """True horizontal ground speed (m/s, >= 0) at camera rate."""
        v = self._arrays["velocity"]
        speed: np.ndarray = np.hypot(v[:, 0], v[:, 1])
        return speed

    def snapshot_index(self) -> Optional[int]:
        """The frame at which the snapshot was taken.

        Returns
        -------
        int or None
            Its index into the camera-rate arrays (the frame nearest ``snapshot_time``);
            None if no snapshot was taken.
        """
        if not math.isfinite(self.snapshot_time):
            return None
        t = self._arrays["t"]
        return int(np.argmin(np.abs(t - self.snapshot_time)))

    def snapshot_truth(self) -> np.ndarray:
        """The true horizontal displacement from the snapshot point: what ``snapshot_position``
        estimates.

        Returns
        -------
        ndarray
            (frames, 2): the vehicle's true NED x and y (m) relative to where it was at
            :meth:`snapshot_index`; NaN before the snapshot (all NaN without one).
        """
        position = self._arrays["position"]
        out = np.full((len(position), 2), np.nan)
        k = self.snapshot_index()
        if k is not None:
            out[k:] = position[k:, :2] - position[k, :2]
        return out

    def snapshot_events(self) -> List[Dict[str, Any]]:
        """What happened to the snapshot, from the telemetry, in time order.

        :ref:`model-snapshot` describes the lock check and the re-takes.

        Returns
        -------
        list of dict
            ``{"t": s, "frame": k, "event": name}`` with ``name`` one of ``"taken"`` (the
            first snapshot), ``"retaken"`` (a re-take: ``resnapshot_px`` /
            ``resnapshot_scale``, or ``snapshot_lost_action = resnapshot``), ``"lost"`` (the
            registration failed its lock check and nothing was re-acquired: the estimate is
            NaN from this frame) and ``"reacquired"`` (a trusted match again, after a loss or
            a failed check). Empty if no snapshot was taken.
        """
        a = self._arrays
        k = self.snapshot_index()
        if k is None:
            return []
        t = a["t"]
        events: List[Dict[str, Any]] = [{"t": float(t[k]), "frame": int(k), "event": "taken"}]
        count = a.get("snapshot_count")
        lock = a.get("snapshot_lock")
        state_prev = 0.0
        for i in range(k, len(t)):
            if lock is not None and np.isfinite(lock[i]):   # (NaN: a dropped frame)
                if lock[i] == 2.0 and state_prev != 2.0:
                    events.append({"t": float(t[i]), "frame": i, "event": "lost"})
                elif lock[i] == 1.0:
                    events.append({"t": float(t[i]), "frame": i, "event": "reacquired"})
                state_prev = float(lock[i])
            if count is not None and i > k and count[i] > count[i - 1]:
                events.append({"t": float(t[i]), "frame": i, "event": "retaken"})
        return events

    def estimate_window(self, name: str) -> Optional[slice]:
        """The frames (camera rate) in which an estimate is supposed to exist.

        The rules (:data:`ESTIMATE_WINDOWS`):

        * ``snapshot_position``, ``scale_change``: from the snapshot frame
          (:meth:`snapshot_index`, inclusive) to the last frame; None if no snapshot was taken;
        * ``flow_velocity``, ``velocity_estimate``, ``loom`` (frame-to-frame quantities): from
          frame 1 (the first frame pair) to the last frame;
        * ``height_estimate``, ``vertical_velocity_estimate``, ``integrated_height``: every
          frame.

        Whether the run estimates it at all is read from its config when the config says
        (``camera_enabled`` for the flow, ``height_source`` not ``"truth"`` for the height
        filter, loom and scale change, ``height_source == "bootstrap"`` for
        ``integrated_height``); a result without those config keys (e.g. built from arrays)
        estimates a quantity if its array is present and has at least one finite sample.
        Windows end at the last recorded frame, also for a run that stopped early (see
        ``status``).

        Parameters
        ----------
        name : str
            A key of :data:`ESTIMATE_WINDOWS`.

        Returns
        -------
        slice or None
            The frames, or None if this run does not estimate ``name``.

        Raises
        ------
        ValueError
            If ``name`` is not a key of :data:`ESTIMATE_WINDOWS`.

        Examples
        --------
        >>> import snaphover as sh
        >>> result = sh.scenarios.snapshot_3d(seed=1, duration=1.0).run()
        >>> result.estimate_window("snapshot_position"), result.estimate_window("loom")
        (slice(2, 50, None), slice(1, 50, None))
        >>> result.finite_fraction("snapshot_position")
        1.0
        """
        rule = ESTIMATE_WINDOWS.get(name)
        if rule is None:
            raise ValueError(f"no estimate window for {name!r}; known: {sorted(ESTIMATE_WINDOWS)}")
        start, requires = rule
        a = self._arrays
        if name not in a or not len(a[name]):
            return None
        config = self.config
        if requires == "snapshot":
            estimated = True   # every snapshot is scored from its frame on
        elif requires == "camera" and "camera_enabled" in config:
            estimated = bool(config["camera_enabled"])
        elif requires == "vision_height" and "height_source" in config:
            estimated = str(config["height_source"]) != "truth"
        elif requires == "bootstrap" and "height_source" in config:
            estimated = str(config["height_source"]) == "bootstrap"
        else:
            estimated = bool(np.isfinite(a[name]).any())
        if not estimated:
            return None
        if start == "snapshot":
            k = self.snapshot_index()
            return None if k is None else slice(k, len(a[name]))
        first = 1 if start == "second_frame" else 0
        return slice(first, len(a[name])) if len(a[name]) > first else None

    def finite_fraction(self, name: str) -> float:
        """How much of an estimate exists: the fraction of its window's frames with a sample.

        Parameters
        ----------
        name : str
            A key of :data:`ESTIMATE_WINDOWS`.

        Returns
        -------
        float
            The fraction (0 to 1) of the frames of :meth:`estimate_window` whose sample of
            ``name`` is finite (every component, for a vector); NaN if the run does not
            estimate it.

        Raises
        ------
        ValueError
            If ``name`` is not a key of :data:`ESTIMATE_WINDOWS`.
        """
        window = self.estimate_window(name)
        if window is None:
            return math.nan
        values = self._arrays[name][window]
        finite = np.isfinite(values.reshape(len(values), -1)).all(axis=1)
        return float(np.mean(finite)) if len(finite) else math.nan

    def summary(self) -> Dict[str, Any]:
        """Scalar metrics of the run: the numbers the paper reports, and the estimates' errors.

        A metric is NaN where it does not apply (no snapshot, a quantity the run does not
        estimate, a run shorter than 1 s) **and where samples are missing**: every rms, max or
        range metric is computed over a fixed window of frames and is NaN if any sample in
        that window is not finite. A lost estimate is reported as missing, never as a smaller
        number; how much of it exists is the matching ``<estimate>_finite_fraction``.

        Notation: camera-rate frames 0 to n-1; k = :meth:`snapshot_index` (the snapshot
        frame); "after the snapshot" = frames k to n-1 (inclusive). Truth is the recorded
        state. The acceptance bounds on these metrics: :ref:`model-acceptance`.

        Returns
        -------
        dict of str to object
            JSON-serialisable with :func:`json_safe` (NaN becomes ``null``). Its keys:

            Run
                ``scenario``, ``status`` (``"ok"`` or why the run stopped), ``seed``;
                ``duration`` (s, time of the last frame); ``frames`` (count);
                ``snapshot_time`` (s, NaN if none was taken).
            Vision loss
                A loss is a vision-fed loop without a valid flow or snapshot measurement for
                longer than ``max_vision_gap`` (the run stops, or flies on with
                ``vision_lost_action = "continue"``). ``vision_lost_at`` (s, the frame at
                which vision was first lost; NaN if never); ``vision_lost_time`` (s without a
                vision estimate in all losses, from each one's last valid frame; 0 if never
                lost; NaN if the run is not vision-fed or it is unknown).
            Speed
                True horizontal ground speed, m/s: ``initial_speed`` (frame 0);
                ``speed_at_1s`` (interpolated at t = 1 s, NaN if the run is shorter);
                ``time_speed_below_1`` (s, first frame time with speed < 1 m/s, NaN if
                never); ``final_speed`` (last frame).
            Height and heading
                Truth: ``height_range`` (m, max - min of the true height over all frames);
                ``height_range_after_snapshot`` (m, over frames k to n-1);
                ``height_at_snapshot`` (m, frame k); ``final_height`` (m, last frame);
                ``heading_range_deg`` (deg, max - min of the unwrapped true yaw over all
                frames).
            Horizontal hold
                Truth, relative to the true position at frame k:
                ``max_distance_from_snapshot`` (m, max over frames k to n-1);
                ``final_distance_from_snapshot`` (m, last frame).
            Estimate errors
                ``snapshot_position_rms_error`` and ``snapshot_position_max_error`` (m): rms
                and max over frames k to n-1 of the horizontal distance between
                ``snapshot_position`` and :meth:`snapshot_truth`;
                ``height_estimate_rms_error`` (m): rms over all frames of
                ``height_estimate`` minus the true height;
                ``vertical_velocity_estimate_rms_error`` (m/s): rms over all frames of
                ``vertical_velocity_estimate`` minus the true climb rate (both up);
                ``height_estimate_error_at_snapshot`` (m, estimate minus truth at frame k) and
                ``height_estimate_error_at_snapshot_relative`` (-, that divided by the true
                height); ``scale_height`` (m, the height that scales flow and snapshot, at
                frame k; present only when recorded and a snapshot was taken).
            Snapshot lock
                NaN without a snapshot or without lock telemetry: ``snapshot_lost_frames``
                (frames k to n-1 whose registration failed its lock check with nothing
                re-acquired: their estimate is NaN) and ``snapshot_reacquisitions`` (frames
                re-acquired from zero); :meth:`snapshot_events` lists when.
            Availability
                Fractions (0 to 1; :meth:`estimate_window` gives the windows,
                :meth:`finite_fraction` the rule), NaN where the run does not estimate the
                quantity: ``snapshot_position_finite_fraction`` (frames k to n-1),
                ``flow_velocity_finite_fraction``, ``velocity_estimate_finite_fraction``,
                ``loom_finite_fraction`` (frames 1 to n-1), ``scale_change_finite_fraction``
                (frames k to n-1), ``height_estimate_finite_fraction``,
                ``vertical_velocity_estimate_finite_fraction``,
                ``integrated_height_finite_fraction`` (all frames). An error metric above is
                finite only when its estimate's fraction is exactly 1.

        Examples
        --------
        >>> import snaphover as sh
        >>> summary = sh.scenarios.snapshot_3d(seed=1, duration=1.0).run().summary()
        >>> summary["status"], summary["frames"], summary["snapshot_position_finite_fraction"]
        ('ok', 50, 1.0)
        >>> summary["snapshot_position_rms_error"] < 0.01     # m
        True
        >>> sh.results.dumps_json(summary)[:24]
        '{"scenario": "snapshot-3'
        """
        a = self._arrays
        t = a["t"]
        nan = math.nan
        out: Dict[str, Any] = {
            "scenario": self.scenario,
            "status": self.status,
            "seed": self.seed,
            "duration": float(t[-1]) if len(t) else 0.0,
            "frames": int(len(t)),
            "snapshot_time": self.snapshot_time,
            "vision_lost_at": self.vision_lost_at,
            "vision_lost_time": self.vision_lost_time,
        }
        if not len(t):
            return out
        speed = self.horizontal_speed
        height = self.height
        k = self.snapshot_index()
        out["initial_speed"] = float(speed[0])
        out["speed_at_1s"] = float(np.interp(1.0, t, speed)) if t[-1] >= 1.0 else nan
        below = np.nonzero(speed < 1.0)[0]
        out["time_speed_below_1"] = float(t[below[0]]) if len(below) else nan
        out["height_range"] = _strict_range(height)
        out["height_range_after_snapshot"] = _strict_range(height[k:]) if k is not None else nan
        yaw = np.unwrap(a["euler"][:, 2])
        out["heading_range_deg"] = float(np.degrees(_strict_range(yaw)))

        for name in ESTIMATE_WINDOWS:
            out[f"{name}_finite_fraction"] = self.finite_fraction(name)

        out["snapshot_position_rms_error"] = nan
        out["snapshot_position_max_error"] = nan
        out["max_distance_from_snapshot"] = nan
        out["final_distance_from_snapshot"] = nan
        if k is not None:
            truth = self.snapshot_truth()[k:]
            distance = np.hypot(truth[:, 0], truth[:, 1])
            out["max_distance_from_snapshot"] = _strict_max(distance)
            out["final_distance_from_snapshot"] = float(distance[-1])
            window = self.estimate_window("snapshot_position")
            if window is not None:
                err = a["snapshot_position"][window] - self.snapshot_truth()[window]
                e = np.hypot(err[:, 0], err[:, 1])
                out["snapshot_position_rms_error"] = _strict_rms(e)
                out["snapshot_position_max_error"] = _strict_max(e)

        # The lock check: frames after the snapshot whose registration was lost, and
        # re-acquisitions; NaN without a snapshot or lock telemetry.
        out["snapshot_lost_frames"] = nan
        out["snapshot_reacquisitions"] = nan
        if k is not None and "snapshot_lock" in a:
            lock = a["snapshot_lock"][k:]
            out["snapshot_lost_frames"] = int(np.sum(lock == 2.0))
            out["snapshot_reacquisitions"] = int(np.sum(lock == 1.0))

        climb = -a["velocity"][:, 2]
        for name, truth_series, key in (("height_estimate", height, "height_estimate_rms_error"),
                                        ("vertical_velocity_estimate", climb, "vertical_velocity_estimate_rms_error")):
            window = self.estimate_window(name)
            out[key] = nan if window is None else _strict_rms(a[name][window] - truth_series[window])
        out["height_estimate_error_at_snapshot"] = nan
        out["height_estimate_error_at_snapshot_relative"] = nan
        out["height_at_snapshot"] = float(height[k]) if k is not None else nan
        if k is not None and self.estimate_window("height_estimate") is not None:
            err = float(a["height_estimate"][k] - height[k])   # NaN if the sample is missing
            out["height_estimate_error_at_snapshot"] = err
            out["height_estimate_error_at_snapshot_relative"] = err / float(height[k])
        if "scale_height" in a and k is not None:
            out["scale_height"] = float(a["scale_height"][k])
        out["final_height"] = float(height[-1])
        out["final_speed"] = float(speed[-1])
        return out


#: The estimates :meth:`SimResult.summary` scores: ``{telemetry name: (where its window starts,
#: what the run must do to estimate it)}``. Starts: ``"snapshot"`` = the snapshot frame,
#: ``"second_frame"`` = frame 1 (frame-to-frame quantities), ``"first_frame"`` = frame 0.
#: Requirements: ``"snapshot"`` (a snapshot was taken), ``"camera"`` (config
#: ``camera_enabled``), ``"vision_height"`` (config ``height_source`` is not ``"truth"``),
#: ``"bootstrap"`` (config ``height_source`` is ``"bootstrap"``). ``snapshot_displacement_px``
#: has the NaN pattern of ``snapshot_position`` (the same measurement in pixels) and is not
#: scored separately.
ESTIMATE_WINDOWS: Dict[str, Tuple[str, str]] = {
    "snapshot_position": ("snapshot", "snapshot"),
    "flow_velocity": ("second_frame", "camera"),
    "velocity_estimate": ("second_frame", "camera"),
    "loom": ("second_frame", "vision_height"),
    "scale_change": ("snapshot", "vision_height"),
    "height_estimate": ("first_frame", "vision_height"),
    "vertical_velocity_estimate": ("first_frame", "vision_height"),
    "integrated_height": ("first_frame", "bootstrap"),
}


def _strict_rms(values: np.ndarray) -> float:
    """Root mean square; NaN if empty or if any sample is not finite."""
    values = np.asarray(values, dtype=float)
    if not len(values) or not np.isfinite(values).all():
        return math.nan
    return float(np.sqrt(np.mean(values**2)))


def _strict_max(values: np.ndarray) -> float:
    """Maximum; NaN if empty or if any sample is not finite."""
    values = np.asarray(values, dtype=float)
    if not len(values) or not np.isfinite(values).all():
        return math.nan
    return float(values.max())


def _strict_range(values: np.ndarray) -> float:
    """Max - min; NaN if empty or if any sample is not finite."""
    values = np.asarray(values, dtype=float)
    if not len(values) or not np.isfinite(values).all():
        return math.nan
    return float(np.ptp(values))


def json_safe(value: Any) -> Any:
    """A value as plain Python objects that strict JSON can hold.

    Parameters
    ----------
    value : object
        Anything: non-finite floats (NaN, +-inf, also NumPy's) become ``None`` (JSON
        ``null``), NumPy scalars and arrays Python numbers and (nested) lists, mappings dicts
        with string keys, tuples and sets lists, complex numbers ``[real, imag]``; anything
        else its ``str()``.

    Returns
    -------
    object
        None, a bool, int, float, str, list or dict (of those).

    Examples
    --------
    >>> import numpy as np
    >>> from snaphover.results import json_safe
    >>> json_safe({"a": np.float64("nan"), "b": np.arange(2), 3: (1.5, np.inf)})
    {'a': None, 'b': [0, 1], '3': [1.5, None]}
    """
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        value = float(value)
        return value if math.isfinite(value) else None
    if isinstance(value, (complex, np.complexfloating)):
        return [json_safe(value.real), json_safe(value.imag)]
    if isinstance(value, np.ndarray):
        return json_safe(value.tolist())
    if isinstance(value, Mapping):
        return {str(k): json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, set, frozenset)):
        return [json_safe(v) for v in value]
    return str(value)


def dumps_json(value: Any, **kwargs: Any) -> str:
    """Strict JSON text of a value.

    Through :func:`json_safe`: NaN and inf become ``null``, never the non-standard ``NaN`` /
    ``Infinity`` tokens.

    Parameters
    ----------
    value : object
        Anything :func:`json_safe` takes.
    **kwargs
        Given to :func:`json.dumps` (e.g. ``indent=2``).

    Returns
    -------
    str
        The JSON text.

    Examples
    --------
    >>> from snaphover.results import dumps_json
    >>> dumps_json({"rms": float("nan"), "n": 3})
    '{"rms": null, "n": 3}'
    """
    return json.dumps(json_safe(value), allow_nan=False, **kwargs)
