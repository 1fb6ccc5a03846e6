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


# --- sweeps (issue 15): distributions over seeds from a sh.sweep table ------------------------
#: Axis label and unit of each SimResult.summary() metric (a sweep table's metric columns).
METRIC_LABELS: Dict[str, tuple] = {
    "max_distance_from_snapshot": ("max distance from the snapshot point", "m"),
    "final_distance_from_snapshot": ("final distance from the snapshot point", "m"),
    "snapshot_position_rms_error": ("snapshot position estimate error, rms", "m"),
    "snapshot_position_max_error": ("snapshot position estimate error, max", "m"),
    "height_range": ("height range", "m"),
    "height_range_after_snapshot": ("height range after the snapshot", "m"),
    "height_at_snapshot": ("height at the snapshot", "m"),
    "final_height": ("final height", "m"),
    "heading_range_deg": ("heading range", "deg"),
    "initial_speed": ("initial speed", "m/s"),
    "speed_at_1s": ("speed at t = 1 s", "m/s"),
    "final_speed": ("final speed", "m/s"),
    "time_speed_below_1": ("time to speed < 1 m/s", "s"),
    "height_estimate_rms_error": ("height estimate error, rms", "m"),
    "vertical_velocity_estimate_rms_error": ("climb rate estimate error, rms", "m/s"),
    "height_estimate_error_at_snapshot": ("height estimate error at the snapshot", "m"),
    "height_estimate_error_at_snapshot_relative": ("relative height estimate error at the snapshot", "-"),
    "scale_height": ("scale height", "m"),
    "snapshot_lost_frames": ("frames with the snapshot lost", "frames"),
    "snapshot_reacquisitions": ("snapshot re-acquisitions", "frames"),
    "snapshot_time": ("snapshot time", "s"),
    "duration": ("duration", "s"),
    "summary.duration": ("time of the last frame", "s"),
    "frames": ("frames", "frames"),
    "wall_time": ("wall time per run", "s"),
}
#: The metrics :func:`sweep_figures` draws by default (those the table has values for).
SWEEP_METRICS = ("max_distance_from_snapshot", "snapshot_position_rms_error", "height_range_after_snapshot",
                 "heading_range_deg", "speed_at_1s", "height_estimate_rms_error",
                 "vertical_velocity_estimate_rms_error", "height_estimate_error_at_snapshot_relative")


def metric_label(metric: str) -> str:
    """``"label (unit)"`` of a summary metric (``<estimate>_finite_fraction``: a fraction, -)."""
    if metric in METRIC_LABELS:
        label, unit = METRIC_LABELS[metric]
    elif metric.endswith("_finite_fraction"):
        label, unit = f"{metric[: -len('_finite_fraction')].replace('_', ' ')}: finite fraction", "-"
    else:
        label, unit = metric.replace("_", " "), "-"
    return f"{label} ({unit})"


def _groups(table, by: Sequence[str]):
    """[(label, rows)] of the table grouped by the settings ``by``, in the table's order."""
    if not by:
        return [("all runs", table)]
    groups = []
    for values, rows in table.groupby(list(by), sort=False, dropna=False):
        values = values if isinstance(values, tuple) else (values,)
        label = "\n".join(f"{k} = {v}" for k, v in zip(by, values)) if len(by) > 1 else f"{values[0]}"
        groups.append((label, rows))
    return groups


def _xlabel(by: Sequence[str]) -> str:
    if len(by) == 1:
        key = by[0]
        return {"wind.w20": "W20 (m/s)", "w20": "W20 (m/s)"}.get(key, key)
    return ", ".join(by) if by else ""


def sweep_distribution(table, metric: str, by: Sequence[str] = (), ax=None, title: Optional[str] = None) -> Figure:
    """A box plot (with the runs as dots) of ``metric`` over the runs of each value of the
    settings ``by`` (one box per combination). Missing values (NaN: a run that stopped, an
    estimate that was lost) are not drawn; each box is labelled with how many there are."""
    fig = None
    if ax is None:
        fig = Figure(figsize=(max(5.0, 1.3 * max(1, len(_groups(table, by))) + 2), 3.6), layout="constrained")
        ax = fig.subplots()
    groups = _groups(table, by) if len(table) else []
    data, labels = [], []
    for label, rows in groups:
        values = np.asarray(rows[metric], dtype=float) if metric in rows else np.full(len(rows), np.nan)
        finite = values[np.isfinite(values)]
        data.append(finite)
        missing = len(values) - len(finite)
        labels.append(f"{label}\nn = {len(finite)}" + (f", {missing} missing" if missing else ""))
    positions = np.arange(1, len(data) + 1)
    drawn = [d if len(d) else np.array([np.nan]) for d in data]
    if len(drawn):
        ax.boxplot(drawn, positions=positions, widths=0.5, showfliers=False)
    else:
        ax.text(0.5, 0.5, "no runs", transform=ax.transAxes, ha="center")
    rng = np.random.default_rng(0)   # fixed jitter: the same table draws the same figure
    for x, d in zip(positions, data):
        ax.plot(x + rng.uniform(-0.15, 0.15, len(d)), d, ".", ms=3, alpha=0.5, color="C0")
    ax.set_xticks(positions)
    ax.set_xticklabels(labels, fontsize="small")
    ax.set_xlabel(_xlabel(by))
    ax.set_ylabel(metric_label(metric))
    ax.grid(True, axis="y", lw=0.4, alpha=0.6)
    if title:
        ax.set_title(title, fontsize="medium")
    return fig if fig is not None else ax.figure


def sweep_completion(table, by: Sequence[str] = (), ax=None, title: Optional[str] = None) -> Figure:
    """The fraction of runs that completed (``status == "ok"``) for each value of ``by``."""
    fig = None
    if ax is None:
        fig = Figure(figsize=(max(5.0, 1.3 * max(1, len(_groups(table, by))) + 2), 3.2), layout="constrained")
        ax = fig.subplots()
    groups = _groups(table, by) if len(table) else []
    fractions = [float(np.mean(rows["completed"])) if len(rows) else math.nan for _, rows in groups]
    positions = np.arange(1, len(groups) + 1)
    ax.bar(positions, fractions, width=0.5, color="C2")
    for x, (label, rows), f in zip(positions, groups, fractions):
        ax.annotate(f"{int(rows['completed'].sum())}/{len(rows)}", (x, f), ha="center", va="bottom", fontsize="small")
    ax.set_xticks(positions)
    ax.set_xticklabels([g[0] for g in groups], fontsize="small")
    ax.set_ylim(0, 1.12)
    ax.set_xlabel(_xlabel(by))
    ax.set_ylabel("runs completed (fraction)")
    ax.grid(True, axis="y", lw=0.4, alpha=0.6)
    ax.set_title(title or "Runs that completed (status ok)", fontsize="medium")
    return fig if fig is not None else ax.figure


def sweep_figures(table, by: Optional[Sequence[str]] = None, metrics: Optional[Sequence[str]] = None,
                  title: str = "") -> Dict[str, Figure]:
    """Figures of a sweep table: ``completed`` (fraction of runs that completed per grid value)
    and one box plot per metric (default: the :data:`SWEEP_METRICS` with at least one value),
    against the grid settings ``by`` (default: the setting columns that vary)."""
    from .sweeps import setting_columns

    if by is None:
        by = [c for c in setting_columns(table) if table[c].nunique(dropna=False) > 1]
    if metrics is None:
        metrics = [m for m in SWEEP_METRICS if m in table and np.isfinite(np.asarray(table[m], dtype=float)).any()]
    prefix = f"{title}: " if title else ""
    out: Dict[str, Figure] = {"completed": sweep_completion(table, by, title=f"{prefix}runs that completed")}
    for metric in metrics:
        out[metric] = sweep_distribution(table, metric, by, title=f"{prefix}{metric_label(metric)}")
    return out
