"""Closed-loop telemetry as named NumPy arrays: :class:`SimResult`.

A result holds two time bases:

* **camera rate** (one row per rendered frame, 50 Hz by default): ``t``, ``position``,
  ``velocity``, ``euler``, ``flow_velocity`` (one frame pair's optic flow), ``velocity_estimate``
  (what the outer loop damps with: the IMU-aided filter of it, or the flow itself),
  ``snapshot_position``,
  ``snapshot_displacement_px``, ``height_estimate``, ``vertical_velocity_estimate``, ``loom``,
  ``rotor_speed``, ...;
* **dynamics rate** (one row per integration step, 1 kHz by default): the same truth under the
  ``dyn_`` prefix (``dyn_t``, ``dyn_position``, ``dyn_velocity``, ``dyn_euler``, ...).

Conventions (SPEC section 1): positions and velocities are NED (x north, y east, z down) in m
and m/s; Euler angles (roll, pitch, yaw) in rad; ``height_estimate`` and
``vertical_velocity_estimate`` are *up* (height above ground, climb rate); NaN marks samples
where a quantity is not estimated (before the snapshot, or in a scenario without it).

``status`` is ``"ok"`` for a run that reached its end, otherwise a readable reason (for example
``"ground contact at t = 2.340 s (height -0.001 m)"``).
"""
from __future__ import annotations

import json
import math
import pathlib
from typing import Any, Dict, Iterator, Mapping, Optional, Union

import numpy as np

PathLike = Union[str, "pathlib.Path"]

# Scalar (non-array) fields carried by every result.
_SCALARS = ("status", "scenario", "snapshot_time", "seed")


class SimResult(Mapping[str, np.ndarray]):
    """Telemetry of one closed-loop run: a read-only mapping of names to NumPy arrays.

    Arrays are also attributes (``result.position`` is ``result["position"]``).

    Parameters
    ----------
    arrays:
        Named arrays; every camera-rate array has ``len(arrays["t"])`` rows and every
        ``dyn_``-prefixed array has ``len(arrays["dyn_t"])`` rows.
    status:
        ``"ok"`` or the reason the run stopped early.
    scenario:
        Name of the scenario that produced it (free text).
    snapshot_time:
        Time (s) at which the snapshot was taken, NaN if none was.
    seed:
        The random seed of the run (``-1`` if unknown).
    config:
        JSON-serialisable settings of the run, saved alongside the arrays.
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
    ) -> None:
        data: Dict[str, np.ndarray] = {}
        for name, value in arrays.items():
            if name in _SCALARS or name == "config_json":
                raise ValueError(f"array name {name!r} is reserved for a scalar field")
            array = np.asarray(value)
            array.setflags(write=False)
            data[name] = array
        for base, prefix in (("t", ""), ("dyn_t", "dyn_")):
            if base not in data:
                continue
            n = len(data[base])
            for name, array in data.items():
                in_base = name.startswith("dyn_") if prefix else not name.startswith("dyn_")
                if in_base and array.ndim > 0 and len(array) != n:
                    raise ValueError(
                        f"array {name!r} has {len(array)} rows, expected {n} (the length of {base!r})"
                    )
        self._arrays = data
        self.status = str(status)
        self.scenario = str(scenario)
        self.snapshot_time = float(snapshot_time)
        self.seed = int(seed)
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
        arrays = self.__dict__.get("_arrays")
        if arrays is not None and name in arrays:
            return arrays[name]
        raise AttributeError(f"SimResult has no field {name!r}; fields: {sorted(arrays or ())}")

    def __dir__(self):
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
        """True if the run reached its planned end."""
        return self.status == "ok"

    # Persistence -------------------------------------------------------------------------
    def save(self, path: PathLike) -> pathlib.Path:
        """Write all arrays, the scalars and the config to one ``.npz`` file (compressed).

        Returns the path written (``.npz`` is appended if missing, as NumPy does)."""
        path = pathlib.Path(path)
        if path.suffix != ".npz":
            path = path.with_name(path.name + ".npz")
        path.parent.mkdir(parents=True, exist_ok=True)
        np.savez_compressed(
            path,
            status=np.array(self.status),
            scenario=np.array(self.scenario),
            snapshot_time=np.array(self.snapshot_time),
            seed=np.array(self.seed),
            config_json=np.array(json.dumps(self.config, default=_json_default)),
            **self._arrays,
        )
        return path

    @classmethod
    def load(cls, path: PathLike) -> "SimResult":
        """Read a result written by :meth:`save`."""
        with np.load(pathlib.Path(path), allow_pickle=False) as npz:
            arrays = {k: npz[k] for k in npz.files if k not in _SCALARS and k != "config_json"}
            return cls(
                arrays,
                status=str(npz["status"]),
                scenario=str(npz["scenario"]),
                snapshot_time=float(npz["snapshot_time"]),
                seed=int(npz["seed"]),
                config=json.loads(str(npz["config_json"])) if "config_json" in npz.files else {},
            )

    # Analysis ------------------------------------------------------------------------------
    @property
    def height(self) -> np.ndarray:
        """True height above ground (m, up) at camera rate: ``-position[:, 2]``."""
        return -self._arrays["position"][:, 2]

    @property
    def horizontal_speed(self) -> np.ndarray:
        """True horizontal ground speed (m/s) at camera rate."""
        v = self._arrays["velocity"]
        return np.hypot(v[:, 0], v[:, 1])

    def snapshot_index(self) -> Optional[int]:
        """Index of the frame at which the snapshot was taken (None if none was)."""
        if not math.isfinite(self.snapshot_time):
            return None
        t = self._arrays["t"]
        return int(np.argmin(np.abs(t - self.snapshot_time)))

    def snapshot_truth(self) -> np.ndarray:
        """True NED (x, y) of the vehicle relative to where the snapshot was taken (m), NaN
        before the snapshot: the quantity ``snapshot_position`` estimates."""
        position = self._arrays["position"]
        out = np.full((len(position), 2), np.nan)
        k = self.snapshot_index()
        if k is not None:
            out[k:] = position[k:, :2] - position[k, :2]
        return out

    def summary(self) -> Dict[str, Any]:
        """Scalar metrics of the run (the numbers the paper reports), JSON-serialisable.

        Keys (NaN where not applicable): ``speed_at_1s`` (m/s), ``time_speed_below_1`` (s, first
        time the horizontal speed is below 1 m/s), ``height_range`` (m, whole run),
        ``height_range_after_snapshot`` (m), ``heading_range_deg``,
        ``snapshot_position_rms_error`` (m, estimate vs truth after the snapshot),
        ``snapshot_position_max_error`` (m), ``max_distance_from_snapshot`` (m, truth),
        ``final_distance_from_snapshot`` (m), ``height_estimate_rms_error`` (m),
        ``vertical_velocity_estimate_rms_error`` (m/s), ``height_estimate_error_at_snapshot``
        (m) and ``..._relative``; plus ``status``, ``snapshot_time``, ``duration``, ``seed``.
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
        out["height_range"] = float(np.ptp(height))
        out["height_range_after_snapshot"] = float(np.ptp(height[k:])) if k is not None else nan
        yaw = np.unwrap(a["euler"][:, 2])
        out["heading_range_deg"] = float(np.degrees(np.ptp(yaw)))

        out["snapshot_position_rms_error"] = nan
        out["snapshot_position_max_error"] = nan
        out["max_distance_from_snapshot"] = nan
        out["final_distance_from_snapshot"] = nan
        if k is not None:
            truth = self.snapshot_truth()[k:]
            distance = np.hypot(truth[:, 0], truth[:, 1])
            out["max_distance_from_snapshot"] = float(distance.max())
            out["final_distance_from_snapshot"] = float(distance[-1])
            if "snapshot_position" in a:
                err = a["snapshot_position"][k:] - truth
                err = err[np.all(np.isfinite(err), axis=1)]
                if len(err):
                    e = np.hypot(err[:, 0], err[:, 1])
                    out["snapshot_position_rms_error"] = float(np.sqrt(np.mean(e**2)))
                    out["snapshot_position_max_error"] = float(e.max())

        out["height_estimate_rms_error"] = _rms_error(a.get("height_estimate"), height)
        climb = -a["velocity"][:, 2]
        out["vertical_velocity_estimate_rms_error"] = _rms_error(a.get("vertical_velocity_estimate"), climb)
        out["height_estimate_error_at_snapshot"] = nan
        out["height_estimate_error_at_snapshot_relative"] = nan
        out["height_at_snapshot"] = float(height[k]) if k is not None else nan
        if k is not None and "height_estimate" in a and math.isfinite(a["height_estimate"][k]):
            err = float(a["height_estimate"][k] - height[k])
            out["height_estimate_error_at_snapshot"] = err
            out["height_estimate_error_at_snapshot_relative"] = err / float(height[k])
        if "scale_height" in a and k is not None:
            out["scale_height"] = float(a["scale_height"][k])
        out["final_height"] = float(height[-1])
        out["final_speed"] = float(speed[-1])
        return out


def _rms_error(estimate: Optional[np.ndarray], truth: np.ndarray) -> float:
    if estimate is None:
        return math.nan
    mask = np.isfinite(estimate)
    if not mask.any():
        return math.nan
    return float(np.sqrt(np.mean((estimate[mask] - truth[mask]) ** 2)))


def _json_default(value: Any) -> Any:
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    return str(value)
