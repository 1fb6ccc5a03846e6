"""The paper's figures (Garratt et al. 2011, Figs 6-13) from a :class:`~snaphover.SimResult`.

Every function returns a :class:`matplotlib.figure.Figure` (created without pyplot, so it works
headless and in threads); :func:`figures` builds the set that fits a result and
:func:`save_figures` writes them as PNG.

=========================  =====================================================
paper figure               function
=========================  =====================================================
6  flow and snapshot       :func:`flow_and_snapshot`
7  position and velocity   :func:`position_and_velocity`
8  snapshot vs truth       :func:`snapshot_vs_truth`
9  flow velocity vs truth  :func:`velocity_vs_truth`
10, 12  height estimates   :func:`height_estimates`
11, 13  horizontal pos.    :func:`snapshot_vs_truth` (titled accordingly)
12  take-off               :func:`takeoff`
=========================  =====================================================
"""
from __future__ import annotations

import math
import pathlib
from typing import Dict, Optional, Sequence, Union

import numpy as np
from matplotlib.figure import Figure

from .results import SimResult

PathLike = Union[str, "pathlib.Path"]
_AXIS_NAMES = ("X (north)", "Y (east)")


def _figure(rows: int, cols: int = 1, height: float = 2.4) -> tuple:
    fig = Figure(figsize=(7.0, 0.6 + height * rows), layout="constrained")
    axes = fig.subplots(rows, cols, sharex=True, squeeze=False)
    return fig, axes[:, 0] if cols == 1 else axes


def _mark_snapshot(ax, result: SimResult) -> None:
    if math.isfinite(result.snapshot_time):
        ax.axvline(result.snapshot_time, color="0.5", lw=0.8, ls=":", label="snapshot")


def _finish(axes: Sequence, title: str, fig: Figure) -> Figure:
    for ax in axes:
        ax.grid(True, lw=0.4, alpha=0.6)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(loc="best", fontsize="small")
    axes[-1].set_xlabel("Time (s)")
    fig.suptitle(title)
    return fig


def flow_and_snapshot(result: SimResult, title: Optional[str] = None) -> Figure:
    """Fig 6: frame-to-frame optic flow (px/frame) and snapshot displacement (px)."""
    fig, (ax_flow, ax_snap) = _figure(2)
    t = result.t
    flow = result["flow_px"] if "flow_px" in result else None
    if flow is not None:
        ax_flow.plot(t, flow[:, 0], label="flow columns (image x)")
        ax_flow.plot(t, flow[:, 1], label="flow rows (image y)")
    ax_flow.set_ylabel("Optic flow (px/frame)")
    snap = result.snapshot_displacement_px
    ax_snap.plot(t, snap[:, 0], label="columns (image x)")
    ax_snap.plot(t, snap[:, 1], label="rows (image y)")
    ax_snap.set_ylabel("Snapshot displacement (px)")
    for ax in (ax_flow, ax_snap):
        _mark_snapshot(ax, result)
    return _finish((ax_flow, ax_snap), title or "Optic flow and snapshot displacement", fig)


def position_and_velocity(result: SimResult, title: Optional[str] = None) -> Figure:
    """Fig 7: true position (x, y, height) and NED velocity of the helicopter."""
    fig, (ax_p, ax_v) = _figure(2)
    t = result.t
    p = result.position
    ax_p.plot(t, p[:, 0], label="x (north)")
    ax_p.plot(t, p[:, 1], label="y (east)")
    ax_p.plot(t, -p[:, 2], label="height")
    ax_p.set_ylabel("Position (m)")
    v = result.velocity
    ax_v.plot(t, v[:, 0], label="north")
    ax_v.plot(t, v[:, 1], label="east")
    ax_v.plot(t, -v[:, 2], label="up")
    ax_v.set_ylabel("Velocity (m/s)")
    for ax in (ax_p, ax_v):
        _mark_snapshot(ax, result)
    return _finish((ax_p, ax_v), title or "Position and velocity (truth)", fig)


def snapshot_vs_truth(result: SimResult, title: Optional[str] = None) -> Figure:
    """Figs 8, 11, 13: snapshot position estimate against the true displacement from the
    snapshot point, per horizontal axis (m)."""
    fig, axes = _figure(2)
    t = result.t
    truth = result.snapshot_truth()
    estimate = result.snapshot_position
    k = result.snapshot_index()
    sl = slice(k, None) if k is not None else slice(0, 0)
    for i, ax in enumerate(axes):
        ax.plot(t[sl], estimate[sl, i], label="snapshot estimate")
        ax.plot(t[sl], truth[sl, i], "--", label="actual")
        ax.set_ylabel(f"{_AXIS_NAMES[i]} (m)")
    return _finish(axes, title or "Snapshot position estimate vs actual", fig)


def velocity_vs_truth(result: SimResult, title: Optional[str] = None) -> Figure:
    """Fig 9: optic-flow velocity estimate against the true horizontal velocity (m/s); with the
    IMU-aided velocity filter on, also the filtered estimate the outer loop used."""
    fig, axes = _figure(2)
    t = result.t
    filtered = "velocity_estimate" in result and not np.array_equal(
        np.nan_to_num(result["velocity_estimate"]), np.nan_to_num(result.flow_velocity))
    for i, ax in enumerate(axes):
        ax.plot(t, result.flow_velocity[:, i], label="optic-flow estimate", alpha=0.6 if filtered else 1.0)
        if filtered:
            ax.plot(t, result["velocity_estimate"][:, i], label="IMU-aided estimate (used)")
        ax.plot(t, result.velocity[:, i], "--", label="actual")
        ax.set_ylabel(f"V {_AXIS_NAMES[i][2:]} (m/s)")
        _mark_snapshot(ax, result)
    return _finish(axes, title or "Optic-flow velocity estimate vs actual", fig)


def height_estimates(result: SimResult, title: Optional[str] = None) -> Figure:
    """Figs 10, 12: height (m) and vertical speed (m/s, up) estimates against truth."""
    fig, (ax_h, ax_w) = _figure(2)
    t = result.t
    ax_h.plot(t, result.height_estimate, label="estimate")
    ax_h.plot(t, result.height, "--", label="actual")
    ax_h.set_ylabel("Height (m)")
    ax_w.plot(t, result.vertical_velocity_estimate, label="estimate")
    ax_w.plot(t, -result.velocity[:, 2], "--", label="actual")
    ax_w.set_ylabel("Vertical speed, up (m/s)")
    for ax in (ax_h, ax_w):
        _mark_snapshot(ax, result)
    return _finish((ax_h, ax_w), title or "Height and vertical-speed estimates", fig)


def takeoff(result: SimResult, title: Optional[str] = None) -> Figure:
    """Figs 12-13 on one page: height estimate vs truth, and the horizontal position (m)."""
    fig, (ax_h, ax_x) = _figure(2)
    t = result.t
    ax_h.plot(t, result.height_estimate, label="estimate")
    ax_h.plot(t, result.height, "--", label="actual")
    ax_h.set_ylabel("Height (m)")
    p = result.position
    ax_x.plot(t, p[:, 0] - p[0, 0], label="x (north)")
    ax_x.plot(t, p[:, 1] - p[0, 1], label="y (east)")
    ax_x.set_ylabel("Horizontal position (m)")
    for ax in (ax_h, ax_x):
        _mark_snapshot(ax, result)
    return _finish((ax_h, ax_x), title or "Bootstrapped take-off", fig)


#: The stems of every figure :func:`figures` may return (``snaphover run`` owns these files).
FIGURE_NAMES = ("flow_and_snapshot", "position_and_velocity", "velocity_vs_truth", "snapshot_vs_truth",
                "height_estimates", "takeoff")


def figures(result: SimResult) -> Dict[str, Figure]:
    """The paper's figures that apply to ``result``, keyed by a file-name stem (one of
    :data:`FIGURE_NAMES`)."""
    out: Dict[str, Figure] = {
        "flow_and_snapshot": flow_and_snapshot(result),
        "position_and_velocity": position_and_velocity(result),
        "velocity_vs_truth": velocity_vs_truth(result),
    }
    if result.snapshot_index() is not None:
        out["snapshot_vs_truth"] = snapshot_vs_truth(result)
    if "height_estimate" in result and np.isfinite(result.height_estimate).any():
        out["height_estimates"] = height_estimates(result)
    if result.scenario == "takeoff":
        out["takeoff"] = takeoff(result)
    return out


def save_figures(result: SimResult, directory: PathLike, dpi: int = 110) -> Dict[str, pathlib.Path]:
    """Write :func:`figures` as ``directory/<name>.png`` (each atomically: a temporary file,
    then renamed); returns the paths written."""
    from ._files import atomic_write

    directory = pathlib.Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    paths = {}
    for name, fig in figures(result).items():
        path = directory / f"{name}.png"
        with atomic_write(path) as handle:
            fig.savefig(handle, format="png", dpi=dpi)
        paths[name] = path
    return paths
