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

A sweep's table (:func:`snaphover.sweep`) has its own figures (:func:`sweep_figures`), and a
run that kept its camera images a video (:func:`camera_video`).

Examples
--------
>>> import snaphover as sh
>>> result = sh.scenarios.snapshot_3d(seed=1, duration=1.0).run()
>>> sorted(sh.plotting.figures(result))
['flow_and_snapshot', 'height_estimates', 'position_and_velocity', 'snapshot_vs_truth', 'velocity_vs_truth']
>>> sh.plotting.height_estimates(result, title="3D, 1 s").axes[0].get_ylabel()
'Height (m)'
"""
from __future__ import annotations

import math
import pathlib
import types
from typing import TYPE_CHECKING, Dict, Iterator, List, Optional, Sequence, Tuple, Union, overload

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure, SubFigure

from .results import SimResult

if TYPE_CHECKING:  # pandas is the sweep extra's
    import pandas as pd

__all__ = ["flow_and_snapshot", "position_and_velocity", "snapshot_vs_truth", "velocity_vs_truth", "height_estimates",
           "takeoff", "FIGURE_NAMES", "figures", "save_figures", "METRIC_LABELS", "SWEEP_METRICS", "metric_label",
           "sweep_distribution", "sweep_completion", "sweep_figures", "VIDEO_OVERLAYS", "VIDEO_FORMATS",
           "check_video_path", "camera_frames", "camera_video"]

PathLike = Union[str, "pathlib.Path"]
_AXIS_NAMES = ("X (north)", "Y (east)")


def _figure(rows: int, cols: int = 1, height: float = 2.4) -> Tuple[Figure, np.ndarray]:
    fig = Figure(figsize=(7.0, 0.6 + height * rows), layout="constrained")
    axes = fig.subplots(rows, cols, sharex=True, squeeze=False)
    return fig, axes[:, 0] if cols == 1 else axes


def _mark_snapshot(ax: Axes, result: SimResult) -> None:
    if math.isfinite(result.snapshot_time):
        ax.axvline(result.snapshot_time, color="0.5", lw=0.8, ls=":", label="snapshot")


def _finish(axes: Union[Sequence[Axes], np.ndarray], title: str, fig: Figure) -> Figure:
    for ax in axes:
        ax.grid(True, lw=0.4, alpha=0.6)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(loc="best", fontsize="small")
    axes[-1].set_xlabel("Time (s)")
    fig.suptitle(title)
    return fig


def flow_and_snapshot(result: SimResult, title: Optional[str] = None) -> Figure:
    """Fig 6: frame-to-frame optic flow (px/frame) and snapshot displacement (px) against time.

    The image axes: columns (x, right) and rows (y, down); :ref:`model-camera`.

    Parameters
    ----------
    result : SimResult
        A run's telemetry.
    title : str, optional
        The figure's title (default: one naming what it shows).

    Returns
    -------
    matplotlib.figure.Figure
        The figure (made without pyplot: save it with ``fig.savefig``, or show it in a
        notebook by leaving it as a cell's value).
    """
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
    """Fig 7: true position (north, east, height; m) and velocity (north, east, up; m/s) against time.

    Parameters
    ----------
    result : SimResult
        A run's telemetry.
    title : str, optional
        The figure's title (default: one naming what it shows).

    Returns
    -------
    matplotlib.figure.Figure
        The figure (made without pyplot: save it with ``fig.savefig``, or show it in a
        notebook by leaving it as a cell's value).
    """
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
    """Figs 8, 11, 13: the snapshot position estimate against the true displacement from the snapshot point.

    One axis per horizontal direction (north, east; m), from the snapshot on
    (:meth:`SimResult.snapshot_truth <snaphover.results.SimResult.snapshot_truth>`).

    Parameters
    ----------
    result : SimResult
        A run's telemetry.
    title : str, optional
        The figure's title (default: one naming what it shows).

    Returns
    -------
    matplotlib.figure.Figure
        The figure (made without pyplot: save it with ``fig.savefig``, or show it in a
        notebook by leaving it as a cell's value).
    """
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
    """Fig 9: the optic-flow velocity estimate against the true horizontal velocity (m/s).

    With the IMU-aided velocity filter on, also the filtered estimate the outer loop used.

    Parameters
    ----------
    result : SimResult
        A run's telemetry.
    title : str, optional
        The figure's title (default: one naming what it shows).

    Returns
    -------
    matplotlib.figure.Figure
        The figure (made without pyplot: save it with ``fig.savefig``, or show it in a
        notebook by leaving it as a cell's value).
    """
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
    """Figs 10, 12: the height (m) and vertical speed (m/s, up) estimates against truth.

    :ref:`model-loom` describes the estimators.

    Parameters
    ----------
    result : SimResult
        A run's telemetry.
    title : str, optional
        The figure's title (default: one naming what it shows).

    Returns
    -------
    matplotlib.figure.Figure
        The figure (made without pyplot: save it with ``fig.savefig``, or show it in a
        notebook by leaving it as a cell's value).
    """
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
    """Figs 12-13 on one page: the height estimate against truth, and the horizontal position (m).

    Parameters
    ----------
    result : SimResult
        A run's telemetry.
    title : str, optional
        The figure's title (default: one naming what it shows).

    Returns
    -------
    matplotlib.figure.Figure
        The figure (made without pyplot: save it with ``fig.savefig``, or show it in a
        notebook by leaving it as a cell's value).
    """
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
    """The paper's figures that apply to a result.

    Always the flow, the position and the velocity; the snapshot's with a snapshot, the
    height estimates' where the height is estimated, the take-off's for ``"takeoff"``.

    Parameters
    ----------
    result : SimResult
        A run's telemetry.

    Returns
    -------
    dict of str to matplotlib.figure.Figure
        The figures by a file-name stem (one of :data:`FIGURE_NAMES`).
    """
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
    """Write the :func:`figures` of a result as PNG files.

    Each is written atomically (a temporary file, then renamed).

    Parameters
    ----------
    result : SimResult
        A run's telemetry.
    directory : str or pathlib.Path
        The folder (created if missing); the files are ``<name>.png``.
    dpi : int, optional
        Resolution (dots per inch; default 110).

    Returns
    -------
    dict of str to pathlib.Path
        The paths written, by name.

    Raises
    ------
    OSError
        If a file cannot be written.
    """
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


# --- sweeps: distributions over seeds from a sh.sweep table ------------------------
#: Axis label and unit of each :meth:`SimResult.summary <snaphover.results.SimResult.summary>`
#: metric (a sweep table's metric columns): ``{metric: (label, unit)}``.
METRIC_LABELS: Dict[str, Tuple[str, str]] = {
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
    """An axis label for a summary metric: ``"label (unit)"``.

    Parameters
    ----------
    metric : str
        A key of :data:`METRIC_LABELS`, an ``<estimate>_finite_fraction`` (a fraction, ``-``)
        or any other name (its words, unit ``-``).

    Returns
    -------
    str
        The label.

    Examples
    --------
    >>> from snaphover.plotting import metric_label
    >>> metric_label("height_range"), metric_label("loom_finite_fraction")
    ('height range (m)', 'loom: finite fraction (-)')
    """
    if metric in METRIC_LABELS:
        label, unit = METRIC_LABELS[metric]
    elif metric.endswith("_finite_fraction"):
        label, unit = f"{metric[: -len('_finite_fraction')].replace('_', ' ')}: finite fraction", "-"
    else:
        label, unit = metric.replace("_", " "), "-"
    return f"{label} ({unit})"


def _groups(table: pd.DataFrame, by: Sequence[str]) -> List[Tuple[str, pd.DataFrame]]:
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


# With ax, the figures return ax's figure, which is a SubFigure for the axes of one.
@overload
def sweep_distribution(table: pd.DataFrame, metric: str, by: Sequence[str] = (), ax: None = None,
                       title: Optional[str] = None) -> Figure: ...
@overload
def sweep_distribution(table: pd.DataFrame, metric: str, by: Sequence[str] = (), ax: Optional[Axes] = None,
                       title: Optional[str] = None) -> Union[Figure, SubFigure]: ...
def sweep_distribution(table: pd.DataFrame, metric: str, by: Sequence[str] = (), ax: Optional[Axes] = None,
                       title: Optional[str] = None) -> Union[Figure, SubFigure]:
    """A box plot of a metric over the runs of each value of some settings, with the runs as dots.

    Missing values (NaN: a run that stopped, an estimate that was lost) are not drawn; each
    box is labelled with how many runs it has and how many are missing.

    Parameters
    ----------
    table : pandas.DataFrame
        A sweep's table (:func:`snaphover.sweep`).
    metric : str
        A metric column (:func:`metric_label` labels the axis).
    by : sequence of str, optional
        Setting columns to group the runs by (one box per combination of their values;
        default: none, all runs in one).
    ax : matplotlib.axes.Axes, optional
        Draw into these axes (default: a new figure).
    title : str, optional
        The axes' title.

    Returns
    -------
    matplotlib.figure.Figure or matplotlib.figure.SubFigure
        The new figure, or the figure of ``ax``.
    """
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


@overload
def sweep_completion(table: pd.DataFrame, by: Sequence[str] = (), ax: None = None,
                     title: Optional[str] = None) -> Figure: ...
@overload
def sweep_completion(table: pd.DataFrame, by: Sequence[str] = (), ax: Optional[Axes] = None,
                     title: Optional[str] = None) -> Union[Figure, SubFigure]: ...
def sweep_completion(table: pd.DataFrame, by: Sequence[str] = (), ax: Optional[Axes] = None,
                     title: Optional[str] = None) -> Union[Figure, SubFigure]:
    """A bar chart of the fraction of runs that completed (``status == "ok"``) per value of some settings.

    Parameters
    ----------
    table : pandas.DataFrame
        A sweep's table (:func:`snaphover.sweep`).
    by : sequence of str, optional
        Setting columns to group the runs by (one box per combination of their values;
        default: none, all runs in one).
    ax : matplotlib.axes.Axes, optional
        Draw into these axes (default: a new figure).
    title : str, optional
        The axes' title.

    Returns
    -------
    matplotlib.figure.Figure or matplotlib.figure.SubFigure
        The new figure, or the figure of ``ax``.
    """
    fig = None
    if ax is None:
        fig = Figure(figsize=(max(5.0, 1.3 * max(1, len(_groups(table, by))) + 2), 3.2), layout="constrained")
        ax = fig.subplots()
    groups = _groups(table, by) if len(table) else []
    fractions = [float(np.mean(rows["completed"])) if len(rows) else math.nan for _, rows in groups]
    positions = np.arange(1, len(groups) + 1)
    ax.bar(positions, fractions, width=0.5, color="C2")
    for x, (_, rows), f in zip(positions, groups, fractions):
        ax.annotate(f"{int(rows['completed'].sum())}/{len(rows)}", (x, f), ha="center", va="bottom", fontsize="small")
    ax.set_xticks(positions)
    ax.set_xticklabels([g[0] for g in groups], fontsize="small")
    ax.set_ylim(0, 1.12)
    ax.set_xlabel(_xlabel(by))
    ax.set_ylabel("runs completed (fraction)")
    ax.grid(True, axis="y", lw=0.4, alpha=0.6)
    ax.set_title(title or "Runs that completed (status ok)", fontsize="medium")
    return fig if fig is not None else ax.figure


def sweep_figures(table: pd.DataFrame, by: Optional[Sequence[str]] = None, metrics: Optional[Sequence[str]] = None,
                  title: str = "") -> Dict[str, Figure]:
    """The figures of a sweep's table: the runs that completed, and one box plot per metric.

    Parameters
    ----------
    table : pandas.DataFrame
        A sweep's table (:func:`snaphover.sweep`).
    by : sequence of str, optional
        The settings to plot against (default: the setting columns that vary).
    metrics : sequence of str, optional
        The metrics (default: the :data:`SWEEP_METRICS` with at least one value).
    title : str, optional
        A prefix of every figure's title (e.g. the scenario's name).

    Returns
    -------
    dict of str to matplotlib.figure.Figure
        ``completed`` (:func:`sweep_completion`) and one :func:`sweep_distribution` per
        metric, by the metric's name.

    Raises
    ------
    ValueError
        If the table is no sweep table (no ``scenario`` and ``seed`` columns).

    Examples
    --------
    >>> import pandas as pd
    >>> from snaphover.plotting import sweep_figures
    >>> table = pd.DataFrame({"scenario": "snapshot-2d", "wind.w20": [0.0, 0.0, 5.0, 5.0], "seed": [0, 1, 0, 1],
    ...                       "max_distance_from_snapshot": [0.02, 0.03, 0.05, float("nan")],
    ...                       "status": "ok", "completed": True})
    >>> sorted(sweep_figures(table, title="2D"))
    ['completed', 'max_distance_from_snapshot']
    """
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


# ----- Camera videos -------------------------------------------------------------

#: What :func:`camera_video` can draw over the camera's view.
VIDEO_OVERLAYS = ("flow", "snapshot")
#: The file types :func:`camera_video` writes (by the path's extension).
VIDEO_FORMATS = (".mp4", ".gif")


def check_video_path(path: PathLike, overwrite: bool = False) -> pathlib.Path:
    """Check a video's destination before anything is drawn: nothing is written.

    Parameters
    ----------
    path : str or pathlib.Path
        The file: ``.mp4`` (H.264 through the ffmpeg that imageio-ffmpeg ships) or ``.gif``,
        in a folder that exists.
    overwrite : bool, optional
        Whether an existing file may be replaced.

    Returns
    -------
    pathlib.Path
        ``path``.

    Raises
    ------
    ValueError
        If the extension is not one of :data:`VIDEO_FORMATS`, the folder does not exist or
        the path is a folder.
    FileExistsError
        If the file exists and ``overwrite`` is False.
    ImportError
        If the ``video`` extra (imageio, imageio-ffmpeg) is not installed.
    """
    path = pathlib.Path(path)
    if path.suffix.lower() not in VIDEO_FORMATS:
        raise ValueError(f"video path {str(path)!r} must end in one of {', '.join(VIDEO_FORMATS)} "
                         f"(MP4 through ffmpeg, or GIF), got {path.suffix or 'no extension'!r}")
    parent = path.parent if str(path.parent) else pathlib.Path(".")
    if not parent.is_dir():
        raise ValueError(f"video path {str(path)!r}: the folder {str(parent)!r} does not exist")
    if path.is_dir():
        raise ValueError(f"video path {str(path)!r} is a folder")
    if path.exists() and not overwrite:
        raise FileExistsError(f"{str(path)!r} exists; pass overwrite=True to replace it")
    _video_modules(path.suffix.lower())
    return path


def _video_modules(suffix: str) -> Tuple[types.ModuleType, types.ModuleType]:
    try:
        import imageio.v2 as imageio_v2
        import imageio.v3 as imageio_v3
        if suffix == ".mp4":
            import imageio_ffmpeg  # noqa: F401  (ships the ffmpeg binary imageio's FFMPEG writer runs)
    except ImportError as exc:
        raise ImportError(f"camera videos need imageio and imageio-ffmpeg: pip install 'snaphover[video]' "
                          f"({exc})") from None
    return imageio_v2, imageio_v3


def _check_overlay(overlay: Sequence[str]) -> Tuple[str, ...]:
    if isinstance(overlay, str):
        overlay = (overlay,)
    overlay = tuple(overlay)
    unknown = [o for o in overlay if o not in VIDEO_OVERLAYS]
    if unknown:
        raise ValueError(f"overlay must be a subset of {VIDEO_OVERLAYS}, got {unknown}")
    return overlay


def camera_frames(result: SimResult, overlay: Sequence[str] = ("flow", "snapshot"), *, flow_gain: float = 20.0,
                  width_px: int = 480, multiple_of: int = 1) -> Iterator[np.ndarray]:
    """The frames of :func:`camera_video`, drawn one by one as they are asked for.

    E.g. to show them in a notebook. The arguments are checked before the first frame.

    Parameters
    ----------
    result : SimResult
        A run that kept camera images (``record_frames`` = n > 0).
    overlay : sequence of str, optional
        A subset of :data:`VIDEO_OVERLAYS` (default: both).
    flow_gain : float, optional
        > 0: how many times longer than the flow (px/frame) its arrow is drawn (default 20).
    width_px : int, optional
        The frames' width, in [64, 4096] px (default 480); the height follows.
    multiple_of : int, optional
        Round both sides to a multiple of it (16 for H.264; default 1).

    Yields
    ------
    ndarray
        (height, width, 3) uint8 RGB, one per kept image.

    Raises
    ------
    ValueError
        If the result keeps no images, an overlay is unknown or an argument is out of its
        range.

    Examples
    --------
    >>> import snaphover as sh
    >>> result = sh.scenarios.snapshot_2d(seed=1, duration=1.0, record_frames=25).run()
    >>> frames = list(sh.plotting.camera_frames(result, width_px=160))
    >>> len(frames), frames[0].shape, frames[0].dtype
    (2, (240, 160, 3), dtype('uint8'))
    """
    overlay = _check_overlay(overlay)
    if "image_pixels" not in result or len(result["image_pixels"]) == 0:
        raise ValueError("the result keeps no camera images: run with record_frames = n > 0 "
                         "(every n-th frame; e.g. --set record_frames=2, or snaphover run --video)")
    if not (isinstance(flow_gain, (int, float)) and math.isfinite(flow_gain) and flow_gain > 0):
        raise ValueError(f"flow_gain must be a positive number, got {flow_gain!r}")
    if not (isinstance(width_px, (int, np.integer)) and 64 <= width_px <= 4096):
        raise ValueError(f"width_px must be an integer in [64, 4096], got {width_px!r}")
    return _camera_frames(result, overlay, float(flow_gain), int(width_px), int(multiple_of))


def _camera_frames(result: SimResult, overlay: Tuple[str, ...], flow_gain: float, width_px: int,
                   multiple_of: int) -> Iterator[np.ndarray]:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.patches import Polygon

    images = np.asarray(result["image_pixels"])
    image_t = np.asarray(result["image_t"], float)
    rows = np.asarray(result["image_frame"], int)
    h, w = images.shape[1:3]
    t = np.asarray(result["t"], float)
    position = np.asarray(result["position"], float)
    width = multiple_of * max(1, round(width_px / multiple_of))
    fig_w_in = max(3.0, width / 110.0)  # text stays legible in small videos
    strip_in = 1.5
    dpi = width / fig_w_in
    height = multiple_of * max(1, round((fig_w_in * h / w + strip_in) * dpi / multiple_of))
    fig_h_in = height / dpi
    fig = Figure(figsize=(fig_w_in, fig_h_in), dpi=dpi)
    canvas = FigureCanvasAgg(fig)  # fig.canvas from here on
    image_frac = (fig_w_in * h / w) / fig_h_in
    ax_img = fig.add_axes((0.0, 1.0 - image_frac, 1.0, image_frac))
    strip = 1.0 - image_frac
    ax_pos = fig.add_axes((0.15, 0.3 * strip, 0.82, 0.62 * strip))
    shown = ax_img.imshow(images[0], cmap="gray", vmin=0, vmax=255, interpolation="antialiased",
                          extent=(0, w, h, 0), aspect="auto")
    ax_img.set_axis_off()
    centre = np.array([w / 2.0, h / 2.0])
    # (matplotlib's stub asks for tuples where any pair of numbers works, the centre array included)
    flow_arrow = ax_img.annotate("", xy=centre, xytext=centre,  # type: ignore[arg-type]
                                 arrowprops=dict(arrowstyle="->", color="cyan", lw=2))
    snap_arrow = ax_img.annotate("", xy=centre, xytext=centre,  # type: ignore[arg-type]
                                 arrowprops=dict(arrowstyle="->", color="yellow", lw=2))
    outline = Polygon(np.zeros((4, 2)), closed=True, fill=False, edgecolor="yellow", lw=1.5, ls="--")
    ax_img.add_patch(outline)
    label = ax_img.text(0.01, 0.99, "", transform=ax_img.transAxes, va="top", ha="left", color="white",
                        fontsize=9, family="monospace", bbox=dict(facecolor="black", alpha=0.5, lw=0))
    legend = []
    if "flow" in overlay:
        legend.append(f"cyan: flow x{flow_gain:g}")
    if "snapshot" in overlay:
        legend.append("yellow: snapshot")
    if legend:
        ax_img.text(0.99, 0.99, "\n".join(legend), transform=ax_img.transAxes, va="top", ha="right",
                    color="white", fontsize=8, bbox=dict(facecolor="black", alpha=0.5, lw=0))
    ax_pos.plot(t, position[:, 0], lw=1, label="north x")
    ax_pos.plot(t, position[:, 1], lw=1, label="east y")
    ax_pos.set_xlim(t[0] if len(t) else 0.0, t[-1] if len(t) > 1 else 1.0)
    ax_pos.set_xlabel("time (s)", fontsize=8, labelpad=1)
    ax_pos.set_ylabel("position (m)", fontsize=8)
    ax_pos.tick_params(labelsize=7)
    ax_pos.legend(fontsize=7, loc="upper left", ncol=2, frameon=False)
    cursor = ax_pos.axvline(image_t[0], color="k", lw=1)

    flow = np.asarray(result["flow_px"], float)
    flow_valid = np.asarray(result["flow_valid"], float) > 0.5
    snap = np.asarray(result["snapshot_displacement_px"], float)
    snap_valid = np.asarray(result["snapshot_valid"], float) > 0.5
    scale = np.asarray(result["scale_change"], float) if "scale_change" in result else np.full(len(t), np.nan)
    corners = np.array([[0.0, 0.0], [w, 0.0], [w, h], [0.0, h]])
    for i in range(len(images)):
        k = rows[i]
        shown.set_data(images[i])
        show_flow = "flow" in overlay and flow_valid[k] and np.all(np.isfinite(flow[k]))
        flow_arrow.set_visible(bool(show_flow))
        if show_flow:
            flow_arrow.xy = tuple(centre + flow_gain * flow[k])
        show_snap = "snapshot" in overlay and snap_valid[k] and np.all(np.isfinite(snap[k]))
        snap_arrow.set_visible(bool(show_snap))
        outline.set_visible(bool(show_snap))
        if show_snap:
            snap_arrow.xy = tuple(centre + snap[k])
            s = scale[k] if np.isfinite(scale[k]) else 0.0
            outline.set_xy(centre + (1.0 + s) * (corners - centre) + snap[k])
        label.set_text(f"t = {image_t[i]:6.2f} s  h = {-position[k, 2]:.2f} m")
        cursor.set_xdata([image_t[i], image_t[i]])
        canvas.draw()
        yield np.asarray(canvas.buffer_rgba())[..., :3].copy()


def camera_video(result: SimResult, path: PathLike, overlay: Sequence[str] = ("flow", "snapshot"), *,
                 fps: Optional[float] = None, flow_gain: float = 20.0, width_px: int = 480,
                 overwrite: bool = False, progress: bool = False) -> pathlib.Path:
    """Write a video of what the camera saw: MP4 (H.264 through the ffmpeg that imageio-ffmpeg
    ships) or GIF, by the extension of ``path``.

    Each video frame shows the camera image (gray, forward up) and, per ``overlay``:

    * ``"flow"``: the frame's mean optic flow ``flow_px`` (content px per frame, derotated),
      an arrow from the image centre drawn ``flow_gain`` times longer (cyan);
    * ``"snapshot"``: the displacement of the content since the snapshot
      (``snapshot_displacement_px``), an arrow from the centre at true length, and the
      snapshot's outline where its content lies now (shifted by the displacement and scaled by
      ``1 + scale_change`` about the centre where that is measured) (yellow);

    and under it a strip of the true position (north, east, m) against time with a cursor at
    the frame's time. Overlays appear only in frames whose measurement is valid.

    The result must keep camera images: run with ``ClosedLoopConfig.record_frames = n``
    (setting ``record_frames``; ``snaphover run --video`` sets it). Needs the ``video`` extra
    (``pip install 'snaphover[video]'``). Bad arguments raise before anything is drawn or
    written; the file appears only when complete.

    Parameters
    ----------
    result : SimResult
        A run that kept camera images.
    path : str or pathlib.Path
        The video: ``.mp4`` or ``.gif`` (:func:`check_video_path`).
    overlay : sequence of str, optional
        A subset of :data:`VIDEO_OVERLAYS` (default: both).
    fps : float, optional
        Frames per second of the video, in (0, 1000] (default: real time,
        ``frame_rate / n``).
    flow_gain : float, optional
        > 0: how many times longer than the flow its arrow is drawn (default 20).
    width_px : int, optional
        The video's width, in [64, 4096] px (default 480; the height follows; MP4 sizes are
        rounded to multiples of 16).
    overwrite : bool, optional
        Whether an existing file may be replaced.
    progress : bool, optional
        Show a tqdm bar of the frames.

    Returns
    -------
    pathlib.Path
        The path written.

    Raises
    ------
    ValueError
        No images, an extension other than .mp4 / .gif, a missing folder, an unknown
        overlay, an argument out of its range.
    FileExistsError
        If the file exists and ``overwrite`` is False.
    ImportError
        Without the ``video`` extra.
    """
    path = check_video_path(path, overwrite=overwrite)
    suffix = path.suffix.lower()
    frames = camera_frames(result, overlay, flow_gain=flow_gain, width_px=width_px,
                           multiple_of=16 if suffix == ".mp4" else 1)
    image_t = np.asarray(result["image_t"], float)
    if fps is None:
        fps = 1.0 / float(np.median(np.diff(image_t))) if len(image_t) > 1 else 1.0
    if not (isinstance(fps, (int, float)) and math.isfinite(fps) and 0 < fps <= 1000):
        raise ValueError(f"fps must be in (0, 1000], got {fps!r}")
    imageio_v2, imageio_v3 = _video_modules(suffix)
    if progress:
        from tqdm.auto import tqdm

        frames = tqdm(frames, total=len(image_t), desc="video", unit="frame", leave=False)
    tmp = path.with_name(path.stem + ".partial" + path.suffix)  # the target is replaced only when complete
    try:
        if suffix == ".mp4":
            with imageio_v2.get_writer(tmp, format="FFMPEG", mode="I", fps=float(fps), codec="libx264",
                                       quality=7, pixelformat="yuv420p", macro_block_size=16) as writer:
                for frame in frames:
                    writer.append_data(frame)
        else:
            imageio_v3.imwrite(tmp, np.stack(list(frames)), plugin="pillow", extension=".gif",
                               duration=1000.0 / float(fps), loop=0)
        tmp.replace(path)
    finally:
        if tmp.exists():
            tmp.unlink()
    return path
